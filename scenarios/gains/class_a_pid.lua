-- Gains for pid found on 2026-12-21 by
--   cablab tune scenarios/paper_class_a.lua --controller pid --objective max --reference passive --iso --evaluations 80 --set duration=15 --out scenarios/gains/class_a_pid.lua
-- (80 simulations of 15 s).  Objective J = the largest over heave, pitch and roll of
-- rms / rms_passive of the cab acceleration,
-- and ISO 2631 weighted / passive: 0.9277 at the start, 0.8658 tuned.
return {
  kp = { 5.8675, 28974, 7158.6 },
  kd = { 1062.8, 32.508, 543.3 },
}
