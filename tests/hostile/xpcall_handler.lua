-- expect: 3 instruction budget exceeded
xpcall(function() while true do end end, function() while true do end end)
