-- Gains for pid found by `cablab tune scenarios/paper_class_a.lua --controller pid` on 2026-12-14
-- (80 simulations of 15 s).  Objective J = the largest over heave, pitch and roll of
-- rms / rms_passive of the cab acceleration: 0.8561 at the start, 0.8339 tuned.
return {
  kp = { 3.2427, 76579, 49311 },
  kd = { 1256.4, 8.0938, 307.94 },
}
