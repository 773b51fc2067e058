-- expect: 2 road.speed: -1 is out of range
load("return cablab.scenario{\n road = { speed = -1 } }", "@/etc/passwd")()
