-- Gains for pid found by `cablab tune scenarios/paper_class_a.lua --controller pid` on 2026-12-14
-- (81 simulations of 15 s).  Objective J = the largest over heave, pitch and roll of
-- rms / rms_passive of the cab acceleration: 0.9975 at the start, 0.8561 tuned.
return {
  kp = { 6.1201, 90655, 46038 },
  kd = { 1031.5, 3.4954, 154.6 },
}
