#include "command_line.hpp"

#include <boost/program_options.hpp>
#include <fstream>
#include <numbers>
#include <sstream>
#include <vector>

#include "core/error.hpp"
#include "hexmesh/options.hpp"
#include "metric/options.hpp"

namespace po = boost::program_options;

namespace octometric::app {
namespace {

const char* const kUsage =
    "usage: octometric <command> INPUT --out DIR [options]\n"
    "       octometric hex FIELD.omf --surface INPUT --out DIR [options]\n"
    "       octometric tet INPUT --field FIELD.omf --out DIR [options]\n"
    "       octometric export FIELD.omf --out DIR [--export.formats LIST] [options]\n"
    "       octometric query FIELD.omf [--points FILE]\n"
    "\n"
    "Turns a triangulated solid (STL, OBJ, OFF, PLY, VTP) into an anisotropic metric\n"
    "field for meshing.\n"
    "\n"
    "commands:\n"
    "  surface    read, weld, clean, orient and check the surface; find sharp features\n"
    "             and patches; estimate curvature per patch. Writes DIR/surface.vtp and\n"
    "             DIR/summary.json.\n"
    "  octree     the surface stage, then the digital-topology octree: curvature\n"
    "             refinement, 2:1 balance, classification, separation criterion.\n"
    "             Writes DIR/surface.vtp, DIR/octree.vtu and DIR/summary.json.\n"
    "  run        every stage up to the metric field: the skeleton stage, then boundary\n"
    "             metrics, diffusion and gradation. Writes DIR/field.omf, DIR/metric.vtu,\n"
    "             DIR/surface.vtp, DIR/skeleton.vtu and DIR/summary.json. With --hex.grid N\n"
    "             or --hex.refine R it goes on to the overlay hex mesh (see hex).\n"
    "  hex        octometric hex FIELD.omf --surface INPUT --out DIR: the overlay hex mesh\n"
    "             from a saved field: an N^3 grid (--hex.grid, default 100) or a coarse\n"
    "             grid refined by pillowing and dicing (--hex.refine), spring relocation\n"
    "             in the metric, the hexes inside INPUT's solid. Writes DIR/overlay.vtu,\n"
    "             DIR/hex_interior.vtu, DIR/hex_interior_before.vtu (unrelocated) and\n"
    "             DIR/summary.json.\n"
    "  export     octometric export FIELD.omf --out DIR: the field for other meshers, on a\n"
    "             conforming tetrahedralisation of its octree: Gmsh .pos (TS/SS views) and\n"
    "             .msh 4.1 (node data, a PostView background field), MMG .mesh + .sol, TetGen\n"
    "             .b.node/.b.ele/.b.mtr (--export.formats, default all). `run` writes them\n"
    "             too when --export.formats is given.\n"
    "  query      octometric query FIELD.omf [--points FILE]: the metric at each `x y z`\n"
    "             line (stdin by default): six components and three sizes per line.\n"
    "  skeleton   the octree stage, then the chessboard distance transform, the medial-\n"
    "             axis skeleton with separation-angle pruning, and the thickness field.\n"
    "             Writes DIR/surface.vtp, DIR/octree.vtu (with delta, thickness and\n"
    "             skeleton flags), DIR/skeleton.vtu and DIR/summary.json.\n"
    "  tet        octometric tet INPUT --field FIELD.omf --out DIR: a quality tetrahedral\n"
    "             mesh of INPUT (TetGen) whose edge lengths follow FIELD's isotropic size\n"
    "             (or its smallest size everywhere: --tet.uniform). Writes DIR/tets.vtu and\n"
    "             DIR/summary.json (element count, edge length / size, quality).\n"
    "\n"
    "Run `octometric <command> --help` for the options of a command.\n"
    "\n"
    "exit codes: 0 success, 2 bad option, 3 bad input, 4 resource limit, 1 other error\n";

po::options_description stage_options(pipeline::PipelineOptions& o) {
  po::options_description surface("surface stage");
  surface.add_options()(
      "surface.weld-tolerance",
      po::value(&o.surface.weld_tolerance)->default_value(o.surface.weld_tolerance),
      "weld distance, relative to the bounding-box diagonal")(
      "surface.area-tolerance",
      po::value(&o.surface.area_tolerance)->default_value(o.surface.area_tolerance),
      "triangles with area below (tol * diagonal)^2 are degenerate")(
      "surface.feature-angle",
      po::value(&o.surface.feature_angle_deg)->default_value(o.surface.feature_angle_deg),
      "dihedral angle (degrees) above which an edge is a sharp feature")(
      "surface.orient", po::value(&o.surface.orient)->default_value(o.surface.orient),
      "orient components consistently and outward (true/false)");
  po::options_description curvature("curvature stage");
  curvature.add_options()(
      "curvature.smoothing-rings",
      po::value(&o.curvature.smoothing_rings)->default_value(o.curvature.smoothing_rings),
      "rings of neighbours over which curvature tensors are averaged (0-8)");
  po::options_description octree("octree stage");
  octree.add_options()("octree.h-min", po::value(&o.octree.h_min)->default_value(o.octree.h_min),
                       "smallest cell size, world units (0: bounding-box diagonal / 512)")(
      "octree.h-max", po::value(&o.octree.h_max)->default_value(o.octree.h_max),
      "largest cell size, world units (0: diagonal / 8)")(
      "octree.curvature-angle",
      po::value<double>()
          ->default_value(o.octree.curvature_angle * 180 / std::numbers::pi)
          ->notifier([&o](double deg) { o.octree.curvature_angle = deg * std::numbers::pi / 180; }),
      "θ of the curvature target h = θ / |κ|, degrees")(
      "octree.max-level", po::value(&o.octree.max_level)->default_value(o.octree.max_level),
      "deepest level allowed (0: from h-min)")(
      "octree.separation", po::value(&o.octree.separation)->default_value(o.octree.separation),
      "refine by the separation criterion (true/false)")(
      "octree.max-leaves", po::value(&o.octree.max_leaves)->default_value(o.octree.max_leaves),
      "leaf budget (0: from the machine's memory); exceeding it stops with exit code 4")(
      "octree.padding", po::value(&o.octree.padding)->default_value(o.octree.padding),
      "root cube padding on each side, fraction of the largest extent");
  po::options_description skeleton("skeleton stage");
  skeleton.add_options()(
      "skeleton.prune-angle",
      po::value<double>()
          ->default_value(skeleton::to_degrees(o.skeleton.prune_angle))
          ->notifier([&o](double deg) { o.skeleton.prune_angle = deg * std::numbers::pi / 180; }),
      "skeleton cells whose separation angle is below this are pruned, degrees")(
      "skeleton.thickness-from",
      po::value<std::string>()
          ->default_value(skeleton::to_string(o.skeleton.thickness_from))
          ->notifier([&o](const std::string& t) {
            o.skeleton.thickness_from = skeleton::parse_thickness_from(t);
          }),
      "thickness at skeleton cells: chessboard (2δ), centre (2 × distance from the cell "
      "centre) or euclidean (medial-ball estimate from the corners)")(
      "skeleton.solver-tolerance",
      po::value(&o.skeleton.solver_tolerance)->default_value(o.skeleton.solver_tolerance),
      "relative residual to which the thickness system is solved");
  po::options_description sizing_options(
      "sizing stage (size sources beyond the geometric metric; all off by default)");
  auto& z = o.sizing.zhu;
  auto& q = o.sizing.quadros;
  auto degrees = [](double& target) {
    return po::value<double>()
        ->default_value(skeleton::to_degrees(target))
        ->notifier([&target](double deg) { target = deg * std::numbers::pi / 180; });
  };
  sizing_options.add_options()("sizing.fixed", po::value(&z.fixed)->composing()->multitoken(),
                               "fixed size on entities, radiated (Zhu): patch:ID[,ID...]:SIZE, "
                               "box:X0,Y0,Z0,X1,Y1,Z1:SIZE or points:FILE:SIZE; repeatable")(
      "sizing.fixed-growth", po::value(&z.fixed_growth)->default_value(z.fixed_growth),
      "growth rate g of the fixed sizes")("sizing.fixed-limit",
                                          po::value(&z.fixed_limit)->default_value(z.fixed_limit),
                                          "size limit of the fixed sizes (0: octree h_max)")(
      "sizing.curvature", po::value(&z.curvature)->default_value(z.curvature)->implicit_value(true),
      "Zhu's curvature size S = 2 sin(θ/2) / ρ_max on the surface, radiated")(
      "sizing.curvature-angle", degrees(z.curvature_angle),
      "θ of the curvature size function, degrees")(
      "sizing.curvature-growth", po::value(&z.curvature_growth)->default_value(z.curvature_growth),
      "growth rate of the curvature sizes")(
      "sizing.curvature-limit", po::value(&z.curvature_limit)->default_value(z.curvature_limit),
      "size limit of the curvature sizes (0: octree h_max)")(
      "sizing.proximity", po::value(&z.proximity)->default_value(z.proximity)->implicit_value(true),
      "Zhu's proximity size S = gap / N (face-face, and edge-edge within a patch), radiated")(
      "sizing.proximity-cells", po::value(&z.proximity_cells)->default_value(z.proximity_cells),
      "N: cells across a gap")(
      "sizing.proximity-side",
      po::value<std::string>()
          ->default_value(sizing::to_string(z.proximity_side))
          ->notifier(
              [&z](const std::string& t) { z.proximity_side = sizing::parse_proximity_side(t); }),
      "where face-face gaps are measured: inside (through the solid), outside or both")(
      "sizing.proximity-edges",
      po::value(&z.proximity_edges)->default_value(z.proximity_edges)->implicit_value(true),
      "also the edge-edge gaps across each patch")(
      "sizing.proximity-growth", po::value(&z.proximity_growth)->default_value(z.proximity_growth),
      "growth rate of the proximity sizes")(
      "sizing.proximity-limit", po::value(&z.proximity_limit)->default_value(z.proximity_limit),
      "size limit of the proximity sizes (0: octree h_max)")(
      "sizing.growth-law",
      po::value<std::string>()
          ->default_value(sizing::to_string(z.growth_law))
          ->notifier([&z](const std::string& t) { z.growth_law = sizing::parse_growth_law(t); }),
      "how radiated sizes grow with distance R: zhu-loop (the paper's loop, closed form) or "
      "linear (s + (g - 1) R)")(
      "sizing.skeleton-sources",
      po::value(&q.skeleton_sources)->default_value(q.skeleton_sources)->implicit_value(true),
      "Quadros: source points on the medial skeleton, size tau / sizing.cells-across")(
      "sizing.curvature-sources",
      po::value(&q.curvature_sources)->default_value(q.curvature_sources)->implicit_value(true),
      "Quadros: source points at curved surface vertices, size 2 R sin(θ/2)")(
      "sizing.curve-sources",
      po::value(&q.curve_sources)->default_value(q.curve_sources)->implicit_value(true),
      "Quadros: source points along feature curves, size length / sizing.curve-divisions")(
      "sizing.skeleton-weight", po::value(&q.skeleton_weight)->default_value(q.skeleton_weight),
      "Eq. 13 weight of the skeleton sources")(
      "sizing.curvature-weight", po::value(&q.curvature_weight)->default_value(q.curvature_weight),
      "Eq. 13 weight of the curvature sources")(
      "sizing.curve-weight", po::value(&q.curve_weight)->default_value(q.curve_weight),
      "Eq. 13 weight of the curve sources")(
      "sizing.overall-scale", po::value(&q.overall_scale)->default_value(q.overall_scale),
      "Eq. 13 overall scale of the source sizes")("sizing.d-min",
                                                  po::value(&q.d_min)->default_value(q.d_min),
                                                  "smallest source size (0: octree h_min)")(
      "sizing.d-max", po::value(&q.d_max)->default_value(q.d_max),
      "largest source size (0: octree h_max)")(
      "sizing.cells-across", po::value(&q.cells_across)->default_value(q.cells_across),
      "skeleton sources: cells across the local thickness")(
      "sizing.skeleton-scope", po::value(&q.skeleton_scope)->default_value(q.skeleton_scope),
      "skeleton sources: scope in medial radii")("sizing.curvature-sources-angle",
                                                 degrees(q.curvature_angle),
                                                 "curvature sources: θ, degrees")(
      "sizing.curvature-scope", po::value(&q.curvature_scope)->default_value(q.curvature_scope),
      "curvature sources: scope in source sizes")(
      "sizing.curve-divisions", po::value(&q.curve_divisions)->default_value(q.curve_divisions),
      "curve sources: divisions of a curve's length")(
      "sizing.curve-scope", po::value(&q.curve_scope)->default_value(q.curve_scope),
      "curve sources: scope in source sizes")(
      "sizing.end-factor", po::value(&q.end_factor)->default_value(q.end_factor),
      "local sizing function f(d) = s (1 - end_factor d / scope)")(
      "sizing.lipschitz", po::value(&q.lipschitz)->default_value(q.lipschitz),
      "α: the source field is filtered until |s(p) - s(q)| <= α |p - q| on every face pair")(
      "sizing.median-passes", po::value(&q.median_passes)->default_value(q.median_passes),
      "median filter passes before the mean sweeps")(
      "sizing.mean-sweeps", po::value(&q.mean_sweeps)->default_value(q.mean_sweeps),
      "mean sweeps per filter round")(
      "sizing.max-filter-rounds",
      po::value(&q.max_filter_rounds)->default_value(q.max_filter_rounds),
      "filter rounds before the exact Lipschitz step takes over");
  po::options_description metric("metric stage");
  metric.add_options()("metric.cells-across",
                       po::value(&o.metric.cells_across)->default_value(o.metric.cells_across),
                       "c of the thickness size h = tau / c: cells across a thin part")(
      "metric.curvature-angle",
      po::value<double>()
          ->default_value(skeleton::to_degrees(o.metric.curvature_angle))
          ->notifier([&o](double deg) { o.metric.curvature_angle = deg * std::numbers::pi / 180; }),
      "θ of the curvature size h = θ / |κ|, degrees")(
      "metric.diffusion",
      po::value<std::string>()
          ->default_value(metric::to_string(o.metric.diffusion))
          ->notifier(
              [&o](const std::string& d) { o.metric.diffusion = metric::parse_diffusion(d); }),
      "diffusion of the boundary metrics into the interior: euclidean (the paper, term by "
      "term) or log-euclidean (of log M: SPD, no swelling)")(
      "metric.gradation", po::value(&o.metric.gradation)->default_value(o.metric.gradation),
      "largest growth of sizes per unit of length between neighbouring cells (0: off)")(
      "metric.h-inf", po::value(&o.metric.h_inf)->default_value(o.metric.h_inf),
      "size at infinity, for exterior cells (0: the bounding-box diagonal)")(
      "metric.solver-tolerance",
      po::value(&o.metric.solver_tolerance)->default_value(o.metric.solver_tolerance),
      "tolerance of the diffusion solves (largest Eq. 4 correction, relative)");
  po::options_description hex(
      "hex stage (`run` goes on to it when hex.grid or hex.refine is set; `hex` always)");
  hex.add_options()("hex.grid", po::value(&o.hex.grid)->default_value(o.hex.grid),
                    "N of the N x N x N overlay grid over the padded bounding box (0: not set; "
                    "then the coarse grid when refining, else 100)")(
      "hex.grid-from-field",
      po::value(&o.hex.grid_from_field)->default_value(o.hex.grid_from_field)->implicit_value(true),
      "cells per axis from the field: the hex.grid-quantile of the metric lengths of lines "
      "through the solid's box")(
      "hex.grid-quantile", po::value(&o.hex.grid_quantile)->default_value(o.hex.grid_quantile),
      "quantile of the lines' metric lengths for hex.grid-from-field, in (0, 1]")(
      "hex.coarse-grid", po::value(&o.hex.coarse_grid)->default_value(o.hex.coarse_grid),
      "N of the starting grid when refining with hex.grid = 0 (the paper's 5 x 5 x 5)")(
      "hex.margin", po::value(&o.hex.margin)->default_value(o.hex.margin),
      "padding of the bounding box on every side, in grid cells")(
      "hex.refine", po::value(&o.hex.refine)->default_value(o.hex.refine),
      "shrink-and-connect (pillowing) rounds where the metric asks for smaller hexes, then "
      "hex.dice splits in 8 (0: no refinement)")(
      "hex.refine-threshold",
      po::value(&o.hex.refine_threshold)->default_value(o.hex.refine_threshold),
      "a hex is refined when its longest metric length exceeds this")(
      "hex.shrink-fraction",
      po::value(&o.hex.shrink_fraction)->default_value(o.hex.shrink_fraction),
      "how far pillowing moves each copied vertex into the shrink set, in (0, 1)")(
      "hex.dice", po::value(&o.hex.dice)->default_value(o.hex.dice),
      "splits of every hex in 8 after the refinement rounds (with hex.refine > 0)")(
      "hex.max-hexes", po::value(&o.hex.max_hexes)->default_value(o.hex.max_hexes),
      "hex budget of the refinement; exceeding it stops with exit code 4")(
      "hex.relax", po::value(&o.hex.relax)->default_value(o.hex.relax),
      "ω of the spring relocation (Eq. 5), in (0, 1]")(
      "hex.tolerance", po::value(&o.hex.tolerance)->default_value(o.hex.tolerance),
      "relocation stops when no vertex moves by more than this fraction of its mean edge "
      "length")("hex.max-iterations",
                po::value(&o.hex.max_iterations)->default_value(o.hex.max_iterations),
                "cap on the relocation iterations (0: no relocation)")(
      "hex.interpolation",
      po::value<std::string>()
          ->default_value(hexmesh::to_string(o.hex.interpolation))
          ->notifier([&o](const std::string& how) {
            o.hex.interpolation = hexmesh::parse_interpolation(how);
          }),
      "metric lookup at vertices and centroids: cell (constant per leaf) or log-euclidean "
      "(trilinear in log M)")(
      "hex.length-intervals",
      po::value(&o.hex.length_intervals)->default_value(o.hex.length_intervals),
      "trapezoidal intervals per edge for the metric length (Eq. 6)")(
      "hex.inside",
      po::value<std::string>()
          ->default_value(hexmesh::to_string(o.hex.inside))
          ->notifier([&o](const std::string& t) { o.hex.inside = hexmesh::parse_inside_test(t); }),
      "a hex is inside the solid by its centroid or by all 8 corners (centroid, corners)");
  po::options_description tet("tet stage (`tet` only)");
  tet.add_options()("tet.radius-edge",
                    po::value(&o.tet.radius_edge)->default_value(o.tet.radius_edge),
                    "radius-edge bound of TetGen's refinement: circumradius / shortest edge, >= 1")(
      "tet.size-factor", po::value(&o.tet.size_factor)->default_value(o.tet.size_factor),
      "calibration: TetGen splits tets whose circumradius exceeds this x the size, so that "
      "edges come out at the field's size")(
      "tet.uniform", po::value(&o.tet.uniform)->default_value(o.tet.uniform)->implicit_value(true),
      "mesh at the field's smallest size over the solid everywhere (the uniform comparison)")(
      "tet.coarsen", po::value(&o.tet.coarsen)->default_value(o.tet.coarsen),
      "coarsen the surface to the wanted sizes before TetGen (true/false)")(
      "tet.coarsen-angle",
      po::value(&o.tet.coarsen_angle_deg)->default_value(o.tet.coarsen_angle_deg),
      "largest turn of a triangle's normal in one coarsening collapse, degrees")(
      "tet.max-elements", po::value(&o.tet.max_elements)->default_value(o.tet.max_elements),
      "tet budget; exceeding it (or its estimate) stops with exit code 4");
  po::options_description all;
  all.add(surface)
      .add(curvature)
      .add(octree)
      .add(skeleton)
      .add(sizing_options)
      .add(metric)
      .add(hex)
      .add(tet);
  return all;
}

std::string synopsis(const std::string& command) {
  if (command == "hex") return "FIELD.omf --surface INPUT --out DIR [options]";
  if (command == "tet") return "INPUT --field FIELD.omf --out DIR [options]";
  if (command == "export") return "FIELD.omf --out DIR [--export.formats LIST] [options]";
  if (command == "query") return "FIELD.omf [--points FILE] [--interpolation cell|log-euclidean]";
  return "INPUT --out DIR [options]";
}

std::string describe(const po::options_description& d) {
  std::ostringstream s;
  s << d;
  return s.str();
}

}  // namespace

Invocation parse_command_line(int argc, const char* const argv[]) {
  Invocation inv;
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) throw BadOption(std::string("no command given\n") + kUsage);
  if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    inv.help_text = kUsage;
    return inv;
  }
  if (args[0] == "--version") {
    inv.help_text = "octometric 0.1.0\n";
    return inv;
  }
  inv.command = args[0];
  if (inv.command != "surface" && inv.command != "octree" && inv.command != "skeleton" &&
      inv.command != "run" && inv.command != "query" && inv.command != "hex" &&
      inv.command != "tet" && inv.command != "export")
    throw BadOption("unknown command '" + inv.command + "' (run `octometric --help`)");
  args.erase(args.begin());

  std::string config;
  po::options_description general("general");
  general.add_options()("help,h", "show this help")("out,o", po::value<std::string>(),
                                                    "output folder (created if missing)")(
      "config,c", po::value(&config), "INI file with the same keys ([surface] feature-angle = 30)")(
      "surface", po::value<std::string>(),
      "hex: the solid's surface, INPUT of the run that made FIELD (for the inside test)")(
      "field", po::value<std::string>(), "tet: the field (field.omf) the mesh follows")(
      "points", po::value<std::string>(&inv.points),
      "query: file of `x y z` lines (default: stdin)")(
      "interpolation", po::value<std::string>(&inv.interpolation)->default_value("cell"),
      "query: cell (constant per leaf) or log-euclidean (trilinear in log M)")(
      "threads", po::value(&inv.options.threads)->default_value(0),
      "worker threads (0: all cores)")("quiet,q", po::bool_switch(&inv.quiet),
                                       "no progress lines on stderr");
  po::options_description hidden;
  hidden.add_options()("input", po::value<std::string>());
  po::positional_options_description positional;
  positional.add("input", 1);

  po::options_description exports("exports (export, and run with --export.formats)");
  std::string formats = "all";
  exports.add_options()("export.formats", po::value(&formats)->default_value(formats),
                        "comma-separated: gmsh-pos, gmsh-msh, mmg, tetgen (or all)")(
      "export.leaves", po::value<std::string>()->default_value("solid"),
      "solid (the leaves of the solid) or all (the whole octree; exterior leaves carry h_inf)")(
      "export.tensor",
      po::value(&inv.exports.tensor)->default_value(inv.exports.tensor)->implicit_value(true),
      "write the tensors as well as the sizes (false: sizes only)")(
      "export.name", po::value(&inv.exports.name)->default_value(inv.exports.name),
      "base name of the exported files");
  po::options_description stages = stage_options(inv.options);
  stages.add(exports);
  po::options_description visible;
  visible.add(general).add(stages);
  po::options_description cmdline;
  cmdline.add(visible).add(hidden);

  po::variables_map vm;
  try {
    po::store(po::command_line_parser(args).options(cmdline).positional(positional).run(), vm);
    if (vm.count("help")) {
      inv.help_text = "usage: octometric " + inv.command + " " + synopsis(inv.command) + "\n\n" +
                      describe(visible) +
                      "\nexit codes: 0 success, 2 bad option, 3 bad input, 4 resource limit, "
                      "1 other error\n";
      return inv;
    }
    if (vm.count("config")) {
      const auto path = vm["config"].as<std::string>();
      std::ifstream file(path);
      if (!file) throw BadOption(path + ": cannot open config file");
      try {
        po::store(po::parse_config_file(file, stages), vm);
      } catch (const po::error& e) {
        throw BadOption(path + ": " + e.what());
      }
    }
    po::notify(vm);
  } catch (const po::error& e) {
    throw BadOption(e.what());
  }
  inv.exports.set_formats(formats);
  inv.exports_requested = !vm["export.formats"].defaulted();
  {
    const auto leaves = vm["export.leaves"].as<std::string>();
    if (leaves == "solid")
      inv.exports.leaves = pipeline::ExportOptions::Leaves::solid;
    else if (leaves == "all")
      inv.exports.leaves = pipeline::ExportOptions::Leaves::all;
    else
      throw BadOption("export.leaves = " + leaves + ": must be solid or all");
  }
  inv.exports.validate();
  if (!vm.count("input"))
    throw BadOption(std::string("missing ") +
                    (inv.command == "hex" || inv.command == "query" || inv.command == "export"
                         ? "FIELD"
                         : "INPUT") +
                    " file (octometric " + inv.command + " " + synopsis(inv.command) + ")");
  if (inv.command == "query") {
    if (inv.interpolation != "cell" && inv.interpolation != "log-euclidean")
      throw BadOption("--interpolation = " + inv.interpolation + ": must be cell or log-euclidean");
    inv.input = vm["input"].as<std::string>();
    inv.options.validate();
    return inv;
  }
  if (!vm.count("out")) throw BadOption("missing --out DIR");
  if (vm.count("surface")) inv.surface = vm["surface"].as<std::string>();
  if (inv.command == "hex" && inv.surface.empty())
    throw BadOption("missing --surface INPUT: the inside test needs the solid (octometric hex " +
                    synopsis("hex") + ")");
  if (vm.count("field")) inv.field = vm["field"].as<std::string>();
  if (inv.command == "tet" && inv.field.empty())
    throw BadOption("missing --field FIELD.omf (octometric tet " + synopsis("tet") + ")");
  inv.input = vm["input"].as<std::string>();
  inv.out_dir = vm["out"].as<std::string>();
  if (inv.options.threads < 0) throw BadOption("--threads must be >= 0");
  inv.options.validate();
  return inv;
}

}  // namespace octometric::app
