-- Gains for mpc found by `cablab tune scenarios/paper_class_b.lua --controller mpc` on 2026-12-14
-- (80 simulations of 15 s).  Objective J = the largest over heave, pitch and roll of
-- rms / rms_passive of the cab acceleration: 0.6117 at the start, 0.6085 tuned.
return {
  q_acc = { 2.1613, 0.44512, 6.7029 },
  q_vel = { 243.52, 1.0402, 67.714 },
  r = 0.0011366,
}
