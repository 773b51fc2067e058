-- paper_bump.lua -- the paper's bump case: a raised-cosine bump
-- h/2 (1 - cos(2 pi x / l)), 5 cm high and 1 m long, across both tracks, at
-- 15 m/s.  The front wheels reach it 1 s into the run, the rear wheels
-- L/u = 0.33 s later; the rest of the road is flat.
--
-- Try it one-sided (a roll input): --set road.side=left
local mpc = require "gains.bump_mpc"
-- A 0.6 s horizon, 30 stages of 20 ms in 12 moves a mount (move blocking),
-- re-solved every 1 ms (docs/controllers.md, "Reached, and not").
mpc.horizon, mpc.ts, mpc.moves, mpc.resolve, mpc.preview = 30, 0.02, 12, 0.001, true

return cablab.scenario {
  name = "Paper: 5 cm bump",
  duration = 5, dt = 0.001, settle = 0.5,
  road = { kind = "bump", height = 0.05, length = 1.0, side = "both", speed = 15, bump_at = 1.0 },
  actuator = { mode = "semi-active", soft = 0.2, hard = 3.0 },
  controllers = { "passive", "pid", "fuzzy_pid", "mpc", "plugins/skyhook.lua" },
  pid = require "gains.bump_pid",
  fuzzy_pid = require "gains.bump_fuzzy_pid",
  mpc = mpc,
  skyhook = { c_sky = 5000 },
}
