-- Gains for mpc found on 2026-12-21 by
--   cablab tune scenarios/paper_class_a.lua --controller mpc --objective max --reference plugins/skyhook.lua,plugins/lqr.lua --iso --param mpc.q_acc --param mpc.q_vel --param mpc.r --param mpc.q_iso --evaluations 300 --set duration=15 --out scenarios/gains/class_a_mpc.lua
-- (300 simulations of 15 s).  Objective J = the largest over heave, pitch and roll of
-- rms / min(rms_plugins/skyhook.lua, rms_plugins/lqr.lua) per axis of the cab acceleration,
-- and ISO 2631 weighted / passive: 0.9929 at the start, 0.9842 tuned.
return {
  q_acc = { 1.2735, 0.26451, 19.738 },
  q_vel = { 97.277, 2.3513, 6.5013 },
  r = 0.30917,
  q_iso = { 0.53467, 0.057236, 2.7862 },
}
