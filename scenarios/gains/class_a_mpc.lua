-- Gains for mpc found on 2026-12-15 by
--   cablab tune scenarios/paper_class_a.lua --controller mpc --objective max --reference plugins/skyhook.lua --evaluations 80 --set duration=15 --out scenarios/gains/class_a_mpc.lua
-- (80 simulations of 15 s).  Objective J = the largest over heave, pitch and roll of
-- rms / rms_plugins/skyhook.lua of the cab acceleration: 1.0496 at the start, 1.0418 tuned.
return {
  q_acc = { 1.6806, 0.44586, 17.91 },
  q_vel = { 102.06, 4.4239, 0.34715 },
  r = 0.046229,
}
