-- Gains for fuzzy_pid found by `cablab tune scenarios/paper_bump.lua --controller fuzzy_pid` on 2026-12-14
-- (80 simulations of 5 s).  Objective J = the largest over heave, pitch and roll of
-- rms / rms_passive of the cab acceleration: 0.7937 at the start, 0.6617 tuned.
return {
  kp = { 2.4256e+05, 1.1261e+05, 2150.4 },
  kd = { 31.015, 12.286, 4.2812 },
}
