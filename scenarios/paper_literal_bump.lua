-- paper_literal_bump.lua -- scenarios/paper_bump.lua exactly as the
-- paper wrote it: the truck read literally (lua/vehicles/paper_literal.lua)
-- and the gains tuned for that truck (scenarios/gains/literal/).  docs/validate.md says why the default
-- truck differs; this file keeps the paper's own case reproducible.
--   cablab run scenarios/paper_literal_bump.lua
return require("literal").case("paper_bump", "bump")
