-- Gains for fuzzy_pid found on 2026-12-22 by
--   cablab tune scenarios/paper_bump.lua --controller fuzzy_pid --objective max --reference passive --iso --evaluations 80 --set duration=5 --out scenarios/gains/bump_fuzzy_pid.lua
-- (80 simulations of 5 s).  Objective J = the largest over heave, pitch and roll of
-- rms / rms_passive of the cab acceleration,
-- and ISO 2631 weighted / passive: 0.8967 at the start, 0.8749 tuned.
return {
  kp = { 2.327e+05, 1.1648e+05, 2788.1 },
  kd = { 28.485, 14.377, 4.9496 },
}
