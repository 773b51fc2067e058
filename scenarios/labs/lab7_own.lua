-- lab7_own.lua -- lab 7: your own controller (mine.lua beside this file)
-- against skyhook, on the same road.
--   cablab run scenarios/labs/lab7_own.lua --set mine.gain=8000
return cablab.scenario {
  name = "Lab 7: your controller against skyhook",
  duration = 15, dt = 0.001, settle = 1,
  road = { kind = "iso8608", class = "A", speed = 10, seed = 1 },
  actuator = { mode = "semi-active", soft = 0.2, hard = 3.0 },
  controllers = { "passive", "plugins/skyhook.lua", "mine.lua" },
  skyhook = { c_sky = 5000 },
}
