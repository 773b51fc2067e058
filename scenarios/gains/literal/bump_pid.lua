-- Gains for pid found by `cablab tune scenarios/paper_bump.lua --controller pid` on 2026-12-14
-- (80 simulations of 5 s).  Objective J = the largest over heave, pitch and roll of
-- rms / rms_passive of the cab acceleration: 0.7881 at the start, 0.6617 tuned.
return {
  kp = { 2.7191e+05, 1.2599e+05, 1829.2 },
  kd = { 35.704, 12.473, 6.1956 },
}
