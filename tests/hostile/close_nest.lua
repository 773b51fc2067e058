-- expect: 3 close_nest.lua:9: coroutine.close: nested more than 200 deep
-- 30 000 coroutines, each with a pending __close that closes the one
-- before: Lua 5.4.4 runs them nested on the C stack without counting
local prev
for i = 1, 30000 do
  local p = prev
  local co = coroutine.create(function()
    local x <close> = setmetatable({}, { __close = function()
      if p then coroutine.close(p) end end })
    coroutine.yield()
  end)
  coroutine.resume(co)
  prev = co
end
coroutine.close(prev)
return cablab.scenario { duration = 2 }
