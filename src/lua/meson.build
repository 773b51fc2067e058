# filled in by the lua layer
