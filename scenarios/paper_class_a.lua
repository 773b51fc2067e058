-- paper_class_a.lua -- the paper's first random-road case: an ISO 8608
-- class A road (a good highway, G_q(n0) = 16e-6 m^3) at 10 m/s.
--
-- Every controller drives the same truck over the same road.  The gains in
-- gains/ come from `cablab tune` on this scenario (docs/controllers.md).
--   cablab run scenarios/paper_class_a.lua
--   cablab run scenarios/paper_class_a.lua --json --set duration=60
local mpc = require "gains.class_a_mpc"
mpc.horizon, mpc.ts, mpc.resolve, mpc.preview = 15, 0.004, 0.001, true

return cablab.scenario {
  name = "Paper: class A road",
  duration = 30, dt = 0.001, settle = 1,
  road = { kind = "iso8608", class = "A", speed = 10, seed = 1, coherence = "independent" },
  actuator = { mode = "semi-active", soft = 0.2, hard = 3.0 },
  controllers = { "passive", "pid", "fuzzy_pid", "mpc", "plugins/skyhook.lua" },
  pid = require "gains.class_a_pid",
  fuzzy_pid = require "gains.class_a_fuzzy_pid",
  mpc = mpc,
  skyhook = { c_sky = 5000 },
}
