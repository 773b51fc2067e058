-- expect: 3 instruction budget exceeded (50000000 to load a file) in table.insert
local n = 0
table.insert(setmetatable({}, {__len = function() n = n + 1; return n == 1 and 1 or math.maxinteger - 1 end}), 1, 1)
table.insert(setmetatable({}, {__len = function() return math.maxinteger - 1 end}), 1, 1)
