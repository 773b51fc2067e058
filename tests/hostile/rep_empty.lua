-- expect: 3 instruction budget exceeded (50000000 to load a file) in string.rep
assert(string.rep("", math.maxinteger) == "" and string.rep("", math.maxinteger, "") == "")
string.rep("x", math.maxinteger // 2, "y")
