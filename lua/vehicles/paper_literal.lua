-- The truck as the paper prints it, read literally: the tire fit in mm and
-- N (6.1 MN/m and 4.5 mm at the static load, wheel hop near 38-52 Hz), the
-- frame pitch inertia of 813 kg m^2 (the "x-direction" value, paired with
-- pitch as the paper's equations pair it) and the springs the paper leaves
-- out at their typical values.  Run the paper's cases on it, with its
-- right track by the Pade model, by scenarios/paper_literal_*.lua; the
-- default truck is the one the road test supports (docs/validate.md).
return {
  tire_fit_unit = "mm",
  frame_pitch_inertia = 813,
  susp_spring_front = 300e3, susp_spring_rear = 450e3,
  mount_spring_front = 60e3, mount_spring_rear = 40e3,
}
