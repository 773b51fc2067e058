-- expect: 3 cablab.controller was not rewired
cablab.controller = function() error("rewired") end
return cablab.scenario { duration = 2, controllers = { "passive", "plugins/rewired.lua" } }
