-- Gains for fuzzy_pid found by `cablab tune scenarios/paper_class_a.lua --controller fuzzy_pid` on 2026-12-14
-- (80 simulations of 15 s).  Objective J = the largest over heave, pitch and roll of
-- rms / rms_passive of the cab acceleration: 0.9974 at the start, 0.8398 tuned.
return {
  kp = { 5.099, 1.0106e+05, 50894 },
  kd = { 1236.4, 1.7231, 221.77 },
}
