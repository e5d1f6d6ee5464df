#!/usr/bin/env python3
"""Runs every octometric command on the shipped cases with two binaries and compares what
they write: every file byte for byte, summary.json figure for figure (timings, memory and
other per-run measurements left out). For a change that must not alter behaviour:

  tools/compare_commands.py OLD_BINARY NEW_BINARY [--work DIR] [--cases torus wj-medium ...]

Exits 0 when everything matches, 1 with a list of the differences otherwise."""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASES = ["torus", "wj-wide", "wj-medium", "wj-narrow"]
POINTS = "0 0 0\n0.5 0.25 0.1\n1 1 1\n-0.3 0.2 0.05\n"


def commands(case):
    """(name, argv, stdin) per command, paths relative to the run's folder."""
    stl = os.path.join(ROOT, "cases", case, "input.stl")
    ini = os.path.join(ROOT, "cases", case, "case.ini")
    cfg = ["--config", ini, "--threads", "2", "--quiet"]
    # The case's own grid when it takes it from the field; a small N^3 grid otherwise.
    grid = [] if "grid-from-field" in open(ini).read() else ["--hex.grid", "12"]
    # The exports of the larger cases run to gigabytes (wj-narrow's .msh and .mesh to 4 GB
    # together): every format on the torus, fewer on the others.
    formats = {"torus": "all", "wj-narrow": "tetgen"}.get(case, "gmsh-msh,mmg,tetgen")
    formats = ["--export.formats", formats]
    return [
        ("surface", ["surface", stl, "--out", "surface"] + cfg, None),
        ("octree", ["octree", stl, "--out", "octree"] + cfg, None),
        ("skeleton", ["skeleton", stl, "--out", "skeleton"] + cfg, None),
        ("run", ["run", stl, "--out", "run"] + cfg, None),
        ("run-exports", ["run", stl, "--out", "run-exports"] + formats + cfg, None),
        ("hex", ["hex", "run/field.omf", "--surface", stl, "--out", "hex"] + grid + cfg, None),
        ("tet", ["tet", stl, "--field", "run/field.omf", "--out", "tet"] + cfg, None),
        ("export", ["export", "run/field.omf", "--out", "export", "--quiet"] + formats, None),
        ("query-cell", ["query", "run/field.omf"], POINTS),
        ("query-log", ["query", "run/field.omf", "--interpolation", "log-euclidean"], POINTS),
    ]


def measured(key):
    return key.endswith("_s") or key in ("seconds", "peak_rss_mb") or key.endswith("_mb")


def figures(node, prefix=""):
    """Flattened summary without the per-run measurements."""
    out = {}
    if isinstance(node, dict):
        for k, v in node.items():
            if prefix == "" and k in ("timing", "memory"):
                continue
            if measured(k):
                continue
            out.update(figures(v, prefix + k + "."))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out.update(figures(v, prefix + str(i) + "."))
    else:
        out[prefix[:-1]] = node
    return out


def run_all(binary, work, cases):
    for case in cases:
        d = os.path.join(work, case)
        os.makedirs(d, exist_ok=True)
        for name, argv, stdin in commands(case):
            p = subprocess.run([binary] + argv, cwd=d, input=stdin, text=True,
                               capture_output=True)
            with open(os.path.join(d, name + ".stdout"), "w") as f:
                f.write(p.stdout)
            with open(os.path.join(d, name + ".stderr"), "w") as f:
                f.write(p.stderr)
            with open(os.path.join(d, name + ".rc"), "w") as f:
                f.write(str(p.returncode) + "\n")


def compare(a, b):
    diffs = []
    for dirpath, _, files in os.walk(a):
        rel = os.path.relpath(dirpath, a)
        for f in sorted(files):
            if f.endswith(".stderr"):  # progress lines carry timings
                continue
            pa, pb = os.path.join(dirpath, f), os.path.join(b, rel, f)
            if not os.path.exists(pb):
                diffs.append(f"{rel}/{f}: only in the first run")
            elif f == "summary.json":
                fa, fb = figures(json.load(open(pa))), figures(json.load(open(pb)))
                for k in sorted(set(fa) | set(fb)):
                    if fa.get(k, "<absent>") != fb.get(k, "<absent>"):
                        diffs.append(f"{rel}/{f}: {k}: {fa.get(k, '<absent>')} != "
                                     f"{fb.get(k, '<absent>')}")
            elif open(pa, "rb").read() != open(pb, "rb").read():
                diffs.append(f"{rel}/{f}: bytes differ")
    for dirpath, _, files in os.walk(b):
        rel = os.path.relpath(dirpath, b)
        for f in files:
            if not os.path.exists(os.path.join(a, rel, f)):
                diffs.append(f"{rel}/{f}: only in the second run")
    return diffs


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--work", help="keep the runs here (default: a temporary folder)")
    ap.add_argument("--cases", nargs="*", default=CASES)
    ap.add_argument("--reuse-old", action="store_true",
                    help="the old binary's runs are already in WORK/old")
    args = ap.parse_args()
    work = args.work or tempfile.mkdtemp(prefix="octometric-compare-")
    old, new = os.path.join(work, "old"), os.path.join(work, "new")
    if not args.reuse_old:
        shutil.rmtree(old, ignore_errors=True)
        run_all(os.path.abspath(args.old), old, args.cases)
    shutil.rmtree(new, ignore_errors=True)
    run_all(os.path.abspath(args.new), new, args.cases)
    diffs = compare(old, new)
    count = sum(len([f for f in files if not f.endswith(".stderr")])
                for _, _, files in os.walk(old))
    if diffs:
        print("\n".join(diffs))
        print(f"compare: {len(diffs)} differences over {count} files in {work}")
        return 1
    print(f"compare: {count} files identical (summaries up to timings) in {work}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
