-- paper_bump.lua -- the paper's bump case: a raised-cosine bump
-- h/2 (1 - cos(2 pi x / l)), 5 cm high and 1 m long, across both tracks, at
-- 15 m/s.  The front wheels reach it 1 s into the run, the rear wheels
-- L/u = 0.33 s later; the rest of the road is flat.
--
-- Try it one-sided (a roll input): --set road.side=left
local mpc = require "gains.bump_mpc"
mpc.horizon, mpc.ts, mpc.resolve, mpc.preview = 15, 0.004, 0.001, true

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
