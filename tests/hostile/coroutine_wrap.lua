-- expect: 3 exceeded ( && 50000000 && to load a file
local function f() while true do pcall(coroutine.wrap(f)) end end f()
