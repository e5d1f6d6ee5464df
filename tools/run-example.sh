#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job on a shipped case:
#   tools/run-example.sh [CASE]      (default: wj-medium; output in out/CASE/)
# The command (surface, octree, ...) is the one the case's expected.json names.
# The build is quiet (its log goes to BUILD/build.log and is shown only if it fails); the
# tool's stage lines show; the end says what came out and what to run next.
# Exit codes: 2 no such case; otherwise the build's or the tool's own exit code.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
case_name="${1:-wj-medium}"
case_dir="$root/cases/$case_name"
if [ ! -f "$case_dir/expected.json" ]; then
  echo "run-example: no case '$case_name' in $root/cases" >&2
  exit 2
fi
build="${OCTOMETRIC_BUILD_DIR:-$root/build}"
cli="$build/apps/octometric/octometric"
out="$root/out/$case_name"
python=/usr/bin/python3
[ -x "$python" ] || python=python3

# Packages first, in the open: apt (and sudo's password prompt, if any) must be seen.
"$root/tools/install-deps.sh"

mkdir -p "$build"
log="$build/build.log"
echo "run-example: building into ${build#"$root"/}/ (the first build takes about 15 minutes" \
  "on 2 cores; later ones only what changed; log: ${log#"$root"/})..." >&2
start=$SECONDS
rc=0
"$root/tools/build.sh" >"$log" 2>&1 || rc=$?
if [ "$rc" != 0 ]; then
  # From the first failure on (ninja's progress lines before it say nothing), at most 80.
  first=$(grep -n -m1 -E '^FAILED:|error:|Error' "$log" | cut -d: -f1 || true)
  echo "run-example: the build failed (exit code $rc); from $log:" >&2
  if [ -n "$first" ]; then sed -n "${first},$((first + 79))p" "$log" >&2; else tail -n 60 "$log" >&2; fi
  exit "$rc"
fi
echo "run-example: built in $((SECONDS - start)) s." >&2

command=$("$python" -c 'import json,sys; print(json.load(open(sys.argv[1]))["command"])' \
  "$case_dir/expected.json")
echo "run-example: octometric $command cases/$case_name/input.stl" \
  "--config cases/$case_name/case.ini --out out/$case_name" >&2
start=$SECONDS
rc=0
"$cli" "$command" "$case_dir/input.stl" --config "$case_dir/case.ini" --out "$out" || rc=$?
if [ "$rc" != 0 ]; then
  echo "run-example: octometric $command failed (exit code $rc; 2 bad option, 3 bad input," \
    "4 resource limit)." >&2
  exit "$rc"
fi

# The result in a few sentences, from summary.json, and the next commands to run.
"$python" - "$root" "$case_name" "$command" "$((SECONDS - start))" "$cli" <<'EOF'
import configparser, json, os, re, subprocess, sys, textwrap

root, case, command, seconds, cli = sys.argv[1:6]
out = os.path.join(root, "out", case)
rel = lambda p: os.path.relpath(p, root)
try:
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
except (OSError, ValueError) as e:
    sys.exit(f"run-example: no readable summary in {rel(out)}: {e}")


def get(key, default=None):
    node = s
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            return default
        node = node[part]
    return node


def n(x):
    return f"{x:,}" if isinstance(x, int) else f"{x:.3g}"


def pct(x):
    return f"{100 * x:.0f}%"


def pct2(x):
    return f"{100 * x:.2g}%"


lines = []
tri = get("surface.triangles")
if tri is not None:
    genus = get("surface.genus")
    g = f", genus {', '.join(str(v) for v in genus)}" if isinstance(genus, list) else ""
    comp = get("surface.components", 0)
    lines.append(f"the surface has {n(tri)} triangles in {n(comp)} "
                 f"component{'s' if comp != 1 else ''}{g} and "
                 f"{n(get('surface.open_edges', 0))} open edges")
leaves = get("octree.leaves")
if leaves is not None:
    lines.append(f"the octree has {n(leaves)} leaves ({n(get('octree.boundary', 0))} boundary, "
                 f"{n(get('octree.interior', 0))} interior)")
kept = get("skeleton.kept")
if kept is not None:
    lines.append(f"the skeleton keeps {n(kept)} cells, median thickness "
                 f"{n(get('thickness.median', 0.0))}")
if get("metric.h_min") is not None:
    lines.append(f"the metric asks for sizes from {n(get('metric.h_min'))} to "
                 f"{n(get('metric.h_max'))}, anisotropy up to "
                 f"{n(get('metric.max_anisotropy', 0.0))}")
inside = get("hex.elements_inside")
if inside is not None:
    cells = get("hex.grid_cells")
    grid = " × ".join(str(c) for c in cells) if isinstance(cells, list) else n(get("hex.grid", 0))
    inv = get("hex.inverted_inside", 0)
    lines.append(f"the {grid} overlay grid, relocated in the metric, has {n(inside)} hexes "
                 f"inside the solid ({n(get('hex.elements_inside_before', 0))} before), "
                 f"{'none' if inv == 0 else n(inv)} inverted, min scaled Jacobian "
                 f"{n(get('hex.min_scaled_jacobian', 0.0))}, "
                 f"{pct(get('hex.metric_length_in_range', 0.0))} of their edges of metric "
                 f"length in [1/√2, √2] ({pct(get('hex.metric_length_in_range_before', 0.0))} "
                 f"before)")
fitted = get("hexfit.elements")
if fitted is not None:
    lines.append(f"the body-fitted mesh has {n(fitted)} hexes ({n(get('hexfit.core_elements'))} "
                 f"core, the rest one buffer layer on the surface), "
                 f"{'none' if get('hexfit.inverted', 0) == 0 else n(get('hexfit.inverted'))} "
                 f"inverted, min scaled Jacobian {n(get('hexfit.min_scaled_jacobian', 0.0))}, "
                 f"{pct2(get('hexfit.sj_below_0_3', 0.0))} below 0.3, its boundary within "
                 f"{pct2(get('hexfit.hausdorff', 0.0))} of the surface's diagonal, its volume "
                 f"{pct2(get('hexfit.volume_error', 0.0))} off")
say = lambda text: print(textwrap.fill(text, 92, break_on_hyphens=False))
print()
say(f"run-example: {case} done in {seconds} s: " + "; ".join(lines) + ".")

iterations = get("hex.relax_iterations")
if iterations is not None:
    # The cap: the case's hex.max-iterations, else the command line's default.
    ini = configparser.ConfigParser(inline_comment_prefixes=("#", ";"), strict=False)
    ini.read(os.path.join(root, "cases", case, "case.ini"))
    cap, where = ini.get("hex", "max-iterations", fallback=None), f"cases/{case}/case.ini"
    default = None
    try:
        help_text = subprocess.run([cli, "run", "--help"], capture_output=True, text=True,
                                   timeout=30).stdout
        m = re.search(r"hex\.max-iterations\D*?(\d+)", help_text)
        default = m.group(1) if m else None
    except (OSError, subprocess.SubprocessError):
        pass
    if cap is None:
        cap, where = default, "the default"
    move = get("hex.max_relative_move")
    if get("hex.converged"):
        say(f"Relocation converged in {n(iterations)} iterations.")
    elif cap is not None and iterations >= int(cap):
        tail = f" ({where}; the default is {default})" if where != "the default" and default \
            else f" ({where})"
        last = f"; its last iteration still moved a vertex by {100 * move:.2g}% of its edge" \
            if move is not None else ""
        say(f"Relocation stopped at the iteration cap, hex.max-iterations = {cap}{tail}, "
              f"before converging{last}.")
    else:
        say(f"Relocation did not converge in {n(iterations)} iterations.")

files = sorted(os.listdir(out))
print(f"Written to {rel(out)}/: {' '.join(files)}.")
print("\nNext:")
print(f"  all figures:  {rel(out)}/summary.json (the keys: README.md and doc/*.md)")
if "field.omf" in files:
    point = None
    try:
        with open(os.path.join(root, "cases", case, "truth.json")) as f:
            point = json.load(f)["probes"][0]["point"]
    except (OSError, ValueError, KeyError, IndexError):
        lo, hi = get("surface.bbox_min"), get("surface.bbox_max")
        if isinstance(lo, list) and isinstance(hi, list):
            point = [(a + b) / 2 for a, b in zip(lo, hi)]
    xyz = " ".join(f"{c:g}" for c in point) if point else "x y z"
    print(f"  query it:     {rel(cli)} query {rel(out)}/field.omf <<< \"{xyz}\"")
look = []
if "metric.vtu" in files:
    look.append(f"ParaView: {rel(out)}/metric.vtu, Tensor Glyph on `metric`")
if "hex_mesh.vtu" in files:
    look.append(f"xvfb-run -a /usr/bin/python3 tools/render_hex.py {rel(out)} hex_mesh.png "
                "--fit --keep-below z 0")
if "hex_interior.vtu" in files:
    look.append(f"xvfb-run -a /usr/bin/python3 tools/render_hex.py {rel(out)} hex.png")
elif "surface.vtp" in files:
    look.append(f"xvfb-run -a /usr/bin/python3 tools/render_surface.py {rel(out)}/surface.vtp "
                "surface.png --array k1")
if look:
    print("  look at it:   " + "\n                ".join(look) + "   (doc/viewing.md)")
if iterations is not None and not get("hex.converged"):
    higher = max(int(default or 0), 2 * int(iterations))
    print(f"  run longer:   {rel(cli)} {command} cases/{case}/input.stl --config "
          f"cases/{case}/case.ini --out out/{case}-{higher} --hex.max-iterations {higher}")
EOF
