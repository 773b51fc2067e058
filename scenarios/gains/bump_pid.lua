-- Gains for pid found by `cablab tune scenarios/paper_bump.lua --controller pid` on 2026-12-14
-- (80 simulations of 5 s).  Objective J = the largest over heave, pitch and roll of
-- rms / rms_passive of the cab acceleration: 0.8212 at the start, 0.7881 tuned.
return {
  kp = { 23021, 48220, 3010.1 },
  kd = { 53.854, 7.8937, 20.219 },
}
