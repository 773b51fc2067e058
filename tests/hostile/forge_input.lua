-- expect: 3 bad argument #2 to 'setmetatable'
local ok, e = pcall(cablab.scenario, { road = { speed = -1 } })
error(setmetatable({"anything"}, getmetatable(e)))
