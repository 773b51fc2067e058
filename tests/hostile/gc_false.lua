-- expect: 3 __gc finalizers are refused
local mt = {__gc = false}; setmetatable({}, mt); mt.__gc = function() while true do end end
