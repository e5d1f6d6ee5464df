# filled in by the apps tests
