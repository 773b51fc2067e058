-- expect: 3 exceeded ( && 50000000 && to load a file
local function f() while true do coroutine.resume(coroutine.create(f)) end end f()
