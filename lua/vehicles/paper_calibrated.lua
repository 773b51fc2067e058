-- A vehicle set written by `cablab calibrate` (docs/validate.md); the fields
-- not listed keep the spec's defaults.  Load it with `vehicle = require "..."`,
-- `vehicle = "NAME"` (for lua/vehicles/NAME.lua) or `cablab validate --vehicle`.
--
-- cablab calibrate --ruler-mm 3 --point 20:0.26183 --point 60:0.45766 --sensor -0.5,0.5 --coherence independent --out lua/vehicles/paper_calibrated.lua
--
-- G_q(n0) 1.95408e-05 m^3, independent coherence, sensor at x -0.5 m, y 0.5 m, 4 roads of 30 s from seed 1
--     20 km/h: measured 0.26183 m/s^2, simulated 0.259627 m/s^2, A_c 99.16 %
--     60 km/h: measured 0.45766 m/s^2, simulated 0.462095 m/s^2, A_c 99.03 %
-- J 0.0001644 after 41 evaluations, 61 s
return {
  susp_spring_front = 165855.9847,  -- N/m, default 300000, fitted within 100000-600000
  susp_spring_rear = 342311.9215,  -- N/m, default 450000, fitted within 150000-1.2e+06
  mount_spring_front = 58902.79954,  -- N/m, default 60000, fitted within 15000-200000
  mount_spring_rear = 135043.7563,  -- N/m, default 40000, fitted within 15000-200000
  calibration = {
    sensor = {-0.5, 0.5},  -- m from the cab's centre of mass, x forward, y left
    coherence = "independent",
    seeds = 4, seed = 1, duration = 30,
  },
}
