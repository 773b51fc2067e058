-- active.lua -- an active heave skyhook written for a semi-active damper:
-- it asks each mount for 40 kN s/m of cab heave damping whatever the
-- damper can give, so the band takes far more off its requests than off
-- the clipped skyhook's.
return cablab.controller {
  name = "active",
  step = function(self, s, dt)
    local f = -40000 * s.cab_vel.heave
    return f, f, f, f
  end,
}
