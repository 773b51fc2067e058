-- lab_skyhook_sweep.lua -- a lab exercise as a program: how much skyhook
-- damping is right?  Runs one short scenario per c_sky and prints cab
-- heave RMS against passive.  Try: cablab run lua/lab_skyhook_sweep.lua
local lab = require "cablab_lab"

local base = {
  name = "skyhook sweep, class B at 15 m/s",
  duration = 10, settle = 1,
  road = { class = "B", speed = 15, seed = 1 },
  controllers = { "passive", "plugins/skyhook.lua" },
}

local modes = cablab.modes()
print(string.format("lowest mode %.2f Hz (%s)", modes[1].freq_hz, modes[1].dominant))
lab.print_sweep(lab.sweep(base, "skyhook.c_sky", { 1000, 2000, 4000, 8000, 16000 }), "skyhook", "heave")
