-- Gains for mpc found on 2026-12-15 by
--   cablab tune scenarios/paper_bump.lua --controller mpc --objective max --reference plugins/skyhook.lua --evaluations 80 --set duration=5 --out scenarios/gains/bump_mpc.lua
-- (80 simulations of 5 s).  Objective J = the largest over heave, pitch and roll of
-- rms / rms_plugins/skyhook.lua of the cab acceleration: 0.9908 at the start, 0.9889 tuned.
return {
  q_acc = { 0.93129, 0.19793, 5.3665 },
  q_vel = { 34.991, 27.455, 0.37386 },
  r = 0.087211,
}
