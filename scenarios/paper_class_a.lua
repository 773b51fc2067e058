-- paper_class_a.lua -- the paper's first random-road case: an ISO 8608
-- class A road (a good highway, G_q(n0) = 16e-6 m^3) at 10 m/s.
--
-- Every controller drives the same truck over the same road.  The gains in
-- gains/ come from `cablab tune` on this scenario (docs/controllers.md).
--   cablab run scenarios/paper_class_a.lua
--   cablab run scenarios/paper_class_a.lua --json --set duration=60
local mpc = require "gains.class_a_mpc"
-- A 0.6 s horizon, 30 stages of 20 ms in 12 moves a mount (move blocking),
-- re-solved every 1 ms (docs/controllers.md, "Reached, and not").
mpc.horizon, mpc.ts, mpc.moves, mpc.resolve, mpc.preview = 30, 0.02, 12, 0.001, true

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
