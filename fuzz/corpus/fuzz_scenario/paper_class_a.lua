-- paper_class_a.lua -- the paper's first random-road case: an ISO 8608
-- class A road (a good highway, G_q(n0) = 16e-6 m^3) at 10 m/s.
--
-- Every controller drives the same truck over the same road.
--   cablab run scenarios/paper_class_a.lua
--   cablab run scenarios/paper_class_a.lua --json --set duration=60
return cablab.scenario {
  name = "Paper: class A road",
  duration = 30, dt = 0.001, settle = 1,
  road = { kind = "iso8608", class = "A", speed = 10, seed = 1, coherence = "pade" },
  actuator = { mode = "semi-active", soft = 0.2, hard = 3.0 },
  controllers = { "passive", "pid", "fuzzy_pid", "mpc", "plugins/skyhook.lua" },
}
