-- cablab_lab.lua -- helpers for lab exercises and batch studies in Lua.
--
--   local lab = require "cablab_lab"
--   local rows = lab.sweep(scenario, "skyhook.c_sky", { 1000, 2000, 4000 })
--   lab.print_sweep(rows, "skyhook", "heave")
--   lab.print_results(cablab.run(scenario))
--
-- A scenario here is a plain table in the shape of cablab.scenario{...};
-- paths are the dotted names of `--set` ("road.speed", "skyhook.c_sky").
local lab = {}

-- a deep copy, so that a sweep never changes the caller's table
function lab.copy(t)
  if type(t) ~= "table" then return t end
  local c = {}
  for k, v in pairs(t) do c[k] = lab.copy(v) end
  return c
end

-- sets a dotted path ("road.speed") in table t, making sections as needed
function lab.set(t, path, value)
  local head, rest = path:match("^([^.]+)%.(.+)$")
  if not head then
    t[path] = value
    return t
  end
  if t[head] == nil then t[head] = {} end
  lab.set(t[head], rest, value)
  return t
end

-- runs the scenario once per value of the path; returns
-- { { value = v, results = <cablab.run result> }, ... }
function lab.sweep(scenario, path, values)
  local rows = {}
  for i, v in ipairs(values) do
    rows[i] = { value = v, results = cablab.run(lab.set(lab.copy(scenario), path, v)) }
  end
  return rows
end

local function reduction(value, passive)
  if not passive or passive == 0 then return "" end
  return string.format("%+5.0f%%", (value - passive) / passive * 100)
end

-- prints RMS per axis and controller, with the change against passive
function lab.print_results(results)
  local axes = { heave = "m/s^2", pitch = "rad/s^2", roll = "rad/s^2" }
  local header = string.format("%-16s", "RMS")
  for _, r in ipairs(results) do header = header .. string.format("%-18s", r.controller) end
  print(header)
  for _, axis in ipairs({ "heave", "pitch", "roll" }) do
    local line = string.format("%-16s", axis .. " " .. axes[axis])
    local passive = results.passive and results.passive.rms[axis]
    for _, r in ipairs(results) do
      local v = r.rms[axis]
      local cell = string.format("%.4f", v)
      if r.controller ~= "passive" then cell = cell .. " " .. reduction(v, passive) end
      line = line .. string.format("%-18s", cell)
    end
    print(line)
  end
  for _, r in ipairs(results) do
    for _, f in ipairs(r.faults) do print("fault: " .. f.message) end
  end
end

-- prints one metric of one controller over a sweep (axis: heave|pitch|roll)
-- and the fraction of its force requests the damper's band clipped
function lab.print_sweep(rows, controller, axis)
  print(string.format("%-12s %-14s %-14s %-8s %s", "value", controller, "passive", "change", "clipped"))
  for _, row in ipairs(rows) do
    local r, p = row.results[controller], row.results.passive
    local v = r.rms[axis]
    local pv = p and p.rms[axis]
    print(string.format("%-12s %-14.5f %-14s %-8s %.3f", tostring(row.value), v,
                        pv and string.format("%.5f", pv) or "-", reduction(v, pv), r.clip_fraction))
  end
end

return lab
