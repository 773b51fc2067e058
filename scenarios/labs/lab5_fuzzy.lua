-- lab5_fuzzy.lua -- lab 5: the fuzzy PID against the plain PID from the
-- same starting gains K0 (the built-in defaults, docs/controllers.md), so
-- that the difference is the gain scheduling alone.  Its rule surface is
-- drawn by  cablab lab 5 --answers --plot lab5_surface.png
--   cablab run scenarios/labs/lab5_fuzzy.lua --set fuzzy_pid.ranges_heave=1,0.1,4000,200,40
return cablab.scenario {
  name = "Lab 5: fuzzy PID against PID",
  duration = 15, dt = 0.001, settle = 1,
  road = { kind = "iso8608", class = "A", speed = 10, seed = 1 },
  actuator = { mode = "semi-active", soft = 0.2, hard = 3.0 },
  controllers = { "passive", "pid", "fuzzy_pid" },
}
