-- Gains for mpc found by `cablab tune scenarios/paper_class_a.lua --controller mpc` on 2026-12-14
-- (80 simulations of 15 s).  Objective J = the largest over heave, pitch and roll of
-- rms / rms_passive of the cab acceleration: 0.6477 at the start, 0.6475 tuned.
return {
  q_acc = { 2.7822, 0.49771, 5.0871 },
  q_vel = { 187.66, 7.5705, 0.23382 },
  r = 0.018809,
}
