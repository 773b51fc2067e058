-- Gains for mpc found by `cablab tune scenarios/paper_class_b.lua --controller mpc` on 2026-12-14
-- (80 simulations of 15 s).  Objective J = the largest over heave, pitch and roll of
-- rms / rms_passive of the cab acceleration: 0.6783 at the start, 0.6117 tuned.
return {
  q_acc = { 2.0248, 0.39661, 6.3637 },
  q_vel = { 256.7, 0.80126, 82.3 },
  r = 0.0012762,
}
