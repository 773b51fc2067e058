-- Gains for mpc found on 2026-12-22 by
--   cablab tune scenarios/paper_bump.lua --controller mpc --objective max --reference plugins/skyhook.lua,plugins/lqr.lua --iso --param mpc.q_acc --param mpc.q_vel --param mpc.r --param mpc.q_iso --evaluations 300 --set duration=5 --out scenarios/gains/bump_mpc.lua
-- (300 simulations of 5 s).  Objective J = the largest over heave, pitch and roll of
-- rms / min(rms_plugins/skyhook.lua, rms_plugins/lqr.lua) per axis of the cab acceleration,
-- and ISO 2631 weighted / passive: 1.0784 at the start, 1.0409 tuned.
return {
  q_acc = { 2.5284, 0.21541, 9.6151 },
  q_vel = { 80.703, 107.65, 0.45265 },
  r = 0.1011,
  q_iso = { 0.21268, 1.327, 15.17 },
}
