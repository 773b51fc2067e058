-- keys.lua -- a short run with every kind of result record: the passive
-- reference, the MPC (its own "qp" figures) and a plugin that faults (a
-- "faults" entry).  tests/test_schema.sh compares the keys of its results
-- in `run --json`, in cablab.run and in docs/cli.md.
return cablab.scenario {
  name = "schema keys",
  duration = 1.5, settle = 0.5,
  controllers = { "passive", "mpc", "plugins/nan_at_5s.lua" },
  nan_at_5s = { t_fail = 1 },
}
