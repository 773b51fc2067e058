-- Gains for pid found on 2026-12-22 by
--   cablab tune scenarios/paper_bump.lua --controller pid --objective max --reference passive --iso --evaluations 80 --set duration=5 --out scenarios/gains/bump_pid.lua
-- (80 simulations of 5 s).  Objective J = the largest over heave, pitch and roll of
-- rms / rms_passive of the cab acceleration,
-- and ISO 2631 weighted / passive: 0.8999 at the start, 0.8752 tuned.
return {
  kp = { 2.6398e+05, 1.3337e+05, 2148.2 },
  kd = { 34.605, 13.599, 7.0352 },
}
