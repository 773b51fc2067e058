-- Gains for mpc found on 2026-12-22 by
--   cablab tune scenarios/paper_class_b.lua --controller mpc --objective max --reference plugins/skyhook.lua,plugins/lqr.lua --iso --param mpc.q_acc --param mpc.q_vel --param mpc.r --param mpc.q_iso --evaluations 120 --seeds 20 --set road.seed=101 --set duration=10 --set mpc.q_acc=1.2372,0.14062,20.8176 --set mpc.q_vel=298.47,4.474,190.692 --set mpc.q_iso=0.76518,2.3795,25.6212 --set mpc.r=0.0030953 --out scenarios/gains/class_b_mpc.lua
-- (120 points, each on 20 roads of 10 s).  Objective J = the largest over heave, pitch and roll of
-- rms / min(rms_plugins/skyhook.lua, rms_plugins/lqr.lua) per axis of the cab acceleration,
-- and ISO 2631 weighted / passive: 0.9970 at the start, 0.9897 tuned.
return {
  q_acc = { 1.1829, 0.14477, 21.776 },
  q_vel = { 285, 5.3397, 205.55 },
  r = 0.0037453,
  q_iso = { 0.7703, 2.266, 21.662 },
}
