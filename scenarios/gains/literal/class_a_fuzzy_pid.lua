-- Gains for fuzzy_pid found by `cablab tune scenarios/paper_class_a.lua --controller fuzzy_pid` on 2026-12-14
-- (80 simulations of 15 s).  Objective J = the largest over heave, pitch and roll of
-- rms / rms_passive of the cab acceleration: 0.8398 at the start, 0.8110 tuned.
return {
  kp = { 21.352, 85351, 23330 },
  kd = { 1175.6, 0.047141, 1321.2 },
}
