-- Gains for mpc found on 2026-12-22 by
--   cablab tune scenarios/lookahead_class_a.lua --controller mpc --objective max --reference plugins/skyhook.lua,plugins/lqr.lua --iso --param mpc.q_acc --param mpc.q_vel --param mpc.r --param mpc.q_iso --evaluations 200 --seeds 4 --set duration=10 --out scenarios/gains/class_a_mpc_lookahead.lua
-- (200 points, each on 4 roads of 10 s).  Objective J = the largest over heave, pitch and roll of
-- rms / min(rms_plugins/skyhook.lua, rms_plugins/lqr.lua) per axis of the cab acceleration,
-- and ISO 2631 weighted / passive: 0.9284 at the start, 0.9258 tuned.
return {
  q_acc = { 1.4283, 0.20536, 21.291 },
  q_vel = { 117.34, 10.048, 3.4978 },
  r = 0.021018,
  q_iso = { 0.37445, 0.77635, 4.3501 },
}
