#!/usr/bin/env python3
"""Re-bless the octree and skeleton figures of the shared models after an intended change.

    tools/bless_models.py [--cli build/apps/octometric/octometric] [--models ../shared/models]

Runs `octometric skeleton MODEL` with default options on every model listed in
tests/models/octree_expected.json (or every model in the folder with --all) and
rewrites the stored leaf count, level histogram, class counts, skeleton cell counts
and median thickness, keeping the tolerances. Prints old -> new. The test (tests/models/test_models_octree.cpp) never
writes this file.
"""
import argparse
import json
import pathlib
import subprocess
import sys
import tempfile

root = pathlib.Path(__file__).resolve().parent.parent
expected_path = root / "tests/models/octree_expected.json"
FIGURES = ["leaves", "boundary", "interior", "exterior", "levels"]
SKELETON = {"skeleton_cells": ("skeleton", "cells"), "skeleton_kept": ("skeleton", "kept"),
            "thickness_median": ("thickness", "median")}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", default=str(root / "build/apps/octometric/octometric"))
    ap.add_argument("--models", default=str(root.parent / "shared/models"))
    ap.add_argument("--all", action="store_true")
    args = ap.parse_args()
    models = pathlib.Path(args.models)
    expected = json.loads(expected_path.read_text()) if expected_path.exists() else {
        "tolerance": {"leaves": 0.03, "classes": 0.05, "levels": 0.05, "skeleton": 0.05,
                      "thickness": 0.02}, "models": {}}
    expected["tolerance"].setdefault("skeleton", 0.05)
    expected["tolerance"].setdefault("thickness", 0.02)
    names = sorted(expected["models"])
    if args.all or not names:
        names = sorted(p.name for p in models.iterdir() if p.suffix in (".stl", ".off", ".obj", ".ply"))
    for name in names:
        with tempfile.TemporaryDirectory() as tmp:
            subprocess.run([args.cli, "skeleton", str(models / name), "--out", tmp + "/run", "--quiet"],
                           check=True)
            summary = json.loads(pathlib.Path(tmp, "run", "summary.json").read_text())
        new = {k: summary["octree"][k] for k in FIGURES}
        new.update({k: summary[a][b] for k, (a, b) in SKELETON.items()})
        print(f"{name}: {expected['models'].get(name)} -> {new}")
        expected["models"][name] = new
    expected_path.write_text(json.dumps(expected, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
