-- rewired.lua -- a plugin that fails when the scenario that loaded it
-- could replace its cablab.controller (tests/hostile/shared_module.lua).
local ok = pcall(cablab.controller, { step = function() return 0, 0, 0, 0 end })
error(ok and "cablab.controller was not rewired" or "cablab.controller was rewired by the scenario")
