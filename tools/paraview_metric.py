"""Draw the metric field of an `octometric run` as ellipsoids on a slice, with ParaView.

    xvfb-run -a pvpython tools/paraview_metric.py DIR/metric.vtu OUT.png \
        [--slice-normal x|y|z|NX,NY,NZ] [--slice-origin X Y Z] [--max-glyphs N] \
        [--scale F] [--spacing S] [--cells solid|all] [--title TEXT] [--size W H] \
        [--focus X Y Z] [--zoom Z] [--save-glyphs GLYPHS.vtp]

Pipeline (all ParaView filters, so the same steps can be redone by hand in the GUI):
XML Unstructured Grid Reader -> Threshold class >= 1 (the solid's cells; `--cells all`
keeps the exterior too) -> Slice (a plane; default: normal z through the centre of the
grid's bounds, i.e. mid-height of the water jackets) -> Cell Centers -> Programmable
Filter (below) -> Tensor Glyph (glyph type Sphere) coloured by h3, over the sliced cells'
edges and, when DIR/surface.vtp exists, the surface's cut line; parallel camera looking
down the slice normal; PNG of --size pixels (1400 x 900). Negative numbers may be given
as they are (`--focus -8 0 0`) although pvpython rewrites them; see main().

Why a Programmable Filter: Tensor Glyph scales the glyph along each eigenvector of the
tensor by its eigenvalue (vtkTensorGlyph, ExtractEigenvalues on). The `metric` array is
M = R diag(h_k^-2) R^T, whose eigenvalues are 1/h_k^2, so glyphing M directly would draw
the sizes inverted. The filter computes the size tensor T = M^(-1/2) = R diag(h1,h2,h3) R^T
(same eigenvectors, eigenvalues the sizes h_k), stored as the 9-component point array
`sizes`, and Tensor Glyph draws T. ParaView's Sphere glyph has radius 0.5, so ScaleFactor
2F makes the ellipsoid's semi-axes F*h_k: F = 1 is the metric's unit ball
{v : v^T M v <= 1}; the default F = 0.5 draws it at half size (diameters h_k, the
element sizes asked for), which keeps the long ellipsoids mostly inside curved channels.

The filter also thins the glyphs so the picture stays readable: it visits the slice's
cells from the smallest footprint (the ellipsoid's shadow on the plane) up and keeps a
cell only when its centre and every kept one lie outside each other's footprints grown
by --spacing (1 = centres outside the other's ellipse, 2 = ellipses about touching);
if more than --max-glyphs remain, every k-th is kept.

The plane is moved by 1e-6 of the bounds' diagonal along its normal: planes through
the centre of an octree's root are cell faces, where the cut would give two polygons
(the cells on both sides) per face.

Needs ParaView's Python (Debian: paraview, python3-paraview) and a display (xvfb-run);
on Debian 12 python3-paraview cannot be installed beside python3-vtk9 (libvtk9-dev), see
tools/paraview-check.sh.
"""
import argparse
import inspect
import math
import os
import re
import sys


def choose_glyphs(points, metrics, normal, scale, spacing, max_glyphs):
    """Thin the slice's cell centres and compute their size tensors.

    points: (n, 3); metrics: (n, 3, 3) SPD. Returns (indices kept, (k, 3, 3) size tensors
    T = M^(-1/2), (k, 3) sizes h1 >= h2 >= h3). Pure numpy (runs in ParaView's filter).
    """
    import numpy as np

    n = np.asarray(normal, dtype=float)
    n = n / np.linalg.norm(n)
    helper = np.eye(3)[int(np.argmin(np.abs(n)))]
    e1 = np.cross(n, helper)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(n, e1)
    basis = np.stack([e1, e2], axis=1)  # (3, 2)

    m = 0.5 * (metrics + np.transpose(metrics, (0, 2, 1)))
    lam, vec = np.linalg.eigh(m)  # ascending eigenvalues: largest size first
    lam = np.maximum(lam, 1e-300)
    sizes = lam ** -0.5
    tensors = np.einsum("nik,nk,njk->nij", vec, sizes, vec)
    # The glyph's shadow on the plane: covariance of the ellipsoid (semi-axes F*h)
    # projected, C = F^2 E^T M^-1 E; its footprint is {d : d^T C^-1 d <= 1}.
    inv_m = np.einsum("nik,nk,njk->nij", vec, sizes ** 2, vec)
    cov = (scale ** 2) * np.einsum("ia,nij,jb->nab", basis, inv_m, basis)
    foot = np.linalg.inv(cov)  # (n, 2, 2)
    uv = (points - points.mean(axis=0)) @ basis
    area = np.sqrt(np.maximum(np.linalg.det(cov), 0.0))
    order = np.argsort(area, kind="stable")

    r2 = float(spacing) ** 2
    kept = []
    kept_uv = np.empty((0, 2))
    kept_foot = np.empty((0, 2, 2))
    # Grow the arrays in chunks so the loop stays O(n * kept) without re-allocating.
    cap = 0
    count = 0
    for i in order:
        if count:
            d = kept_uv[:count] - uv[i]
            mine = np.einsum("ka,ab,kb->k", d, foot[i], d)
            theirs = np.einsum("ka,kab,kb->k", d, kept_foot[:count], d)
            if np.any(np.minimum(mine, theirs) < r2):
                continue
        if count == cap:
            cap = max(64, 2 * cap)
            grown_uv = np.empty((cap, 2))
            grown_uv[:count] = kept_uv[:count]
            grown_foot = np.empty((cap, 2, 2))
            grown_foot[:count] = kept_foot[:count]
            kept_uv, kept_foot = grown_uv, grown_foot
        kept_uv[count] = uv[i]
        kept_foot[count] = foot[i]
        kept.append(int(i))
        count += 1
    kept = np.asarray(kept, dtype=np.int64)
    if max_glyphs > 0 and kept.size > max_glyphs:
        step = int(math.ceil(kept.size / float(max_glyphs)))
        kept = kept[::step]
    kept = np.sort(kept)
    return kept, tensors[kept], sizes[kept]


def fill_output(algorithm, params):
    """Body of the Programmable Filter: input = cell centres (points with the cells'
    arrays), output = the kept points with `sizes` (T, 9 components, the active
    tensors), h1, h2, h3, anisotropy, class, level and `metric`."""
    import numpy as np
    from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkCellArray

    src = algorithm.GetInputDataObject(0, 0)
    out = algorithm.GetOutputDataObject(0)
    if src.GetNumberOfPoints() == 0:
        return
    pd = src.GetPointData()
    pts = vtk_to_numpy(src.GetPoints().GetData()).astype(float)
    met = vtk_to_numpy(pd.GetArray("metric")).astype(float).reshape(-1, 3, 3)
    kept, tensors, sizes = choose_glyphs(pts, met, params["normal"], params["scale"],
                                         params["spacing"], params["max_glyphs"])
    new_pts = vtkPoints()
    new_pts.SetData(numpy_to_vtk(np.ascontiguousarray(pts[kept]), deep=1))
    out.SetPoints(new_pts)
    verts = vtkCellArray()
    for k in range(kept.size):
        verts.InsertNextCell(1)
        verts.InsertCellPoint(k)
    out.SetVerts(verts)
    opd = out.GetPointData()

    def add(name, values):
        arr = numpy_to_vtk(np.ascontiguousarray(values), deep=1)
        arr.SetName(name)
        opd.AddArray(arr)
        return arr

    opd.SetTensors(add("sizes", tensors.reshape(-1, 9)))
    add("h1", sizes[:, 0])
    add("h2", sizes[:, 1])
    add("h3", sizes[:, 2])
    add("anisotropy", sizes[:, 0] / sizes[:, 2])
    for name in ("class", "level", "thickness"):
        arr = pd.GetArray(name)
        if arr is not None:
            add(name, vtk_to_numpy(arr)[kept])
    add("metric", met[kept].reshape(-1, 9))


def parse_normal(text):
    axes = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}
    if text.lower() in axes:
        return axes[text.lower()]
    parts = [float(v) for v in text.replace(",", " ").split()]
    if len(parts) != 3 or math.sqrt(sum(v * v for v in parts)) == 0.0:
        raise argparse.ArgumentTypeError(f"not a direction: {text!r} (x, y, z or NX,NY,NZ)")
    return tuple(parts)


def unit(v):
    length = math.sqrt(sum(c * c for c in v))
    return [c / length for c in v]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def set_if(proxy, name, value):
    """Set a proxy property when this ParaView version has it."""
    if name in proxy.ListProperties():
        setattr(proxy, name, value)
        return True
    return False


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("vtu")
    ap.add_argument("png")
    ap.add_argument("--slice-normal", type=parse_normal, default=(0.0, 0.0, 1.0))
    ap.add_argument("--slice-origin", type=float, nargs=3, metavar=("X", "Y", "Z"),
                    help="a point of the plane (default: the centre of the bounds)")
    ap.add_argument("--max-glyphs", type=int, default=2500)
    ap.add_argument("--scale", type=float, default=0.5,
                    help="ellipsoid semi-axes = F * h_k (1: the metric's unit ball; "
                         "default 0.5: diameters h_k)")
    ap.add_argument("--spacing", type=float, default=1.5,
                    help="thinning distance, in footprints (0: no thinning)")
    ap.add_argument("--cells", choices=["solid", "all"], default="solid")
    ap.add_argument("--title")
    ap.add_argument("--size", type=int, nargs=2, default=[1400, 900], metavar=("W", "H"))
    ap.add_argument("--focus", type=float, nargs=3, metavar=("X", "Y", "Z"),
                    help="centre the picture on this point (default: the slice's centre)")
    ap.add_argument("--zoom", type=float, default=1.0,
                    help="magnify the view (1: the whole slice)")
    ap.add_argument("--save-glyphs", metavar="VTP",
                    help="also write the glyphs' polydata (to check them with numbers)")
    # pvpython rewrites a negative number argument "-16" into "--16" (vtkCLIOptions'
    # deprecated single-dash options); no option of ours starts with a digit.
    argv = [re.sub(r"^--(?=\.?[0-9])", "-", a) for a in sys.argv[1:]]
    args = ap.parse_args(argv)

    if not os.path.isfile(args.vtu):
        sys.exit(f"{args.vtu}: no such file")

    import paraview.simple as ps

    ps._DisableFirstRenderCameraReset()

    reader = ps.XMLUnstructuredGridReader(FileName=[args.vtu])
    reader.UpdatePipeline()
    info = reader.GetDataInformation()
    if info.GetNumberOfCells() == 0:
        sys.exit(f"{args.vtu}: no cells")
    for name in ("metric", "class", "h3"):
        if name not in reader.CellData.keys():
            sys.exit(f"{args.vtu}: no cell array '{name}' (not an `octometric run` metric.vtu?)")
    b = info.GetBounds()
    centre = [0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5])]
    diagonal = math.sqrt((b[1] - b[0]) ** 2 + (b[3] - b[2]) ** 2 + (b[5] - b[4]) ** 2)
    normal = unit(args.slice_normal)
    nominal = list(args.slice_origin) if args.slice_origin else list(centre)
    origin = [o + 1e-6 * diagonal * c for o, c in zip(nominal, normal)]

    cells = reader
    if args.cells == "solid":
        cells = ps.Threshold(Input=reader)
        cells.Scalars = ["CELLS", "class"]
        if not set_if(cells, "LowerThreshold", 0.5):  # ParaView < 5.10
            cells.ThresholdRange = [0.5, 2.5]
        else:
            cells.UpperThreshold = 2.5
            set_if(cells, "ThresholdMethod", "Between")

    cut = ps.Slice(Input=cells)
    cut.SliceType = "Plane"
    cut.SliceType.Origin = origin
    cut.SliceType.Normal = normal
    set_if(cut, "Triangulatetheslice", 0)
    cut.UpdatePipeline()
    cut_info = cut.GetDataInformation()
    if cut_info.GetNumberOfCells() == 0:
        sys.exit(f"{args.vtu}: the plane through {origin} with normal {normal} cuts no cell")

    centres = ps.CellCenters(Input=cut)
    set_if(centres, "VertexCells", 1)

    params = {"normal": normal, "scale": args.scale, "spacing": args.spacing,
              "max_glyphs": args.max_glyphs}
    chooser = ps.ProgrammableFilter(Input=centres)
    chooser.OutputDataSetType = "vtkPolyData"
    # The filter's script runs amid ParaView's `from ...numpy_interface.algorithms
    # import *` (which shadows max, min, abs, ...): run the functions in a namespace
    # of their own.
    source = "import math\n" + inspect.getsource(choose_glyphs) + inspect.getsource(fill_output)
    chooser.Script = (f"namespace = {{'__builtins__': __builtins__}}\n"
                      f"exec({source!r}, namespace)\n"
                      f"namespace['fill_output'](self, {params!r})\n")
    chooser.UpdatePipeline()
    glyph_count = chooser.GetDataInformation().GetNumberOfPoints()
    if "h3" not in chooser.PointData.keys():
        sys.exit(f"{args.vtu}: the glyph-choosing filter failed (see above)")
    if glyph_count == 0:
        sys.exit(f"{args.vtu}: no glyph left on the slice")

    glyphs = ps.TensorGlyph(Input=chooser, GlyphType="Sphere")
    glyphs.Tensors = ["POINTS", "sizes"]
    glyphs.Scalars = ["POINTS", "h3"]
    glyphs.ExtractEigenvalues = 1
    glyphs.ColorGlyphs = 1
    set_if(glyphs, "Colorby", "input scalars")  # ParaView 5.11's name of ColorMode
    glyphs.ScaleFactor = 2.0 * args.scale  # the Sphere glyph's radius is 0.5
    set_if(glyphs, "LimitScalingByEigenvalues", 0)
    set_if(glyphs, "ClampScaling", 0)
    glyphs.ThreeGlyphs = 0
    glyphs.Symmetric = 0
    set_if(glyphs.GlyphType, "ThetaResolution", 24)
    set_if(glyphs.GlyphType, "PhiResolution", 16)

    view = ps.CreateView("RenderView")
    view.ViewSize = list(args.size)
    set_if(view, "UseColorPaletteForBackground", 0)
    view.Background = [1.0, 1.0, 1.0]
    set_if(view, "OrientationAxesVisibility", 1)
    set_if(view, "OrientationAxesLabelColor", [0.0, 0.0, 0.0])
    ps.SetActiveView(view)

    # Context: the sliced cells' edges over a faint fill, and the surface's cut line.
    cut_display = ps.Show(cut, view)
    cut_display.ColorArrayName = ["POINTS", ""]  # solid colour (ColorBy(rep, None) fails)
    cut_display.SetRepresentationType("Surface With Edges")
    cut_display.AmbientColor = [0.9, 0.9, 0.9]
    cut_display.DiffuseColor = [0.9, 0.9, 0.9]
    cut_display.EdgeColor = [0.55, 0.55, 0.55]
    cut_display.Opacity = 0.6
    set_if(cut_display, "Ambient", 1.0)
    set_if(cut_display, "Diffuse", 0.0)

    surface_path = os.path.join(os.path.dirname(os.path.abspath(args.vtu)), "surface.vtp")
    if os.path.isfile(surface_path):
        surface = ps.XMLPolyDataReader(FileName=[surface_path])
        outline = ps.Slice(Input=surface)
        outline.SliceType = "Plane"
        outline.SliceType.Origin = origin
        outline.SliceType.Normal = normal
        outline_display = ps.Show(outline, view)
        outline_display.ColorArrayName = ["POINTS", ""]
        outline_display.AmbientColor = [0.0, 0.0, 0.0]
        outline_display.DiffuseColor = [0.0, 0.0, 0.0]
        outline_display.LineWidth = 3.0
        set_if(outline_display, "RenderLinesAsTubes", 1)  # plain wide lines show gaps
        # Lift the line a little towards the camera, off the sliced cells' fill.
        outline_display.Position = [1e-3 * diagonal * c for c in normal]

    glyph_display = ps.Show(glyphs, view)
    ps.ColorBy(glyph_display, ("POINTS", "h3"))
    lut = ps.GetColorTransferFunction("h3")
    try:
        lut.ApplyPreset("Turbo", True)
    except Exception:  # older ParaView without the preset
        lut.ApplyPreset("Jet", True)
    h3_range = chooser.PointData["h3"].GetRange()
    lut.RescaleTransferFunction(h3_range[0], h3_range[1])
    set_if(lut, "AutomaticRescaleRangeMode", "Never")
    glyph_display.SetScalarBarVisibility(view, True)
    bar = ps.GetScalarBar(lut, view)
    bar.Title = "h3, the smallest size"
    bar.ComponentTitle = ""
    bar.TitleColor = [0.0, 0.0, 0.0]
    bar.LabelColor = [0.0, 0.0, 0.0]
    set_if(bar, "TitleFontSize", 18)
    set_if(bar, "LabelFontSize", 16)
    set_if(bar, "ScalarBarLength", 0.6)
    set_if(bar, "WindowLocation", "Any Location")
    set_if(bar, "Position", [0.90, 0.2])
    set_if(bar, "RangeLabelFormat", "%-#.3g")
    # A white box behind the bar and the title, for zoomed views that run under them.
    set_if(bar, "DrawBackground", 1)
    set_if(bar, "BackgroundColor", [1.0, 1.0, 1.0, 0.85])
    set_if(bar, "BackgroundPadding", 8.0)

    axis_names = {(1.0, 0.0, 0.0): "x", (0.0, 1.0, 0.0): "y", (0.0, 0.0, 1.0): "z"}
    plane_name = axis_names.get(tuple(args.slice_normal))
    if plane_name:
        where = f"{plane_name} = {nominal['xyz'.index(plane_name)]:.4g}"
    else:
        where = "through ({:.4g}, {:.4g}, {:.4g})".format(*nominal)
    title = args.title or os.path.basename(os.path.dirname(os.path.abspath(args.vtu)))
    text = ps.Text(Text=(
        f"{title}: metric ellipsoids on the slice {where}\n"
        f"{glyph_count} of {cut_info.GetNumberOfCells()} sliced cells, "
        f"semi-axes {args.scale:g} x (h1, h2, h3), colour h3"))
    text_display = ps.Show(text, view)
    text_display.Color = [0.0, 0.0, 0.0]
    set_if(text_display, "FontSize", 18)
    set_if(text_display, "WindowLocation", "Upper Left Corner")
    set_if(text_display, "BackgroundColor", [1.0, 1.0, 1.0, 0.85])
    set_if(text_display, "Padding", 4)

    # Parallel camera down the normal, framing the slice (left of the colour bar).
    up_hint = [0.0, 0.0, 1.0] if abs(normal[2]) < 0.9 else [0.0, 1.0, 0.0]
    right = unit(cross(up_hint, normal))
    up = cross(normal, right)
    cb = cut_info.GetBounds()
    corners = [[x, y, z] for x in cb[0:2] for y in cb[2:4] for z in cb[4:6]]
    us = [dot(c, right) for c in corners]
    vs = [dot(c, up) for c in corners]
    width, height = max(us) - min(us), max(vs) - min(vs)
    mid_u, mid_v = 0.5 * (max(us) + min(us)), 0.5 * (max(vs) + min(vs))
    aspect = args.size[0] / float(args.size[1])
    usable = 0.84  # of the width, the rest for the colour bar
    half_height = 1.06 * max(0.5 * height / 0.86, 0.5 * width / (aspect * usable))
    half_height /= args.zoom
    if args.focus:
        mid_u, mid_v = dot(args.focus, right), dot(args.focus, up)
    shift_u = (1.0 - usable) * half_height * aspect  # content centred in the usable part
    shift_v = 0.04 * half_height  # and a little below the title
    w_dist = dot(origin, normal)
    focal = [mid_u * r + mid_v * u + w_dist * n for r, u, n in zip(right, up, normal)]
    focal = [f + shift_u * r + shift_v * u for f, r, u in zip(focal, right, up)]
    view.CameraParallelProjection = 1
    view.CameraFocalPoint = focal
    view.CameraPosition = [f + diagonal * n for f, n in zip(focal, normal)]
    view.CameraViewUp = up
    view.CameraParallelScale = half_height

    if args.save_glyphs:
        ps.SaveData(args.save_glyphs, proxy=glyphs)
    ps.Render(view)
    ps.SaveScreenshot(args.png, view, ImageResolution=list(args.size))
    print(f"{args.png}: {glyph_count} ellipsoids on {cut_info.GetNumberOfCells()} sliced "
          f"cells, plane origin ({origin[0]:.6g}, {origin[1]:.6g}, {origin[2]:.6g}) "
          f"normal ({normal[0]:.3g}, {normal[1]:.3g}, {normal[2]:.3g}), "
          f"h3 in [{h3_range[0]:.4g}, {h3_range[1]:.4g}]")


if __name__ == "__main__":
    # ParaView runs a Programmable Filter's script in __main__'s namespace, after a
    # `from vtkmodules.numpy_interface.algorithms import *` that rebinds max, min, abs,
    # cross, ... there; so main() runs from this file imported as a module of its own.
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    sys.dont_write_bytecode = True  # no tools/__pycache__ left in the work tree
    import paraview_metric

    paraview_metric.main()
