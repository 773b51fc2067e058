-- expect: 3 instruction budget exceeded (50000000 to load a file)
local h, n = ("a"):rep(8 * 2^20), ("a"):rep(4 * 2^20 - 1) .. "b"
assert(h:find(n, 1, true) == nil and h:find(n) == nil)
while true do end
