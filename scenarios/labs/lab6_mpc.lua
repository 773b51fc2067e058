-- lab6_mpc.lua -- lab 6: MPC weights, horizon and constraints against the
-- clipped skyhook, from the built-in MPC settings (docs/controllers.md).
--   cablab run scenarios/labs/lab6_mpc.lua --set mpc.horizon=10
--   cablab run scenarios/labs/lab6_mpc.lua --set mpc.band_horizon=false
return cablab.scenario {
  name = "Lab 6: MPC against skyhook",
  duration = 10, dt = 0.001, settle = 1,
  road = { kind = "iso8608", class = "A", speed = 10, seed = 1 },
  actuator = { mode = "semi-active", soft = 0.2, hard = 3.0 },
  controllers = { "passive", "plugins/skyhook.lua", "mpc" },
  skyhook = { c_sky = 5000 },
  mpc = { horizon = 20, ts = 0.005 },
}
