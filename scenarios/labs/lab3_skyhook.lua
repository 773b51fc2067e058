-- lab3_skyhook.lua -- lab 3: the clipped skyhook and the semi-active band.
--   cablab run scenarios/labs/lab3_skyhook.lua
--   cablab run scenarios/labs/lab3_skyhook.lua --set actuator.mode=active --set actuator.f_max=2000
return cablab.scenario {
  name = "Lab 3: skyhook and the semi-active band",
  duration = 20, dt = 0.001, settle = 1,
  road = { kind = "iso8608", class = "A", speed = 10, seed = 1 },
  actuator = { mode = "semi-active", soft = 0.2, hard = 3.0 },
  controllers = { "passive", "plugins/skyhook.lua" },
  skyhook = { c_sky = 5000 },
}
