-- expect: 3 __gc finalizers are refused
setmetatable({}, {__gc = function() while true do end end}); collectgarbage()
