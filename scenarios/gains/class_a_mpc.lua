-- Gains for mpc found by `cablab tune scenarios/paper_class_a.lua --controller mpc` on 2026-12-14
-- (81 simulations of 15 s).  Objective J = the largest over heave, pitch and roll of
-- rms / rms_passive of the cab acceleration: 0.6625 at the start, 0.6477 tuned.
return {
  q_acc = { 2.7564, 0.49067, 5.0937 },
  q_vel = { 188.39, 8.9505, 0.24206 },
  r = 0.01135,
}
