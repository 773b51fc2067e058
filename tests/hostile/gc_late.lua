-- expect: 3 the late __gc did not run
local mt = {}; local t = setmetatable({}, mt); rawset(mt, "__gc", function() while true do end end); t = nil; collectgarbage()
error("the late __gc did not run")
