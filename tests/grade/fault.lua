-- fault.lua -- a submission that returns NaN from t = 3 s on: its lane falls
-- back to passive, and the grade says "fault".
return cablab.controller {
  name = "fault",
  step = function(self, s, dt)
    if s.t > 3 then return 0 / 0, 0, 0, 0 end
    return 0, 0, 0, 0
  end,
}
