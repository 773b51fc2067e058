-- expect: 3 instruction budget exceeded (50000000 to load a file) in table.move
table.move({}, 1, math.maxinteger - 1, 1)
