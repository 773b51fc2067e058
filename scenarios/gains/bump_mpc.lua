-- Gains for mpc found on 2026-12-22 by
--   cablab tune scenarios/paper_bump.lua --controller mpc --objective max --reference plugins/skyhook.lua,plugins/lqr.lua --iso --param mpc.q_acc --param mpc.q_vel --param mpc.r --param mpc.q_iso --evaluations 200 --set duration=5 --out scenarios/gains/bump_mpc.lua
-- (200 simulations of 5 s).  Objective J = the largest over heave, pitch and roll of
-- rms / min(rms_plugins/skyhook.lua, rms_plugins/lqr.lua) per axis of the cab acceleration,
-- and ISO 2631 weighted / passive: 1.0413 at the start, 1.0337 tuned.
return {
  q_acc = { 2.5499, 0.37791, 8.9881 },
  q_vel = { 465.53, 82.242, 0.44306 },
  r = 0.026633,
  q_iso = { 0.13084, 2.1433, 17.146 },
}
