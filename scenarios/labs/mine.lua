-- mine.lua -- lab 7's starting point: a skyhook on cab heave only.  Copy
-- it, change step(), and compare it with the others.
--   gain   skyhook damping of cab heave, shared by the four mounts [N s/m]
return cablab.controller {
  name = "mine",
  params = { gain = 4000 },
  init = function(self)
    self.u = { 0, 0, 0, 0 }
  end,
  step = function(self, s, dt)
    for i = 1, 4 do
      -- the request is what the damper adds to its passive force
      self.u[i] = -self.params.gain * s.cab_vel.heave / 4 - s.mount_passive[i]
    end
    return self.u
  end,
}
