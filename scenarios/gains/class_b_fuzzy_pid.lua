-- Gains for fuzzy_pid found on 2026-12-21 by
--   cablab tune scenarios/paper_class_b.lua --controller fuzzy_pid --objective max --reference passive --iso --evaluations 80 --set duration=15 --out scenarios/gains/class_b_fuzzy_pid.lua
-- (80 simulations of 15 s).  Objective J = the largest over heave, pitch and roll of
-- rms / rms_passive of the cab acceleration,
-- and ISO 2631 weighted / passive: 0.8497 at the start, 0.8097 tuned.
return {
  kp = { 36079, 46461, 904.67 },
  kd = { 1076.2, 0.10839, 2282.1 },
}
