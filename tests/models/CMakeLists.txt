# filled in by the models tests
