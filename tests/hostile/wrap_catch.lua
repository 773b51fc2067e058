-- expect: 3 wrap_catch.lua:4: instruction budget exceeded (50000000 to load a file)
-- the budget error raised in a coroutine, caught by a pcall outside it:
-- the load must still fail, and cablab.run after it must not run
pcall(coroutine.wrap(function() while true do end end))
cablab.run(cablab.scenario { duration = 2 })
return cablab.scenario { duration = 2 }
