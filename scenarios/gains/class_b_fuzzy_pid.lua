-- Starting gains, before `cablab tune` (see docs/controllers.md).
return { kp = { 13000, 44000, 3000 }, kd = { 50, 10, 20 } }
