-- Gains for mpc found on 2026-12-15 by rounds of
--   cablab tune scenarios/paper_class_a.lua --controller mpc --objective max \
--     --reference plugins/skyhook.lua,plugins/lqr.lua --iso \
--     --param mpc.q_acc --param mpc.q_vel --param mpc.r --param mpc.q_iso \
--     --evaluations 300 --set duration=15 \
--     --set vehicle.lookahead=3 --set mpc.front_preview=true --out scenarios/gains/class_a_mpc_lookahead.lua
-- (tools/tune_all.sh), 300 simulations of 15 s each, every round from the last
-- one's gains; one round from the class A gains of that time, with
-- --set vehicle.lookahead=3 --set mpc.front_preview=true and the horizon 30,
-- ts 0.003, resolve 0.001 of scenarios/lookahead_class_a.lua (200 simulations).
-- Objective J = the largest over heave, pitch and roll of
-- rms / min(rms_plugins/skyhook.lua, rms_plugins/lqr.lua) per axis of the cab
-- acceleration, and ISO 2631 weighted / passive: 0.9851 after the last round.
return {
  q_acc = { 1.6581, 0.29884, 17.862 },
  q_vel = { 49.865, 7.401, 0.74632 },
  r = 0.2277,
  q_iso = { 0.55329, 0.8242, 3.8436 },
}
