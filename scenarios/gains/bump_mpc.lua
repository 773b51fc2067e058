-- Gains for mpc found by `cablab tune scenarios/paper_bump.lua --controller mpc` on 2026-12-14
-- (80 simulations of 5 s).  Objective J = the largest over heave, pitch and roll of
-- rms / rms_passive of the cab acceleration: 0.7257 at the start, 0.6364 tuned.
return {
  q_acc = { 0.33413, 0.10006, 2.5088 },
  q_vel = { 118.39, 13.384, 38.223 },
  r = 0.0049629,
}
