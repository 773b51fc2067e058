-- expect: 3 instruction budget exceeded (50000000 to load a file) in table.unpack
table.unpack({}, 1, math.maxinteger)
