-- hang.lua -- a submission whose step never returns from t = 2 s on, in C:
-- each comparison of two 16 MiB strings of NULs runs long inside the string
-- library, where no instruction count sees it, so only the process that
-- supervises the contained run ends it (past its call's time limit).
return cablab.controller {
  name = "hang",
  init = function(self) self.s = ("\0"):rep(2 ^ 24) end,
  step = function(self, s, dt)
    local z = self.s
    while s.t > 2 do local _ = z < z or z < z or z < z or z < z or z < z or z < z or z < z or z < z end
    return 0, 0, 0, 0
  end,
}
