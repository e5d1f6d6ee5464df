#!/usr/bin/python3
"""Render a surface.vtp written by `octometric surface` to a PNG, for doc/ and for
looking at results without ParaView.

    xvfb-run -a /usr/bin/python3 tools/render_surface.py DIR/surface.vtp OUT.png \
        [--array k1|k2|patch|...] [--range LO HI] [--view iso|x|y|z]

Uses Debian's python3-vtk9 (installed with libvtk9-dev); needs a display, hence xvfb-run.
The surface is coloured by the named point or cell array, feature edges drawn as lines.
"""
import argparse
import sys

import vtk

from vtk_png import save_png


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("vtp")
    ap.add_argument("png")
    ap.add_argument("--array", default="k1")
    ap.add_argument("--range", nargs=2, type=float)
    ap.add_argument("--view", default="iso", choices=["iso", "x", "y", "z"])
    ap.add_argument("--size", nargs=2, type=int, default=[900, 700])
    args = ap.parse_args()

    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(args.vtp)
    reader.Update()
    poly = reader.GetOutput()
    if poly.GetNumberOfPoints() == 0:
        sys.exit(f"{args.vtp}: no points")

    # Triangles and feature lines as two actors.
    tris = vtk.vtkPolyData()
    tris.ShallowCopy(poly)
    tris.SetLines(vtk.vtkCellArray())
    lines = vtk.vtkPolyData()
    lines.SetPoints(poly.GetPoints())
    lines.SetLines(poly.GetLines())

    mapper = vtk.vtkPolyDataMapper()
    n_lines = poly.GetNumberOfLines()
    if poly.GetPointData().GetArray(args.array):
        mapper.SetInputData(tris)
        mapper.SetScalarModeToUsePointFieldData()
        arr = poly.GetPointData().GetArray(args.array)
    elif poly.GetCellData().GetArray(args.array):
        # Cell arrays hold the lines first: keep the triangles' part.
        src = poly.GetCellData().GetArray(args.array)
        arr = vtk.vtkDoubleArray()
        arr.SetName(args.array)
        for i in range(n_lines, poly.GetNumberOfCells()):
            arr.InsertNextValue(src.GetTuple1(i))
        tris.GetCellData().Initialize()
        tris.GetCellData().AddArray(arr)
        mapper.SetInputData(tris)
        mapper.SetScalarModeToUseCellFieldData()
    else:
        sys.exit(f"{args.vtp}: no array named {args.array}")
    mapper.SelectColorArray(args.array)
    lo, hi = args.range if args.range else arr.GetRange()
    mapper.SetScalarRange(lo, hi)
    lut = vtk.vtkLookupTable()
    if args.array == "patch":
        lut.SetNumberOfTableValues(max(2, int(hi - lo + 1)))
        lut.SetHueRange(0.0, 0.9)
    else:
        lut.SetHueRange(0.667, 0.0)
    lut.Build()
    mapper.SetLookupTable(lut)
    mapper.ScalarVisibilityOn()

    actor = vtk.vtkActor()
    actor.SetMapper(mapper)
    line_mapper = vtk.vtkPolyDataMapper()
    line_mapper.SetInputData(lines)
    line_actor = vtk.vtkActor()
    line_actor.SetMapper(line_mapper)
    line_actor.GetProperty().SetColor(0, 0, 0)
    line_actor.GetProperty().SetLineWidth(2)

    bar = vtk.vtkScalarBarActor()
    bar.SetLookupTable(lut)
    bar.SetTitle(args.array)
    bar.SetNumberOfLabels(5)
    bar.GetTitleTextProperty().SetColor(0, 0, 0)
    bar.GetLabelTextProperty().SetColor(0, 0, 0)

    ren = vtk.vtkRenderer()
    ren.SetBackground(1, 1, 1)
    ren.AddActor(actor)
    if n_lines:
        ren.AddActor(line_actor)
    ren.AddActor2D(bar)
    win = vtk.vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(*args.size)
    win.AddRenderer(ren)
    cam = ren.GetActiveCamera()
    positions = {"iso": (1, -1.3, 0.9), "x": (1, 0, 0), "y": (0, -1, 0), "z": (0, 0, 1)}
    cam.SetPosition(*positions[args.view])
    cam.SetFocalPoint(0, 0, 0)
    cam.SetViewUp(0, 0, 1) if args.view != "z" else cam.SetViewUp(0, 1, 0)
    ren.ResetCamera()
    cam.Zoom(1.2)
    save_png(win, args.png)


if __name__ == "__main__":
    main()
