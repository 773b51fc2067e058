# filled in by the tui layer
