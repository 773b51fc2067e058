-- Gains for fuzzy_pid found by `cablab tune scenarios/paper_class_b.lua --controller fuzzy_pid` on 2026-12-14
-- (81 simulations of 15 s).  Objective J = the largest over heave, pitch and roll of
-- rms / rms_passive of the cab acceleration: 0.9864 at the start, 0.8886 tuned.
return {
  kp = { 5112.7, 19521, 15910 },
  kd = { 371.64, 1.7951, 212.88 },
}
