return cablab.scenario {
  name = "lqr check", duration = 15,
  road = { class = "A", speed = 10, seed = 1 },
  controllers = { "passive", "plugins/lqr.lua", "plugins/skyhook.lua" },
  skyhook = { c_sky = 5000 },
}
