-- Gains for mpc found by `cablab tune scenarios/paper_class_a.lua --controller mpc` on 2026-12-14
-- (80 simulations of 15 s).  Objective J = the largest over heave, pitch and roll of
-- rms / rms_passive of the cab acceleration: 0.6430 at the start, 0.6425 tuned.
return {
  q_acc = { 2.9513, 0.4825, 4.9802 },
  q_vel = { 184.75, 6.9225, 0.23085 },
  r = 0.027543,
}
