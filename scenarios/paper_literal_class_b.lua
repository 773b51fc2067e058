-- paper_literal_class_b.lua -- scenarios/paper_class_b.lua exactly as the
-- paper wrote it: the truck read literally (lua/vehicles/paper_literal.lua),
-- the right track by the paper's Pade model, and the gains tuned for that
-- truck (scenarios/gains/literal/).  docs/validate.md says why the default
-- truck differs; this file keeps the paper's own case reproducible.
--   cablab run scenarios/paper_literal_class_b.lua
return require("literal").case("paper_class_b", "class_b")
