-- expect: 2 road.speed: -1 is out of range
load("return cablab.scenario{ road = { speed = -1 } }", "=/dev/zero")()
