-- Gains for pid found by `cablab tune scenarios/paper_class_b.lua --controller pid` on 2026-12-14
-- (81 simulations of 15 s).  Objective J = the largest over heave, pitch and roll of
-- rms / rms_passive of the cab acceleration: 0.9863 at the start, 0.8861 tuned.
return {
  kp = { 6474.9, 23920, 17495 },
  kd = { 468.35, 1.4153, 220.14 },
}
