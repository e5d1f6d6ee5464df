#!/usr/bin/python3
"""Render the interior hexes of a hex-stage run before and after relocation to a PNG:
DIR/hex_interior_before.vtu (left) and DIR/hex_interior.vtu (right) side by side, each as
its outer surface with the hex edges drawn, coloured by the cell array scaled_jacobian
with one colour scale, seen from the same camera, each titled with its hex count. With
--fit: DIR/hex_interior.vtu (left) and the body-fitted DIR/hex_mesh.vtu (right).

    xvfb-run -a /usr/bin/python3 tools/render_hex.py DIR OUT.png \
        [--range LO HI] [--azimuth DEG] [--elevation DEG] [--zoom Z] [--focus X Y Z] \
        [--keep-below AXIS VALUE] [--title TEXT] [--size W H]

DIR is the output folder of `octometric run ... --hex.grid N` or `octometric hex`.
--keep-below z 0 draws only the hexes whose centroid has z < 0, to show a section.
The colour range is [0, 1] by default (1: a cube corner; ≤ 0: inverted), so pictures of
different runs compare. Uses Debian's python3-vtk9 (installed with libvtk9-dev); needs a
display, hence xvfb-run.
"""
import argparse
import json
import os
import sys

import vtk

from vtk_png import save_png


def read_grid(path):
    if not os.path.isfile(path):
        sys.exit(f"{path}: no such file")
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    grid = reader.GetOutput()
    if grid.GetCellData().GetArray("scaled_jacobian") is None:
        sys.exit(f"{path}: no cell array scaled_jacobian")
    return grid


def keep_below(grid, axis, value):
    """The cells of `grid` whose centroid lies below `value` on `axis` (0, 1, 2)."""
    centres = vtk.vtkCellCenters()
    centres.SetInputData(grid)
    centres.Update()
    points = centres.GetOutput().GetPoints()
    ids = vtk.vtkIdTypeArray()
    for c in range(grid.GetNumberOfCells()):
        if points.GetPoint(c)[axis] < value:
            ids.InsertNextValue(c)
    selection_node = vtk.vtkSelectionNode()
    selection_node.SetFieldType(vtk.vtkSelectionNode.CELL)
    selection_node.SetContentType(vtk.vtkSelectionNode.INDICES)
    selection_node.SetSelectionList(ids)
    selection = vtk.vtkSelection()
    selection.AddNode(selection_node)
    extract = vtk.vtkExtractSelection()
    extract.SetInputData(0, grid)
    extract.SetInputData(1, selection)
    extract.Update()
    return extract.GetOutput()


def outer_faces(grid):
    """The faces of a set of hexes not shared by two of them (what can be seen)."""
    geometry = vtk.vtkDataSetSurfaceFilter()
    geometry.SetInputData(grid)
    geometry.Update()
    return geometry.GetOutput()


def text_actor(text, x, y, size):
    actor = vtk.vtkTextActor()
    actor.SetInput(text)
    prop = actor.GetTextProperty()
    prop.SetColor(0, 0, 0)
    prop.SetFontSize(size)
    prop.SetVerticalJustificationToTop()
    actor.SetPosition(x, y)
    return actor


def to_palette(path, colors):
    """Rewrite the PNG at `path` with a palette of `colors` (smaller files), if Pillow is
    there; the colour scale's bands are few, so they survive."""
    try:
        from PIL import Image
    except ImportError:
        print(f"{path}: full colour (no Pillow for --colors)", file=sys.stderr)
        return
    image = Image.open(path).convert("RGB")
    image.quantize(colors=colors, method=Image.Quantize.FASTOCTREE,
                   dither=Image.Dither.NONE).save(path, optimize=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir", help="output folder of a run with the hex stage")
    ap.add_argument("png")
    ap.add_argument("--range", nargs=2, type=float, default=[0.0, 1.0])
    ap.add_argument("--bands", type=int, default=10, help="colours of the scale")
    ap.add_argument("--colors", type=int, default=256,
                    help="palette of the PNG (with Pillow; 0: full colour)")
    ap.add_argument("--azimuth", type=float, default=-35.0)
    ap.add_argument("--elevation", type=float, default=35.0)
    ap.add_argument("--zoom", type=float, default=1.25)
    ap.add_argument("--focus", nargs=3, type=float, help="point to look at (default: centre)")
    ap.add_argument("--keep-below", nargs=2, metavar=("AXIS", "VALUE"))
    ap.add_argument("--title", default=None)
    ap.add_argument("--size", nargs=2, type=int, default=[1500, 660])
    ap.add_argument("--fit", action="store_true",
                    help="right: the body-fitted mesh hex_mesh.vtu (hex.fit), left: the "
                         "relocated interior hexes it was built from")
    args = ap.parse_args()

    files = (("hex_interior.vtu", "hex_mesh.vtu") if args.fit
             else ("hex_interior_before.vtu", "hex_interior.vtu"))
    grids = [read_grid(os.path.join(args.dir, f)) for f in files]
    counts = [g.GetNumberOfCells() for g in grids]
    shown = grids
    if args.keep_below:
        axis = "xyz".index(args.keep_below[0])
        shown = [keep_below(g, axis, float(args.keep_below[1])) for g in grids]

    summary = {}
    try:
        with open(os.path.join(args.dir, "summary.json")) as f:
            summary = json.load(f)
    except (OSError, ValueError):
        pass
    hex_summary = summary.get("hex", {})
    iterations = hex_summary.get("relax_iterations")

    lo, hi = args.range
    lut = vtk.vtkLookupTable()
    lut.SetHueRange(0.0, 0.667)  # red: poor or inverted ... blue: cube corners
    lut.SetNumberOfTableValues(args.bands)
    lut.SetTableRange(lo, hi)
    lut.Build()

    width, height = args.size
    win = vtk.vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(width, height)
    win.SetMultiSamples(0)

    top = 1.0 - 40.0 / height  # a strip for the title above the two views
    camera = vtk.vtkCamera()
    renderers = []
    labels = []
    for k, (grid, count) in enumerate(zip(shown, counts)):
        ren = vtk.vtkRenderer()
        ren.SetBackground(1, 1, 1)
        ren.SetViewport(0.45 * k, 0.0, 0.45 * (k + 1), top)
        ren.SetActiveCamera(camera)
        mapper = vtk.vtkPolyDataMapper()
        mapper.SetInputData(outer_faces(grid))
        mapper.SetScalarModeToUseCellFieldData()
        mapper.SelectColorArray("scaled_jacobian")
        mapper.SetLookupTable(lut)
        mapper.SetScalarRange(lo, hi)
        mapper.ScalarVisibilityOn()
        actor = vtk.vtkActor()
        actor.SetMapper(mapper)
        prop = actor.GetProperty()
        prop.EdgeVisibilityOn()
        prop.SetEdgeColor(0.1, 0.1, 0.1)
        prop.SetLineWidth(1.0)
        prop.SetAmbient(0.3)
        prop.SetDiffuse(0.75)
        ren.AddActor(actor)
        sj = grids[k].GetCellData().GetArray("scaled_jacobian").GetRange()
        stats = ""
        fit_summary = summary.get("hexfit", {})
        if args.fit:
            source = hex_summary if k == 0 else fit_summary
            mean = source.get("mean_scaled_jacobian")
        else:
            mean = hex_summary.get("mean_scaled_jacobian" + ("_before" if k == 0 else ""))
        if mean is not None:
            stats = f", mean {mean:.3f}"
        if args.fit:
            when = ("relocated overlay grid: inside" if k == 0
                    else "body-fitted mesh (core + buffer layer)")
        else:
            when = "before relocation" if k == 0 else (
                f"after relocation ({iterations} iterations)" if iterations is not None
                else "after relocation")
        what = "hexes inside" if not args.fit or k == 0 else "hexes"
        labels.append(f"{when}: {count:,} {what}\n"
                      f"scaled Jacobian min {sj[0]:.3f}{stats}")
        renderers.append(ren)
        win.AddRenderer(ren)

    # The colour bar in its own strip on the right.
    bar_ren = vtk.vtkRenderer()
    bar_ren.SetBackground(1, 1, 1)
    bar_ren.SetViewport(0.9, 0.0, 1.0, top)
    bar = vtk.vtkScalarBarActor()
    bar.SetLookupTable(lut)
    bar.SetTitle("scaled Jacobian")
    bar.SetNumberOfLabels(min(args.bands, 10) + 1)
    bar.SetLabelFormat("%.2f")
    bar.SetOrientationToVertical()
    bar.SetPosition(0.3, 0.08)
    bar.SetWidth(0.4)
    bar.SetHeight(0.64)
    bar.UnconstrainedFontSizeOn()
    for prop in (bar.GetTitleTextProperty(), bar.GetLabelTextProperty()):
        prop.SetColor(0, 0, 0)
        prop.SetFontSize(15)
        prop.BoldOff()
        prop.ItalicOff()
        prop.ShadowOff()
    bar_ren.AddActor2D(bar)
    win.AddRenderer(bar_ren)

    title = args.title
    if title is None:
        grid_n = hex_summary.get("grid")
        title = summary.get("input", os.path.basename(os.path.normpath(args.dir)))
        if os.path.isabs(title) and os.path.abspath(title).startswith(os.getcwd() + os.sep):
            title = os.path.relpath(title)
        if grid_n:
            title += f": interior hexes of the {grid_n}³ overlay grid"
        if args.keep_below:
            title += f" ({args.keep_below[0]} < {args.keep_below[1]} shown)"
    title_ren = vtk.vtkRenderer()
    title_ren.SetBackground(1, 1, 1)
    title_ren.SetViewport(0.0, top, 1.0, 1.0)
    title_ren.AddActor2D(text_actor(title, 12, 40 - 8, 20))
    win.AddRenderer(title_ren)
    for ren, label in zip(renderers, labels):
        ren.AddActor2D(text_actor(label, 12, height - 40 - 6, 17))

    # Oblique view: from -y, turned and raised; z up. The same camera for both.
    b = [0.0] * 6
    bounds = [g.GetBounds() for g in grids]
    for i in range(3):
        b[2 * i] = min(bb[2 * i] for bb in bounds)
        b[2 * i + 1] = max(bb[2 * i + 1] for bb in bounds)
    centre = [0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5])]
    camera.SetFocalPoint(*centre)
    camera.SetPosition(centre[0], centre[1] - 3 * (b[3] - b[2] + b[1] - b[0]), centre[2])
    camera.SetViewUp(0, 0, 1)
    camera.Azimuth(args.azimuth)
    camera.Elevation(args.elevation)
    camera.OrthogonalizeViewUp()
    renderers[1].ResetCamera(b)
    if args.focus:
        shift = [f - c for f, c in zip(args.focus, camera.GetFocalPoint())]
        camera.SetFocalPoint(*args.focus)
        camera.SetPosition(*[p + d for p, d in zip(camera.GetPosition(), shift)])
    camera.Zoom(args.zoom)
    for ren in renderers:
        ren.ResetCameraClippingRange(b)
    save_png(win, args.png)
    if args.colors > 0:
        to_palette(args.png, args.colors)


if __name__ == "__main__":
    main()
