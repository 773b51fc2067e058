-- nan_at_5s.lua -- a deliberately broken controller, for fault handling.
--
-- Passive (no request) until t = 5 s, then NaN forces, as a controller with
-- a division by a vanished sensor would give.  The runner must notice,
-- switch this lane to passive, record the fault, and leave the other lanes
-- alone (scenarios/fault_nan.lua).
return cablab.controller {
  name = "nan_at_5s",
  params = { t_fail = 5 },
  step = function(self, s, dt)
    if s.t >= self.params.t_fail then
      local nan = 0 / 0
      return nan, nan, nan, nan
    end
    return 0, 0, 0, 0
  end,
}
