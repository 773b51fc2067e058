-- Gains for fuzzy_pid found by `cablab tune scenarios/paper_bump.lua --controller fuzzy_pid` on 2026-12-14
-- (80 simulations of 5 s).  Objective J = the largest over heave, pitch and roll of
-- rms / rms_passive of the cab acceleration: 0.8215 at the start, 0.7937 tuned.
return {
  kp = { 21433, 44000, 3000 },
  kd = { 50, 10, 20 },
}
