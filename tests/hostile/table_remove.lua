-- expect: 3 instruction budget exceeded (50000000 to load a file) in table.remove
table.remove(setmetatable({}, {__len = function() return math.maxinteger - 1 end}), 1)
