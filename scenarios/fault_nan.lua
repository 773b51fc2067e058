-- fault_nan.lua -- a controller fails at t = 5 s: its lane falls back to
-- passive and the fault is reported, the other lanes run on unaffected.
-- Try: cablab run scenarios/fault_nan.lua
return cablab.scenario {
  name = "Fault: a controller returns NaN from t = 5 s",
  duration = 10, dt = 0.001, settle = 1,
  road = { kind = "iso8608", class = "B", speed = 15, seed = 3 },
  controllers = { "passive", "plugins/skyhook.lua", "plugins/nan_at_5s.lua" },
  nan_at_5s = { t_fail = 5 },
}
