-- expect: 3 sort_nul.lua:5: instruction budget exceeded && in table.sort
-- 200 references to one 4 MiB string of NULs: each comparison is 4 Mi
-- calls of strcoll in C, which no tick of the hook sees
local s, t = ("\0"):rep(4 * 2^20), {}
for i = 1, 200 do t[i] = s end table.sort(t)
return cablab.scenario { duration = 2 }
