-- expect: 3 resulting string too large
string.rep("xx", math.maxinteger)
