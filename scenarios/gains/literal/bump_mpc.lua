-- Gains for mpc found on 2026-12-15 by rounds of
--   cablab tune scenarios/paper_bump.lua --controller mpc --objective max \
--     --reference plugins/skyhook.lua,plugins/lqr.lua --iso \
--     --param mpc.q_acc --param mpc.q_vel --param mpc.r --param mpc.q_iso \
--     --evaluations 300 --set duration=5 --out scenarios/gains/bump_mpc.lua
-- (tools/tune_all.sh), 300 simulations of 5 s each, every round from the last
-- one's gains; one round at horizon 20, ts 0.002, one at the scenario's
-- horizon 15, ts 0.004, then one more there once the first move was asked
-- for beyond the band edges (mpc.edge_request).
-- Objective J = the largest over heave, pitch and roll of
-- rms / min(rms_plugins/skyhook.lua, rms_plugins/lqr.lua) per axis of the cab
-- acceleration, and ISO 2631 weighted / passive: 0.9393 after the last round.
return {
  q_acc = { 0.59738, 0.0923, 5.8638 },
  q_vel = { 158.62, 169.96, 0.6114 },
  r = 0.21884,
  q_iso = { 0.31031, 0.48815, 21.184 },
}
