-- expect: 3 string.dump is absent
if ("").dump or string.dump then print("dump reachable") while true do end end
error("string.dump is absent")
