-- expect: 3 instruction budget exceeded
print(xpcall(error, function(e) return "handled " .. e end, "plain")); xpcall(error, function() while true do end end, "x")
