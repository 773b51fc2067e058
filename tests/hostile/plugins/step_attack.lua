-- step_attack.lua -- a plugin whose step runs one of the hostile snippets
-- below, chosen with --set step_attack.attack=NAME (tests/test_hostile.sh):
-- each must end in the lane's fault and the fall-back to passive.
local attacks = {
  gc = [[setmetatable({}, {__gc = function() while true do end end}) collectgarbage()]],
  xpcall = [[xpcall(function() while true do end end, function() while true do end end)]],
  coroutines = [[local function f() while true do coroutine.resume(coroutine.create(f)) end end f()]],
  rep = [[string.rep("x", math.maxinteger // 2, "y")]],
  move = [[table.move({}, 1, math.maxinteger - 1, 1)]],
  insert = [[table.insert(setmetatable({}, {__len = function() return math.maxinteger - 1 end}), 1, 0)]],
  pattern = [[string.find(("a"):rep(40), ("a*"):rep(30) .. "b")]],
  loop = [[while true do end]],
  -- one comparison of two 16 MiB strings of NULs is 16 Mi calls of
  -- strcoll in C, 0.1 s: fifty of them pass between two ticks of the hook,
  -- so only the supervising process sees the time pass
  strcmp = [[local s = ("\0"):rep(2^24)
    while true do local _ = s < s or s < s or s < s or s < s or s < s or s < s or s < s or s < s end]],
  sort = [[local s, t = ("\0"):rep(2^22), {} for i = 1, 200 do t[i] = s end table.sort(t)]],
}

return cablab.controller {
  name = "step_attack",
  params = { attack = "loop" },
  init = function(self) self.run = assert(load(attacks[self.params.attack])) end,
  step = function(self)
    self.run()
    return 0, 0, 0, 0
  end,
}
