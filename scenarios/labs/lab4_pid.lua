-- lab4_pid.lua -- lab 4: a PID by hand and by `cablab tune`.  The gains
-- are written out here (a copy of scenarios/gains/class_a_pid.lua) so that
-- a student edits them in place and compares.
--   cablab run scenarios/labs/lab4_pid.lua --set pid.kp=6000,1500,3000
--   cablab tune scenarios/labs/lab4_pid.lua --controller pid --set duration=5 --evaluations 20
return cablab.scenario {
  name = "Lab 4: PID by hand and by cablab tune",
  duration = 15, dt = 0.001, settle = 1,
  road = { kind = "iso8608", class = "A", speed = 10, seed = 1 },
  actuator = { mode = "semi-active", soft = 0.2, hard = 3.0 },
  controllers = { "passive", "pid" },
  pid = {
    kp = { 3.2427, 76579, 49311 },   -- on -velocity: heave N/(m/s), pitch and roll N m/(rad/s)
    kd = { 1256.4, 8.0938, 307.94 }, -- on -acceleration
  },
}
