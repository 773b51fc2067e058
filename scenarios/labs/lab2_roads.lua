-- lab2_roads.lua -- lab 2: ISO 8608 roads, speed and the left/right
-- coherence, seen by the passive truck.
--   cablab run scenarios/labs/lab2_roads.lua --set road.speed=20
--   cablab psd scenarios/labs/lab2_roads.lua --set road.coherence=independent
return cablab.scenario {
  name = "Lab 2: the passive truck on ISO 8608 roads",
  duration = 30, dt = 0.001, settle = 1,
  road = { kind = "iso8608", class = "B", speed = 10, seed = 1, coherence = "pade" },
  controllers = { "passive" },
}
