-- groundhook.lua -- groundhook damping on the frame side of the cab mounts.
--
-- Each mount asks for the force an ideal damper between the frame and the
-- ground would give at its frame-side point.  A positive mount force pushes
-- the frame down, so damping the frame point's absolute velocity v_i takes
-- F_i = +c_gnd * v_i.  As for skyhook, the request is F_i minus the passive
-- force, and the actuator keeps the total inside its dissipative band.
-- It protects the frame (and the road) rather than the driver: compare it
-- with skyhook on the same road to see the trade-off.
--
-- Parameters (scenario key `groundhook = { c_gnd = ... }`):
--   c_gnd   groundhook damping per mount [N s/m]
local Q_ZF, Q_THF, Q_PHF = 5, 6, 7   -- frame heave, pitch, roll in sensors.qd

return cablab.controller {
  name = "groundhook",
  params = { c_gnd = 4000 },

  init = function(self)
    local v = self.vehicle
    -- frame-side mount points (x, y) from the frame CoM: 1 FL, 2 FR, 3 RR, 4 RL
    self.x = { v.b1, v.b1, v.b2, v.b2 }
    self.y = { v.d4, -v.d3, -v.d3, v.d4 }
    self.u = { 0, 0, 0, 0 }
  end,

  step = function(self, s, dt)
    local c, qd, x, y, u = self.params.c_gnd, s.qd, self.x, self.y, self.u
    for i = 1, 4 do
      local v = qd[Q_ZF] + x[i] * qd[Q_THF] + y[i] * qd[Q_PHF]
      u[i] = c * v - s.mount_passive[i]
    end
    return u[1], u[2], u[3], u[4]
  end,
}
