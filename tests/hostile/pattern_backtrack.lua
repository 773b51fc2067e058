-- expect: 3 instruction budget exceeded (50000000 to load a file) in a pattern match
string.find(("a"):rep(40), ("a*"):rep(30) .. "b")
