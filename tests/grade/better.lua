-- better.lua -- a submission that beats the lab's skyhook: skyhook damping of
-- each cab-side mount point's absolute velocity, with the request clipped
-- into the band the damper can give now (s.band_lo, s.band_hi), so that it
-- asks only for forces the damper has.
--   c_sky   skyhook damping per mount [N s/m]
return cablab.controller {
  name = "better",
  params = { c_sky = 8000 },
  init = function(self)
    local v = self.vehicle
    self.x = { v.a1, v.a1, -v.a2, -v.a2 }
    self.y = { v.a4, -v.a3, -v.a3, v.a4 }
    self.u = { 0, 0, 0, 0 }
  end,
  step = function(self, s, dt)
    local w = s.cab_vel
    for i = 1, 4 do
      local f = -self.params.c_sky * (w.heave + self.x[i] * w.pitch + self.y[i] * w.roll)
      local lo, hi = math.min(s.band_lo[i], s.band_hi[i]), math.max(s.band_lo[i], s.band_hi[i])
      self.u[i] = math.max(lo, math.min(hi, f)) - s.mount_passive[i]
    end
    return self.u
  end,
}
