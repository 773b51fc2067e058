-- expect: 3 table.sort: a table with a __len metamethod
table.sort(setmetatable({}, {__len = function() return 2^31 - 2 end}), tonumber)
