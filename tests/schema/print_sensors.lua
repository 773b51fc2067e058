-- print_sensors.lua -- prints, at its first step, every field of the
-- sensor view it is given ("sensor cab_vel 3"), for tests/test_schema.sh.
return cablab.controller {
  name = "print_sensors",
  step = function(self, s)
    if not self.done then
      self.done = true
      for k, v in pairs(s) do
        local n = 1
        if type(v) == "table" then n = 0; for _ in pairs(v) do n = n + 1 end end
        print("sensor " .. k .. " " .. n)
      end
    end
    return 0, 0, 0, 0
  end,
}
