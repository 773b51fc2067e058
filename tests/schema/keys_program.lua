-- keys_program.lua -- prints the key paths of every record cablab.run
-- returns for keys.lua, one per line ("rms.heave", "faults[].t"): the Lua
-- side of tests/test_schema.sh.
local results = cablab.run(require("keys"))
local seen = {}

local function walk(t, prefix)
  local n = 0
  for k, v in pairs(t) do
    n = n + 1
    local path
    if math.type(k) == "integer" then path = prefix .. "[]" else path = prefix .. (prefix == "" and "" or ".") .. k end
    if type(v) == "table" then walk(v, path) else seen[path] = true end
  end
  if n == 0 and prefix ~= "" then seen[prefix] = true end
end

for _, record in ipairs(results) do walk(record, "") end
local paths = {}
for p in pairs(seen) do paths[#paths + 1] = p end
table.sort(paths)
for _, p in ipairs(paths) do print(p) end
