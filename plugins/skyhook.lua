-- skyhook.lua -- skyhook damping of the cab.
--
-- Each mount asks for the force an ideal damper between the cab and the
-- sky would give at its cab-side point: F_i = -c_sky * v_i, with v_i the
-- absolute vertical velocity of cab-side mount i (cab heave, pitch and roll
-- rates through the mount's position).  The semi-active damper adds
-- the request to its passive force, so the request is F_i minus what the
-- passive curve gives now; the actuator clips the total into its
-- dissipative band, which is what makes this the "clipped" skyhook.
--
-- Parameters (scenario key `skyhook = { c_sky = ... }`, or
-- `--set skyhook.c_sky=...`):
--   c_sky   skyhook damping per mount [N s/m]
return cablab.controller {
  name = "skyhook",
  params = { c_sky = 8000 },

  init = function(self)
    local v = self.vehicle
    -- cab-side mount points (x, y) from the cab CoM: 1 FL, 2 FR, 3 RR, 4 RL
    self.x = { v.a1, v.a1, -v.a2, -v.a2 }
    self.y = { v.a4, -v.a3, -v.a3, v.a4 }
    self.u = { 0, 0, 0, 0 }
  end,

  step = function(self, s, dt)
    local c, w, x, y, u = self.params.c_sky, s.cab_vel, self.x, self.y, self.u
    for i = 1, 4 do
      local v = w.heave + x[i] * w.pitch + y[i] * w.roll
      u[i] = -c * v - s.mount_passive[i]
    end
    return u[1], u[2], u[3], u[4]
  end,
}
