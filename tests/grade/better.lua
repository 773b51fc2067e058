-- better.lua -- a submission that beats the lab's skyhook: the skyhook
-- force of each cab-side mount point, asked for only as far as the damper
-- can give it now (s.band_lo .. s.band_hi), so no request is thrown away.
--   c_sky   skyhook damping per mount [N s/m]
return cablab.controller {
  name = "better",
  params = { c_sky = 8000 },
  step = function(self, s, dt)
    if not self.points then
      local v = self.vehicle
      self.points = { { v.a1, v.a4 }, { v.a1, -v.a3 }, { -v.a2, -v.a3 }, { -v.a2, v.a4 } }
    end
    local out, w = {}, s.cab_vel
    for i, p in ipairs(self.points) do
      local want = -self.params.c_sky * (w.heave + p[1] * w.pitch + p[2] * w.roll)
      local lo, hi = s.band_lo[i], s.band_hi[i]
      if lo > hi then lo, hi = hi, lo end
      out[i] = math.min(math.max(want, lo), hi) - s.mount_passive[i]
    end
    return out
  end,
}
