-- paper_class_b.lua -- the paper's second random-road case: an ISO 8608
-- class B road (a rural concrete road, G_q(n0) = 64e-6 m^3) at 5 m/s.
--
-- The gains in gains/ come from `cablab tune` on this scenario
-- (docs/controllers.md).
--   cablab run scenarios/paper_class_b.lua
local mpc = require "gains.class_b_mpc"
-- A 0.6 s horizon, 30 stages of 20 ms in 12 moves a mount, as on class A,
-- re-solved every 1 ms; its gains were tuned on 20 other roads than the
-- 20 the comparisons run over (docs/controllers.md, "Reached, and not").
mpc.horizon, mpc.ts, mpc.moves, mpc.resolve, mpc.preview = 30, 0.02, 12, 0.001, true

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
