-- expect: 3 instruction budget exceeded (50000000 to load a file) in table.concat
table.concat(setmetatable({}, {__len = function() return math.maxinteger end, __index = function() return "" end}))
