-- Gains for mpc found on 2026-12-15 by rounds of
--   cablab tune scenarios/paper_class_a.lua --controller mpc --objective max \
--     --reference plugins/skyhook.lua,plugins/lqr.lua --iso \
--     --param mpc.q_acc --param mpc.q_vel --param mpc.r --param mpc.q_iso \
--     --evaluations 300 --set duration=15 --out scenarios/gains/class_a_mpc.lua
-- (tools/tune_all.sh), 300 simulations of 15 s each, every round from the last
-- one's gains; two rounds at horizon 30, ts 0.003, then one at the
-- scenario's horizon 15, ts 0.004.
-- Objective J = the largest over heave, pitch and roll of
-- rms / min(rms_plugins/skyhook.lua, rms_plugins/lqr.lua) per axis of the cab
-- acceleration, and ISO 2631 weighted / passive: 1.0229 after the last round.
return {
  q_acc = { 1.4612, 0.32672, 19.257 },
  q_vel = { 87.935, 2.8434, 3.0144 },
  r = 0.20456,
  q_iso = { 0.26591, 0.054691, 3.8717 },
}
