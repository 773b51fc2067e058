-- syntax.lua -- a submission with a syntax error (an "end" mistyped).
return cablab.controller {
  name = "syntax",
  step = function(self, s, dt) return 0, 0, 0, 0 en,
}
