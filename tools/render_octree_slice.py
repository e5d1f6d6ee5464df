#!/usr/bin/python3
"""Render a planar slice of an octree.vtu (from `octometric octree`) to a PNG: the
leaves cut by the plane, coloured by a cell array (default: class — exterior, interior,
boundary), with their edges, seen face-on.

    xvfb-run -a /usr/bin/python3 tools/render_octree_slice.py DIR/octree.vtu OUT.png \
        [--axis x|y|z] [--at VALUE] [--array class] [--title TEXT]

Uses Debian's python3-vtk9 (installed with libvtk9-dev); needs a display, hence xvfb-run.
"""
import argparse
import sys

import vtk

from vtk_png import save_png


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("vtu")
    ap.add_argument("png")
    ap.add_argument("--axis", default="y", choices=["x", "y", "z"])
    ap.add_argument("--at", type=float, help="plane position (default: centre)")
    ap.add_argument("--array", default="class")
    ap.add_argument("--title", default="")
    ap.add_argument("--zoom", type=float, default=1.0)
    ap.add_argument("--size", nargs=2, type=int, default=[900, 800])
    args = ap.parse_args()

    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(args.vtu)
    reader.Update()
    grid = reader.GetOutput()
    if grid.GetNumberOfCells() == 0:
        sys.exit(f"{args.vtu}: no cells")
    b = grid.GetBounds()
    axis = "xyz".index(args.axis)
    at = args.at if args.at is not None else 0.5 * (b[2 * axis] + b[2 * axis + 1])
    normal = [0.0, 0.0, 0.0]
    normal[axis] = 1.0
    origin = [0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5])]
    origin[axis] = at

    plane = vtk.vtkPlane()
    plane.SetOrigin(*origin)
    plane.SetNormal(*normal)
    cutter = vtk.vtkCutter()
    cutter.SetCutFunction(plane)
    cutter.SetInputData(grid)
    cutter.Update()
    cut = cutter.GetOutput()

    mapper = vtk.vtkDataSetMapper()
    mapper.SetInputData(cut)
    mapper.SetScalarModeToUseCellFieldData()
    mapper.SelectColorArray(args.array)
    lut = vtk.vtkLookupTable()
    if args.array == "class":
        lut.SetNumberOfTableValues(3)
        lut.SetTableValue(0, 0.85, 0.85, 0.85, 1)  # exterior: grey
        lut.SetTableValue(1, 0.2, 0.45, 0.9, 1)  # interior: blue
        lut.SetTableValue(2, 0.95, 0.55, 0.1, 1)  # boundary: orange
        lut.SetTableRange(0, 2)
        mapper.SetScalarRange(0, 2)
    else:
        arr = cut.GetCellData().GetArray(args.array)
        if arr is None:
            sys.exit(f"{args.vtu}: no cell array {args.array}")
        lut.SetHueRange(0.667, 0.0)
        mapper.SetScalarRange(*arr.GetRange())
    lut.Build()
    mapper.SetLookupTable(lut)
    actor = vtk.vtkActor()
    actor.SetMapper(mapper)
    actor.GetProperty().EdgeVisibilityOn()
    actor.GetProperty().SetEdgeColor(0.15, 0.15, 0.15)
    actor.GetProperty().SetLineWidth(0.5)
    actor.GetProperty().LightingOff()

    ren = vtk.vtkRenderer()
    ren.SetBackground(1, 1, 1)
    ren.AddActor(actor)
    if args.title:
        text = vtk.vtkTextActor()
        text.SetInput(args.title)
        text.GetTextProperty().SetColor(0, 0, 0)
        text.GetTextProperty().SetFontSize(20)
        text.SetPosition(10, 10)
        ren.AddActor2D(text)
    win = vtk.vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(*args.size)
    win.AddRenderer(ren)
    cam = ren.GetActiveCamera()
    cam.ParallelProjectionOn()
    pos = list(origin)
    pos[axis] += (b[1] - b[0]) * 2
    cam.SetPosition(*pos)
    cam.SetFocalPoint(*origin)
    cam.SetViewUp(*((0, 0, 1) if axis != 2 else (0, 1, 0)))
    ren.ResetCamera()
    cam.Zoom(args.zoom)
    save_png(win, args.png)


if __name__ == "__main__":
    main()
