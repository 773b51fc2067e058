-- literal.lua -- a shipped paper case as the paper wrote it.
--
-- case(SCENARIO, GAINS) takes scenarios/SCENARIO.lua as it is (road,
-- duration, controllers) and puts back what the road test changed: the
-- literally read truck (lua/vehicles/paper_literal.lua), the paper's Pade
-- coherence between the tracks of a random road, and the gains tuned for
-- that truck, scenarios/gains/literal/GAINS_*.lua, with the MPC horizon
-- they were tuned with.  One function for the three cases, so a literal
-- case cannot drift from its shipped one in anything but these.
local M = {}

function M.case(scenario, gains)
  local s = require(scenario)
  local literal = "gains.literal." .. gains .. "_"
  s.name = s.name .. ", truck as printed"
  s.vehicle = "paper_literal"
  if s.road.kind == "iso8608" then s.road.coherence = "pade" end
  s.pid = require(literal .. "pid")
  s.fuzzy_pid = require(literal .. "fuzzy_pid")
  -- the MPC as its literal gains were tuned: 15 stages of 4 ms re-solved
  -- every 1 ms, rear preview (the shipped cases plan 0.6 s)
  local mpc = require(literal .. "mpc")
  mpc.horizon, mpc.ts, mpc.resolve, mpc.preview = 15, 0.004, 0.001, true
  s.mpc = mpc
  return s
end

return M
