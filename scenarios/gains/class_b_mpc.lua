-- Gains for mpc found on 2026-12-22 by
--   cablab tune scenarios/paper_class_b.lua --controller mpc --objective max --reference plugins/skyhook.lua,plugins/lqr.lua --iso --param mpc.q_acc --param mpc.q_vel --param mpc.r --param mpc.q_iso --evaluations 300 --set duration=15 --out scenarios/gains/class_b_mpc.lua
-- (300 simulations of 15 s).  Objective J = the largest over heave, pitch and roll of
-- rms / min(rms_plugins/skyhook.lua, rms_plugins/lqr.lua) per axis of the cab acceleration,
-- and ISO 2631 weighted / passive: 1.0179 at the start, 0.9756 tuned.
return {
  q_acc = { 1.3144, 0.17471, 15.518 },
  q_vel = { 172.64, 4.8379, 146.57 },
  r = 0.0032959,
  q_iso = { 0.46627, 2.8697, 22.274 },
}
