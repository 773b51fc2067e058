-- lqr.lua -- a clipped linear-quadratic regulator of the cab, from the
-- truck's own linear model (cablab.lqr solves the Riccati equation).
--
-- The regulator minimises the MPC's stage cost over an infinite horizon:
-- weighted cab heave, pitch and roll acceleration and velocity plus r per
-- force [1/kN^2].  Its force u = -K x is on top of the linear mount damper
-- c v of the model, so the request adds c v and takes away what the real
-- damper curve gives; the semi-active band then clips it, as it clips every
-- controller.  No road knowledge, no horizon: compare it with mpc.
--
-- Parameters (scenario key `lqr = { ... }` or `--set lqr.r=...`):
--   q_acc, q_vel  weights on cab accelerations and velocities (all three axes)
--   r             weight on each force [1/kN^2]
--   ts            sample time of the design [s] (the simulation step)
return cablab.controller {
  name = "lqr",
  params = { q_acc = 1, q_vel = 50, r = 0.01, ts = 0.001 },

  init = function(self)
    local p, v = self.params, self.vehicle
    self.K = cablab.lqr(v, {
      q_acc = { p.q_acc, p.q_acc, p.q_acc },
      q_vel = { p.q_vel, p.q_vel, p.q_vel },
      r = p.r, ts = p.ts,
    })
    -- the model's linear damper per mount: mean small-velocity slope [N s/m]
    local function slope(comp, tens) return 500 * (comp[3] + tens[3]) end
    local front = slope(v.mount_damper_front_compression, v.mount_damper_front_tension)
    local rear = slope(v.mount_damper_rear_compression, v.mount_damper_rear_tension)
    self.c = { front, front, rear, rear }
    self.u = { 0, 0, 0, 0 }
  end,

  step = function(self, s, dt)
    local K, q, qd, u = self.K, s.q, s.qd, self.u
    for i = 1, 4 do
      local k, f = K[i], 0
      for j = 1, 10 do f = f - k[j] * q[j] - k[10 + j] * qd[j] end
      u[i] = f + self.c[i] * s.mount_vel[i] - s.mount_passive[i]
    end
    return u[1], u[2], u[3], u[4]
  end,
}
