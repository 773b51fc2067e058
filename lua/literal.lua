-- literal.lua -- a shipped paper case as the paper wrote it.
--
-- case(SCENARIO, GAINS) takes scenarios/SCENARIO.lua as it is (road,
-- duration, controllers, horizons) and puts back what the road test
-- changed: the literally read truck (lua/vehicles/paper_literal.lua), the
-- paper's Pade coherence between the tracks of a random road, and the
-- gains tuned for that truck, scenarios/gains/literal/GAINS_*.lua.  One
-- function for the three cases, so a literal case cannot drift from its
-- shipped one in anything but these.
local M = {}

function M.case(scenario, gains)
  local s = require(scenario)
  local literal = "gains.literal." .. gains .. "_"
  s.name = s.name .. ", truck as printed"
  s.vehicle = "paper_literal"
  if s.road.kind == "iso8608" then s.road.coherence = "pade" end
  s.pid = require(literal .. "pid")
  s.fuzzy_pid = require(literal .. "fuzzy_pid")
  local mpc = require(literal .. "mpc")
  mpc.horizon, mpc.ts, mpc.resolve, mpc.preview = s.mpc.horizon, s.mpc.ts, s.mpc.resolve, s.mpc.preview
  s.mpc = mpc
  return s
end

return M
