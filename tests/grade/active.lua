-- active.lua -- an active skyhook written for a semi-active damper: it asks
-- for 40 kN s/m of skyhook force whatever the damper can give, so the band
-- takes far more off its requests than off the clipped skyhook's.
return cablab.controller {
  name = "active",
  init = function(self)
    local v = self.vehicle
    self.x = { v.a1, v.a1, -v.a2, -v.a2 }
    self.y = { v.a4, -v.a3, -v.a3, v.a4 }
    self.u = { 0, 0, 0, 0 }
  end,
  step = function(self, s, dt)
    local w = s.cab_vel
    for i = 1, 4 do self.u[i] = -40000 * (w.heave + self.x[i] * w.pitch + self.y[i] * w.roll) end
    return self.u
  end,
}
