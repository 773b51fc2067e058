-- lab_skyhook_sweep.lua -- a lab exercise as a program: how much skyhook
-- damping is right?  Runs one short scenario per c_sky and prints cab
-- heave RMS against passive.  Try: cablab run lua/lab_skyhook_sweep.lua
-- or, for a spreadsheet of the rows: ... --out sweep.csv (or sweep.jsonl)
local lab = require "cablab_lab"

local base = {
  name = "skyhook sweep, class B at 15 m/s",
  duration = 10, settle = 1,
  road = { class = "B", speed = 15, seed = 1 },
  controllers = { "passive", "plugins/skyhook.lua" },
}

local modes = cablab.modes()
print(string.format("lowest mode %.2f Hz (%s)", modes[1].freq_hz, modes[1].dominant))
local rows = lab.sweep(base, "skyhook.c_sky", { 1000, 2000, 4000, 8000, 16000 })
lab.print_sweep(rows, "skyhook", "heave")
if cablab.has_output() then
  for _, row in ipairs(rows) do
    local sky, passive = row.results.skyhook, row.results.passive
    cablab.output {
      c_sky = row.value,
      heave = sky.rms.heave, pitch = sky.rms.pitch, roll = sky.rms.roll,
      passive_heave = passive.rms.heave,
      heave_change_pct = (sky.rms.heave - passive.rms.heave) / passive.rms.heave * 100,
      clipped = sky.clip_fraction,
    }
  end
end
