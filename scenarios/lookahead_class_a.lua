-- lookahead_class_a.lua -- the class A road of paper_class_a.lua (10 m/s),
-- on a truck with a road look-ahead sensor 6 m ahead of its front axle, and
-- an MPC that takes the front wheels' road over its horizon from it
-- (mpc.front_preview).  The horizon, 30 stages of 20 ms in 12 moves a mount,
-- spans the 0.6 s the truck takes to reach the last height the sensor reads;
-- re-solved every 1 ms, as the paper class A MPC.  No controller of the
-- study had such a sensor, so its figures are reported apart
-- (docs/controllers.md, "Look-ahead preview"); skyhook and the clipped LQR
-- drive the same truck and road without using it.
--   cablab run scenarios/lookahead_class_a.lua
local mpc = require "gains.class_a_mpc_lookahead"
mpc.horizon, mpc.ts, mpc.moves, mpc.resolve = 30, 0.02, 12, 0.001
mpc.preview, mpc.front_preview = true, true

return cablab.scenario {
  name = "Class A, MPC with a 6 m road look-ahead",
  duration = 30, dt = 0.001, settle = 1,
  road = { kind = "iso8608", class = "A", speed = 10, seed = 1, coherence = "independent" },
  vehicle = { lookahead = 6 },
  actuator = { mode = "semi-active", soft = 0.2, hard = 3.0 },
  controllers = { "passive", "mpc", "plugins/skyhook.lua", "plugins/lqr.lua" },
  mpc = mpc,
  skyhook = { c_sky = 5000 },
}
