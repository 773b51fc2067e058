-- Gains for mpc found on 2026-12-15 by rounds of
--   cablab tune scenarios/paper_class_b.lua --controller mpc --objective max \
--     --reference plugins/skyhook.lua,plugins/lqr.lua --iso \
--     --param mpc.q_acc --param mpc.q_vel --param mpc.r --param mpc.q_iso \
--     --evaluations 300 --set duration=15 --out scenarios/gains/class_b_mpc.lua
-- (tools/tune_all.sh), 300 simulations of 15 s each, every round from the last
-- one's gains; one round at horizon 20, ts 0.002, one at horizon 30,
-- ts 0.003, one at the scenario's horizon 15, ts 0.004, then one more there
-- once the first move was asked for beyond the band edges (mpc.edge_request).
-- Objective J = the largest over heave, pitch and roll of
-- rms / min(rms_plugins/skyhook.lua, rms_plugins/lqr.lua) per axis of the cab
-- acceleration, and ISO 2631 weighted / passive: 0.9632 after the last round.
return {
  q_acc = { 1.3499, 0.30844, 14.203 },
  q_vel = { 169.62, 3.8971, 170.36 },
  r = 0.0035473,
  q_iso = { 0.46015, 4.1112, 12.035 },
}
