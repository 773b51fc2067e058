-- lab1_passive.lua -- lab 1: the passive truck on a good road.
-- Its vehicle is the default one; --set vehicle.NAME=VALUE changes it for
-- every command of the lab (cablab lab 1 --answers --set ...).
--   cablab run scenarios/labs/lab1_passive.lua
--   cablab frf scenarios/labs/lab1_passive.lua --plot lab1_frf.png
return cablab.scenario {
  name = "Lab 1: the passive truck",
  duration = 20, dt = 0.001, settle = 1,
  road = { kind = "iso8608", class = "A", speed = 10, seed = 1 },
  controllers = { "passive" },
}
