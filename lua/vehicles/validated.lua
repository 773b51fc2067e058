-- A vehicle set written by `cablab calibrate` (docs/validate.md); the fields
-- not listed keep the default truck's.  Load it with `vehicle = require "..."`,
-- `vehicle = "NAME"` (for lua/vehicles/NAME.lua) or `cablab validate --vehicle`.
--
-- cablab calibrate --ruler-mm 3 --point 20:0.26183 --point 60:0.45766 --out lua/vehicles/validated.lua
--
-- G_q(n0) 1.95408e-05 m^3, independent coherence, sensor at x -0.5 m, y 0.5 m, 32 roads of 60 s from seed 1
--     20 km/h: measured 0.26183 m/s^2, simulated 0.261671 m/s^2, A_c 99.94 %
--     60 km/h: measured 0.45766 m/s^2, simulated 0.457752 m/s^2, A_c 99.98 %
-- susp_springs 1.595, ln sd 0.096 (one sd: 1.448-1.755), start 1, bounds 0.3333-2
-- mount_springs 1.282, ln sd 0.213 (one sd: 1.036-1.586), start 1, bounds 0.375-3.333
-- objective 2.334 after 19 evaluations, 969 s
return {
  susp_spring_front = 478355.1491,  -- N/m, fitted: susp_springs
  susp_spring_rear = 717532.7237,  -- N/m, fitted: susp_springs
  mount_spring_front = 76894.78113,  -- N/m, fitted: mount_springs
  mount_spring_rear = 51263.18742,  -- N/m, fitted: mount_springs
  calibration = {
    sensor = {-0.5, 0.5},  -- m from the cab's centre of mass, x forward, y left
    coherence = "independent",
    seeds = 32, seed = 1, duration = 60,
  },
}
