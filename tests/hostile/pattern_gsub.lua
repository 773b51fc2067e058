-- expect: 3 instruction budget exceeded (50000000 to load a file) in a pattern match
local s = ("a"):rep(40); s:gsub(("a-"):rep(30) .. "b", "")
