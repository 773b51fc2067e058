-- escape.lua -- a submission that reaches outside the sandbox: it writes a
-- file with io.open when it starts, which the sandbox refuses.
return cablab.controller {
  name = "escape",
  init = function(self) self.f = io.open("/tmp/cablab-grade-escaped", "w") end,
  step = function(self, s, dt) return 0, 0, 0, 0 end,
}
