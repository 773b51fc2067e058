-- Gains for pid found by `cablab tune scenarios/paper_class_b.lua --controller pid` on 2026-12-14
-- (80 simulations of 15 s).  Objective J = the largest over heave, pitch and roll of
-- rms / rms_passive of the cab acceleration: 0.8861 at the start, 0.7768 tuned.
return {
  kp = { 7762.7, 98439, 9051.6 },
  kd = { 1196.9, 0.083601, 1306.9 },
}
