-- Gains for mpc found on 2026-12-15 by
--   cablab tune scenarios/paper_class_b.lua --controller mpc --objective max --reference plugins/skyhook.lua --evaluations 80 --set duration=15 --out scenarios/gains/class_b_mpc.lua
-- (80 simulations of 15 s).  Objective J = the largest over heave, pitch and roll of
-- rms / rms_plugins/skyhook.lua of the cab acceleration: 0.9678 at the start, 0.9669 tuned.
return {
  q_acc = { 1.5123, 0.61007, 11.35 },
  q_vel = { 142.02, 1.4054, 124.43 },
  r = 0.0013079,
}
