# filled in by the install tests
