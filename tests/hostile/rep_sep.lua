-- expect: 3 instruction budget exceeded (50000000 to load a file) in string.rep
assert(("ab"):rep(3, ",") == "ab,ab,ab" and ("x"):rep(1, "sep") == "x" and (""):rep(3, "-") == "--")
string.rep("", math.maxinteger, "-")
