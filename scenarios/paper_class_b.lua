-- paper_class_b.lua -- the paper's second random-road case: an ISO 8608
-- class B road (a rural concrete road, G_q(n0) = 64e-6 m^3) at 5 m/s.
--
-- The gains in gains/ come from `cablab tune` on this scenario
-- (docs/controllers.md).
--   cablab run scenarios/paper_class_b.lua
local mpc = require "gains.class_b_mpc"
mpc.horizon, mpc.ts, mpc.resolve, mpc.preview = 15, 0.004, 0.001, true

return cablab.scenario {
  name = "Paper: class B road",
  duration = 30, dt = 0.001, settle = 1,
  road = { kind = "iso8608", class = "B", speed = 5, seed = 2, coherence = "independent" },
  actuator = { mode = "semi-active", soft = 0.2, hard = 3.0 },
  controllers = { "passive", "pid", "fuzzy_pid", "mpc", "plugins/skyhook.lua" },
  pid = require "gains.class_b_pid",
  fuzzy_pid = require "gains.class_b_fuzzy_pid",
  mpc = mpc,
  skyhook = { c_sky = 5000 },
}
