-- Gains for mpc found by `cablab tune scenarios/paper_bump.lua --controller mpc` on 2026-12-14
-- (80 simulations of 5 s).  Objective J = the largest over heave, pitch and roll of
-- rms / rms_passive of the cab acceleration: 196.8147 at the start, 120.8512 tuned.
return {
  q_acc = { 3.8162, 0.616, 1.6657 },
  q_vel = { 23.928, 4.1399, 10.525 },
  r = 0.0054677,
}
