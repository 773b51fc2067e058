-- Gains for pid found on 2026-12-21 by
--   cablab tune scenarios/paper_class_b.lua --controller pid --objective max --reference passive --iso --evaluations 80 --set duration=15 --out scenarios/gains/class_b_pid.lua
-- (80 simulations of 15 s).  Objective J = the largest over heave, pitch and roll of
-- rms / rms_passive of the cab acceleration,
-- and ISO 2631 weighted / passive: 0.8836 at the start, 0.8057 tuned.
return {
  kp = { 21444, 36858, 9484.6 },
  kd = { 1156.4, 0.13999, 788.22 },
}
