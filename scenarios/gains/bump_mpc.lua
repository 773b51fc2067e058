-- Gains for mpc found by `cablab tune scenarios/paper_bump.lua --controller mpc` on 2026-12-14
-- (80 simulations of 5 s).  Objective J = the largest over heave, pitch and roll of
-- rms / rms_passive of the cab acceleration: 0.6368 at the start, 0.6327 tuned.
return {
  q_acc = { 0.54652, 0.084197, 3.1195 },
  q_vel = { 74.371, 70.161, 0.417 },
  r = 0.061023,
}
