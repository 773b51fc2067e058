-- Gains for mpc found on 2026-12-22 by
--   cablab tune scenarios/paper_class_a.lua --controller mpc --objective max --reference plugins/skyhook.lua,plugins/lqr.lua --iso --param mpc.q_acc --param mpc.q_vel --param mpc.r --param mpc.q_iso --evaluations 200 --seeds 4 --set duration=10 --out scenarios/gains/class_a_mpc.lua
-- (200 points, each on 4 roads of 10 s).  Objective J = the largest over heave, pitch and roll of
-- rms / min(rms_plugins/skyhook.lua, rms_plugins/lqr.lua) per axis of the cab acceleration,
-- and ISO 2631 weighted / passive: 0.9739 at the start, 0.9671 tuned.
return {
  q_acc = { 1.1537, 0.1981, 24.314 },
  q_vel = { 149.55, 3.8733, 14.963 },
  r = 0.019737,
  q_iso = { 0.42475, 0.12314, 6.827 },
}
