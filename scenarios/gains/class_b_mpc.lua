-- Gains for mpc found by `cablab tune scenarios/paper_class_b.lua --controller mpc` on 2026-12-14
-- (80 simulations of 15 s).  Objective J = the largest over heave, pitch and roll of
-- rms / rms_passive of the cab acceleration: 0.6188 at the start, 0.6097 tuned.
return {
  q_acc = { 2.5692, 0.54446, 7.1366 },
  q_vel = { 199.08, 0.97378, 82.748 },
  r = 0.0012575,
}
