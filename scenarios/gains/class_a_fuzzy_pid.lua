-- Gains for fuzzy_pid found on 2026-12-21 by
--   cablab tune scenarios/paper_class_a.lua --controller fuzzy_pid --objective max --reference passive --iso --evaluations 80 --set duration=15 --out scenarios/gains/class_a_fuzzy_pid.lua
-- (80 simulations of 15 s).  Objective J = the largest over heave, pitch and roll of
-- rms / rms_passive of the cab acceleration,
-- and ISO 2631 weighted / passive: 0.9102 at the start, 0.8632 tuned.
return {
  kp = { 59.835, 23681, 3481.6 },
  kd = { 1047, 0.26239, 1062.7 },
}
