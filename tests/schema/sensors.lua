-- sensors.lua -- runs print_sensors.lua for a moment.
return cablab.scenario {
  name = "what a plugin sees", duration = 0.02, settle = 0,
  controllers = { "print_sensors.lua" },
}
