-- expect: 3 a cycle && lib/cycle_a.lua && lib/cycle_b.lua && which requires lib.cycle_a again
-- a requires b, b requires a: the loads would recurse to "C stack overflow"
require "lib.cycle_a"
return cablab.scenario { duration = 2 }
