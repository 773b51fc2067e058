# filled in by the app layer
