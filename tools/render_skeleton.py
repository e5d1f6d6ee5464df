#!/usr/bin/python3
"""Render the skeleton of an `octometric skeleton` run to a PNG: the kept skeleton cells
(DIR/skeleton.vtu, pruned == 0) coloured by a cell array (default thickness_estimate),
the pruned ones faint (or omitted), over a translucent DIR/surface.vtp, from an oblique
camera, with a colour bar and a title.

    xvfb-run -a /usr/bin/python3 tools/render_skeleton.py DIR OUT.png \
        [--array thickness_estimate|delta|separation_angle] [--range LO HI] \
        [--pruned faint|hide|show] [--azimuth DEG] [--elevation DEG] [--zoom Z] \
        [--focus X Y Z] [--surface-opacity A] [--title TEXT] [--size W H]

Uses Debian's python3-vtk9 (installed with libvtk9-dev); needs a display, hence xvfb-run.
The default colour range is the 2nd to 98th percentile of the kept cells' values, so a
few outliers do not wash out the rest; cells outside it take the end colours.
"""
import argparse
import json
import os
import sys

import vtk

from vtk_png import save_png


def read_xml(reader_class, path):
    if not os.path.isfile(path):
        sys.exit(f"{path}: no such file")
    reader = reader_class()
    reader.SetFileName(path)
    reader.Update()
    return reader.GetOutput()


def select_cells(grid, array, value):
    """The cells of `grid` whose cell array `array` equals `value`, as a new grid."""
    threshold = vtk.vtkThreshold()
    threshold.SetInputData(grid)
    threshold.SetInputArrayToProcess(0, 0, 0, vtk.vtkDataObject.FIELD_ASSOCIATION_CELLS, array)
    threshold.SetLowerThreshold(value - 0.5)
    threshold.SetUpperThreshold(value + 0.5)
    threshold.SetThresholdFunction(vtk.vtkThreshold.THRESHOLD_BETWEEN)
    threshold.Update()
    return threshold.GetOutput()


def outer_faces(grid):
    """The faces of a set of cubes not shared by two of them (what can be seen)."""
    geometry = vtk.vtkDataSetSurfaceFilter()
    geometry.SetInputData(grid)
    geometry.Update()
    return geometry.GetOutput()


def percentile(values, q):
    if not values:
        return 0.0
    values = sorted(values)
    k = min(len(values) - 1, max(0, int(round(q * (len(values) - 1)))))
    return values[k]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir", help="output folder of `octometric skeleton`")
    ap.add_argument("png")
    ap.add_argument("--array", default="thickness_estimate")
    ap.add_argument("--range", nargs=2, type=float)
    ap.add_argument("--pruned", default="faint", choices=["faint", "hide", "show"])
    ap.add_argument("--azimuth", type=float, default=-35.0)
    ap.add_argument("--elevation", type=float, default=35.0)
    ap.add_argument("--zoom", type=float, default=1.2)
    ap.add_argument("--focus", nargs=3, type=float, help="point to look at (default: centre)")
    ap.add_argument("--surface-opacity", type=float, default=0.15)
    ap.add_argument("--title", default=None)
    ap.add_argument("--size", nargs=2, type=int, default=[1200, 800])
    args = ap.parse_args()

    skeleton = read_xml(vtk.vtkXMLUnstructuredGridReader, os.path.join(args.dir, "skeleton.vtu"))
    surface = read_xml(vtk.vtkXMLPolyDataReader, os.path.join(args.dir, "surface.vtp"))
    if skeleton.GetNumberOfCells() == 0:
        sys.exit(f"{args.dir}/skeleton.vtu: no cells")
    for name in ("pruned", args.array):
        if skeleton.GetCellData().GetArray(name) is None:
            sys.exit(f"{args.dir}/skeleton.vtu: no cell array {name}")
    kept = select_cells(skeleton, "pruned", 0)
    pruned = select_cells(skeleton, "pruned", 1)

    values = kept.GetCellData().GetArray(args.array)
    if args.range:
        lo, hi = args.range
    elif values is not None and values.GetNumberOfTuples() > 0:
        v = [values.GetTuple1(i) for i in range(values.GetNumberOfTuples())]
        lo, hi = percentile(v, 0.02), percentile(v, 0.98)
    else:
        lo, hi = 0.0, 1.0
    if hi <= lo:
        hi = lo + 1e-9

    ren = vtk.vtkRenderer()
    ren.SetBackground(1, 1, 1)

    # Kept cells: opaque cubes coloured by the array (blue = thin ... red = thick).
    lut = vtk.vtkLookupTable()
    lut.SetHueRange(0.667, 0.0)
    lut.SetTableRange(lo, hi)
    lut.Build()
    kept_faces = outer_faces(kept)
    kept_mapper = vtk.vtkPolyDataMapper()
    kept_mapper.SetInputData(kept_faces)
    kept_mapper.SetScalarModeToUseCellFieldData()
    kept_mapper.SelectColorArray(args.array)
    kept_mapper.SetLookupTable(lut)
    kept_mapper.SetScalarRange(lo, hi)
    kept_mapper.ScalarVisibilityOn()
    kept_actor = vtk.vtkActor()
    kept_actor.SetMapper(kept_mapper)
    kept_actor.GetProperty().SetAmbient(0.35)
    kept_actor.GetProperty().SetDiffuse(0.75)
    ren.AddActor(kept_actor)

    # Pruned cells: faint grey (or opaque grey with --pruned show).
    if args.pruned != "hide" and pruned.GetNumberOfCells() > 0:
        pruned_mapper = vtk.vtkPolyDataMapper()
        pruned_mapper.SetInputData(outer_faces(pruned))
        pruned_mapper.ScalarVisibilityOff()
        pruned_actor = vtk.vtkActor()
        pruned_actor.SetMapper(pruned_mapper)
        pruned_actor.GetProperty().SetColor(0.45, 0.45, 0.45)
        pruned_actor.GetProperty().SetOpacity(0.15 if args.pruned == "faint" else 1.0)
        ren.AddActor(pruned_actor)

    # The surface: translucent, without its feature lines.
    tris = vtk.vtkPolyData()
    tris.SetPoints(surface.GetPoints())
    tris.SetPolys(surface.GetPolys())
    normals = vtk.vtkPolyDataNormals()
    normals.SetInputData(tris)
    normals.SplittingOff()
    normals.Update()
    surface_mapper = vtk.vtkPolyDataMapper()
    surface_mapper.SetInputConnection(normals.GetOutputPort())
    surface_mapper.ScalarVisibilityOff()
    surface_actor = vtk.vtkActor()
    surface_actor.SetMapper(surface_mapper)
    surface_actor.GetProperty().SetColor(0.75, 0.8, 0.88)
    surface_actor.GetProperty().SetOpacity(args.surface_opacity)
    surface_actor.GetProperty().SetSpecular(0.0)
    ren.AddActor(surface_actor)

    bar = vtk.vtkScalarBarActor()
    bar.SetLookupTable(lut)
    bar.SetTitle(args.array.replace("_", " "))
    bar.SetNumberOfLabels(5)
    bar.SetLabelFormat("%.3g")
    bar.SetOrientationToVertical()
    bar.SetPosition(0.89, 0.1)
    bar.SetWidth(0.07)
    bar.SetHeight(0.68)
    bar.UnconstrainedFontSizeOn()
    for prop in (bar.GetTitleTextProperty(), bar.GetLabelTextProperty()):
        prop.SetColor(0, 0, 0)
        prop.SetFontSize(16)
        prop.BoldOff()
        prop.ItalicOff()
        prop.ShadowOff()
    ren.AddActor2D(bar)

    title = args.title
    if title is None:
        title = os.path.basename(os.path.normpath(args.dir))
        try:
            with open(os.path.join(args.dir, "summary.json")) as f:
                s = json.load(f)
            sk, th = s["skeleton"], s["thickness"]
            title = (
                f"{s.get('input', title)}: skeleton, {sk['kept']} kept cells coloured by"
                f" {args.array.replace('_', ' ')}\n{sk['pruned']} cells with separation angle"
                f" < {sk['prune_angle_deg']:.0f}° pruned"
                + {"faint": " (faint grey)", "hide": " (not shown)", "show": " (grey)"}[args.pruned]
                + f"; thickness field min / median / max {th['min']:.3g} / {th['median']:.3g}"
                f" / {th['max']:.3g}"
            )
        except (OSError, KeyError, ValueError):
            pass
    text = vtk.vtkTextActor()
    text.SetInput(title)
    text.GetTextProperty().SetColor(0, 0, 0)
    text.GetTextProperty().SetFontSize(20)
    text.GetTextProperty().SetVerticalJustificationToTop()
    text.SetPosition(12, args.size[1] - 12)
    ren.AddActor2D(text)

    win = vtk.vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(*args.size)
    win.SetAlphaBitPlanes(1)
    win.SetMultiSamples(0)
    win.AddRenderer(ren)
    ren.SetUseDepthPeeling(1)
    ren.SetMaximumNumberOfPeels(8)
    ren.SetOcclusionRatio(0.0)

    # Oblique view: from -y (the bores' row in front), turned and raised; z up.
    b = surface.GetBounds()
    centre = [0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5])]
    cam = ren.GetActiveCamera()
    cam.SetFocalPoint(*centre)
    cam.SetPosition(centre[0], centre[1] - 3 * (b[3] - b[2] + b[1] - b[0]), centre[2])
    cam.SetViewUp(0, 0, 1)
    cam.Azimuth(args.azimuth)
    cam.Elevation(args.elevation)
    cam.OrthogonalizeViewUp()
    ren.ResetCamera()
    if args.focus:
        shift = [f - c for f, c in zip(args.focus, cam.GetFocalPoint())]
        cam.SetFocalPoint(*args.focus)
        cam.SetPosition(*[p + d for p, d in zip(cam.GetPosition(), shift)])
        ren.ResetCameraClippingRange()
    cam.Zoom(args.zoom)
    save_png(win, args.png)


if __name__ == "__main__":
    main()
