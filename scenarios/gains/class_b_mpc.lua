-- Starting weights, before `cablab tune` (see docs/controllers.md).
return { q_acc = { 4.2, 0.6, 1.3 }, q_vel = { 35, 3.8, 7.7 }, r = 0.004 }
