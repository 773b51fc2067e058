-- Gains for mpc found on 2026-12-15 by rounds of
--   cablab tune scenarios/paper_class_a.lua --controller mpc --objective max \
--     --reference plugins/skyhook.lua,plugins/lqr.lua --iso \
--     --param mpc.q_acc --param mpc.q_vel --param mpc.r --param mpc.q_iso \
--     --evaluations 300 --set duration=15 --out scenarios/gains/class_a_mpc.lua
-- (tools/tune_all.sh), 300 simulations each, every round from the last
-- one's gains: two rounds of 15 s at horizon 30, ts 0.003, one at the
-- scenario's horizon 15, ts 0.004, one more once the first move was asked
-- for beyond the band edges (mpc.edge_request), and a last one on the
-- scenario's whole 30 s road (--set duration=30).
-- Objective J = the largest over heave, pitch and roll of
-- rms / min(rms_plugins/skyhook.lua, rms_plugins/lqr.lua) per axis of the cab
-- acceleration, and ISO 2631 weighted / passive: 0.9954 after the last round.
return {
  q_acc = { 1.4112, 0.31101, 19.749 },
  q_vel = { 89.508, 2.9661, 4.3027 },
  r = 0.16229,
  q_iso = { 0.38171, 0.050311, 7.3554 },
}
