-- Gains for mpc with a 6 m road look-ahead, found on 2026-12-22 by
--   cablab tune scenarios/lookahead_class_a.lua --controller mpc --objective max \
--     --reference plugins/skyhook.lua,plugins/lqr.lua --iso \
--     --param mpc.q_acc --param mpc.q_vel --param mpc.r --param mpc.q_iso \
--     --evaluations 200 --seeds 4 --set duration=10
-- (200 simulations of four 10 s roads, seeds 1-4), from the gains of a first
-- round of 300 simulations of 15 s with a 5 m look-ahead and 15 ms stages,
-- itself from the gains tuned for a 1 m look-ahead before.
-- Objective J = the largest over heave, pitch and roll of
-- rms / min(rms_plugins/skyhook.lua, rms_plugins/lqr.lua) per axis of the cab
-- acceleration, and ISO 2631 weighted / passive: 0.9377 at the start, 0.9245 tuned.
return {
  q_acc = { 1.465, 0.19762, 21.044 },
  q_vel = { 86.708, 12.027, 1.3933 },
  r = 0.13958,
  q_iso = { 0.4196, 1.1142, 4.1784 },
}
