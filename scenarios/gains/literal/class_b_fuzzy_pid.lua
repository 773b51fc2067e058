-- Gains for fuzzy_pid found by `cablab tune scenarios/paper_class_b.lua --controller fuzzy_pid` on 2026-12-14
-- (80 simulations of 15 s).  Objective J = the largest over heave, pitch and roll of
-- rms / rms_passive of the cab acceleration: 0.8886 at the start, 0.7249 tuned.
return {
  kp = { 43023, 1.5135e+05, 478 },
  kd = { 923.02, 0.043545, 2200.6 },
}
