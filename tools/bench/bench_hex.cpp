// Overlay hex benchmark (Tchon §5): the metric of a water-jacket case (default the
// largest, cases/wj-narrow, with its case.ini), then spring relocation of N³ overlay
// grids over its bounding box: seconds per iteration and vertex updates per second at
// each thread count (a fixed number of iterations of the default solver, positions
// compared between thread counts), then each solver (picard, jacobi) to convergence with
// the stage's defaults — outer iterations, seconds, metric lookups per second, peak RSS,
// inside-hex counts and quality / metric edge-length figures — Jacobi with its own cap.
// The metric is built in one forked child and saved (field.omf + the prepared surface as
// STL in a temporary folder); each grid's timing and each solver's run then runs in its
// own child, which loads them, so its peak RSS is the field's plus the grid's and the
// solver's, and the parent never starts OpenMP threads.
//   bench_hex [--case DIR (cases/wj-narrow)] [--grids N,N,... (100,200)]
//             [--threads T,T,... (1,2)] [--timing-iterations K (10)]
//             [--max-iterations K (500)] [--jacobi-iterations K (3000)]
//             [--solvers picard,jacobi] [--relax W] [--tolerance T]
//             [--length-intervals K] [--interpolation cell|log-euclidean] [--margin M]
//             [--levels K] [--multigrid true|false] [--quality-floor Q]
//             [--fold-guard true|false]
//             [--gradation G (the case's metric.gradation)]
//             [--quick] [--out FILE (bench_hex.json)]
// (the --relax ... --multigrid values default to hexmesh::Options')
// --quick: grids 30, timing 3 iterations, both caps 50, case cases/wj-wide unless
// --case is given (a check that the driver works, not a measurement).
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "command_line.hpp"
#include "core/log.hpp"
#include "core/memory.hpp"
#include "core/stopwatch.hpp"
#include "hexmesh/interior.hpp"
#include "hexmesh/mesh_stats.hpp"
#include "hexmesh/overlay_grid.hpp"
#include "hexmesh/relocate.hpp"
#include "in_child.hpp"
#include "pipeline/driver.hpp"
#include "pipeline/hex_stage.hpp"
#include "surface/read_stl.hpp"

using namespace octometric;
using nlohmann::json;
using octometric::bench::in_child;
using octometric::bench::rss;

namespace {

struct Settings {
  std::filesystem::path case_dir;
  std::vector<int> grids{100, 200};
  std::vector<int> threads{1, 2};
  int timing_iterations = 10;
  int max_iterations = 500;      ///< cap of the Picard solver (and of the timing runs' solver)
  int jacobi_iterations = 3000;  ///< cap of the Jacobi reference
  std::vector<hexmesh::Solver> solvers{hexmesh::Solver::picard, hexmesh::Solver::jacobi};
  hexmesh::Options hex;  ///< relax, length_intervals, interpolation, tolerance, margin
};

std::vector<int> parse_list(const std::string& text) {
  std::vector<int> out;
  std::stringstream s(text);
  for (std::string item; std::getline(s, item, ',');)
    if (!item.empty()) out.push_back(std::stoi(item));
  return out;
}

json stats_json(const hexmesh::MeshStats& s) {
  return {{"hexes", s.hexes},
          {"min_scaled_jacobian", s.min_scaled_jacobian},
          {"mean_scaled_jacobian", s.mean_scaled_jacobian},
          {"inverted", s.inverted},
          {"edges", s.edges},
          {"min_metric_length", s.min_metric_length},
          {"max_metric_length", s.max_metric_length},
          {"mean_metric_length", s.mean_metric_length},
          {"fraction_in_range", s.fraction_in_range},
          {"fraction_short", s.fraction_short},
          {"fraction_long", s.fraction_long}};
}

json relocation_json(const hexmesh::RelocationReport& r) {
  const double loop_s = r.seconds - r.setup_seconds;
  json j = {{"solver", hexmesh::to_string(r.solver)},
            {"iterations", r.iterations},
            {"linear_iterations", r.linear_iterations},
            {"step_halvings", r.step_halvings},
            {"held_vertices", r.held_vertices},
            {"blended_vertices", std::int64_t(r.blended_vertices)},
            {"equilibrium_residual", r.equilibrium_residual},
            {"converged", r.converged},
            {"max_relative_move", r.max_relative_move},
            {"seconds", r.seconds},
            {"setup_s", r.setup_seconds},
            {"query_s", r.query_seconds},
            {"metric_queries", r.metric_queries},
            {"vertex_updates", r.vertex_updates},
            {"degenerate_edges", r.degenerate_edges},
            {"frozen_updates", r.frozen_updates},
            {"levels", pipeline::relocation_levels_json(r)}};
  if (r.iterations > 0) {
    j["s_per_iteration"] = loop_s / r.iterations;
    j["vertex_updates_per_s"] = double(r.vertex_updates) / loop_s;
    j["query_share"] = r.query_seconds / loop_s;
    j["metric_queries_per_s"] =
        r.query_seconds > 0 ? double(r.metric_queries) / r.query_seconds : 0.0;
  }
  // The history, thinned to at most ~50 entries (first and last kept).
  json h = json::array();
  const size_t n = r.history.size(), step = std::max<size_t>(1, n / 50);
  for (size_t i = 0; i < n; i += step)
    h.push_back({{"iteration", i + 1}, {"max_move", r.history[i]}});
  if (n > 0 && (n - 1) % step != 0) h.push_back({{"iteration", n}, {"max_move", r.history.back()}});
  j["history"] = h;
  return j;
}

// Surface, octree, skeleton and metric of the case; saves the field and the prepared
// surface into `scratch`.
json build_metric(const std::filesystem::path& input, const pipeline::PipelineOptions& options,
                  const std::filesystem::path& scratch) {
  json r;
  Summary summary;
  Stopwatch total, w;
  auto stages = pipeline::run_pipeline(input, pipeline::Stage::surface, options, summary);
  const auto& surface = *stages.surface;
  r["surface_s"] = w.seconds();
  w.restart();
  pipeline::continue_pipeline(stages, pipeline::Stage::octree, options, summary);
  const auto& oct = *stages.octree;
  r["octree_s"] = w.seconds();
  r["leaves"] = oct.octree.tree.size();
  w.restart();
  pipeline::continue_pipeline(stages, pipeline::Stage::skeleton, options, summary);
  r["skeleton_s"] = w.seconds();
  w.restart();
  pipeline::continue_pipeline(stages, pipeline::Stage::metric, options, summary);
  const auto& met = *stages.metric;
  r["metric_s"] = w.seconds();
  r["pipeline_s"] = total.seconds();
  r["threads"] = omp_get_max_threads();
  r["triangles"] = surface.surface.mesh.num_triangles();
  const Box3 box = bounding_box(surface.surface.mesh.V);
  r["box_min"] = {box.min.x(), box.min.y(), box.min.z()};
  r["box_max"] = {box.max.x(), box.max.y(), box.max.z()};
  r["h_inf"] = met.field.h_inf();
  met.field.save(scratch / "field.omf");
  surface::write_stl_binary(scratch / "surface.stl", surface.surface.mesh);
  r["after"] = rss();
  std::cerr << "metric: " << r["leaves"] << " leaves, " << r["pipeline_s"] << " s\n";
  return r;
}

json run_grid(int n, const Box3& solid, const std::filesystem::path& scratch,
              const Settings& settings) {
  json r;
  const int max_threads = omp_get_max_threads();
  Stopwatch w;
  const metric::MetricField field = metric::MetricField::load(scratch / "field.omf");
  const surface::TriangleMesh surf = surface::read_stl(scratch / "surface.stl");
  r["load_s"] = w.seconds();
  hexmesh::Options options = settings.hex;
  options.grid = n;
  options.validate();
  w.restart();
  {  // the log-Euclidean corner table, built once on the first such query
    const Vec3 p = solid.center();
    field.metric_at(p, metric::Interpolation::log_euclidean);
  }
  r["corner_table_s"] = w.seconds();
  w.restart();
  const hexmesh::HexMesh grid =
      hexmesh::overlay_grid(hexmesh::padded_box(solid, n, options.margin), n);
  r["grid_s"] = w.seconds();
  r["grid"] = n;
  r["vertices"] = grid.vertices();
  r["hexes"] = grid.hexes();
  r["margin_cells"] = options.margin;
  r["after_grid"] = rss();
  w.restart();
  const spatial::TriangleBVH bvh(surf);
  const auto inside0 = hexmesh::interior_hexes(grid, bvh, options.inside);
  r["inside_s"] = w.seconds();
  r["inside_before"] = inside0.count;
  r["stats_before"] = stats_json(hexmesh::mesh_stats(grid, inside0.inside, &field));
  std::cerr << "  " << n << "^3: " << inside0.count << " hexes inside before relocation\n";

  // Timing: a fixed number of iterations at each thread count (the default solver).
  json timing = json::array();
  Points first;
  bool identical = true;
  for (const int t : settings.threads) {
    hexmesh::HexMesh m = grid;
    hexmesh::Options o = options;
    o.max_iterations = settings.timing_iterations;
    // Jacobi: a tolerance never met runs all the iterations. Picard keeps its own (its CG
    // solves to a tenth of it) and may stop early.
    if (o.solver == hexmesh::Solver::jacobi) o.tolerance = 1e-300;
    omp_set_num_threads(t);
    const auto rep = hexmesh::relocate(m, field, o);
    json j = relocation_json(rep);
    j["threads"] = t;
    j["after"] = rss();
    std::cerr << "    " << t << " thread(s): " << j["s_per_iteration"] << " s/iteration, "
              << j["vertex_updates_per_s"] << " vertex updates/s\n";
    timing.push_back(j);
    if (first.size() == 0)
      first = m.V;
    else
      identical = identical && first == m.V;
  }
  omp_set_num_threads(max_threads);
  r["timing"] = timing;
  r["threads_identical"] = identical;

  r["peak_rss_mb_at_end"] = peak_rss_mb();
  return r;
}

// Convergence of one solver with the stage's defaults (Jacobi with its own cap), in its
// own child so that its peak RSS is the field's, the grid's and the solver's alone.
json run_convergence(int n, hexmesh::Solver solver, const Box3& solid,
                     const std::filesystem::path& scratch, const Settings& settings) {
  const metric::MetricField field = metric::MetricField::load(scratch / "field.omf");
  const surface::TriangleMesh surf = surface::read_stl(scratch / "surface.stl");
  field.metric_at(solid.center(), metric::Interpolation::log_euclidean);  // the corner table
  hexmesh::Options o = settings.hex;
  o.grid = n;
  o.solver = solver;
  o.max_iterations =
      solver == hexmesh::Solver::jacobi ? settings.jacobi_iterations : settings.max_iterations;
  hexmesh::HexMesh m = hexmesh::overlay_grid(hexmesh::padded_box(solid, n, o.margin), n);
  const double rss_before = rss()["peak_rss_mb"].get<double>();
  const auto rep = hexmesh::relocate(m, field, o);
  json c = relocation_json(rep);
  c["grid"] = n;
  c["vertices"] = m.vertices();
  c["threads"] = omp_get_max_threads();
  c["tolerance"] = o.tolerance;
  c["relax"] = o.relax;
  c["cap"] = o.max_iterations;
  c["peak_rss_mb_before_relocation"] = rss_before;
  c["after"] = rss();
  std::cerr << "  " << n << "^3 " << hexmesh::to_string(solver) << ": " << rep.iterations
            << " iterations, converged " << rep.converged << ", last move " << rep.max_relative_move
            << ", " << rep.seconds << " s\n";
  const spatial::TriangleBVH bvh(surf);
  const auto inside = hexmesh::interior_hexes(m, bvh, o.inside);
  c["inside_after"] = inside.count;
  c["stats_after"] = stats_json(hexmesh::mesh_stats(m, inside.inside, &field));
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out_path = "bench_hex.json";
  Settings settings;
  bool quick = false;
  double gradation = -1;  // < 0: the case's
  const std::filesystem::path cases = std::filesystem::path(OCTOMETRIC_SOURCE_DIR) / "cases";
  settings.case_dir = cases / "wj-narrow";
  std::vector<std::string> args(argv + 1, argv + argc);
  for (const auto& a : args)
    if (a == "--quick") quick = true;
  if (quick) {
    settings.grids = {30};
    settings.timing_iterations = 3;
    settings.max_iterations = 50;
    settings.jacobi_iterations = 50;
    settings.case_dir = cases / "wj-wide";
  }
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& key = args[i];
    if (key == "--quick") continue;
    if (i + 1 >= args.size()) {
      std::cerr << "bench_hex: " << key << " needs a value\n";
      return 2;
    }
    const std::string& value = args[++i];
    if (key == "--case") {
      settings.case_dir = value;
    } else if (key == "--grids") {
      settings.grids = parse_list(value);
    } else if (key == "--threads") {
      settings.threads = parse_list(value);
    } else if (key == "--timing-iterations") {
      settings.timing_iterations = std::max(1, std::stoi(value));
    } else if (key == "--max-iterations") {
      settings.max_iterations = std::max(1, std::stoi(value));
    } else if (key == "--jacobi-iterations") {
      settings.jacobi_iterations = std::max(1, std::stoi(value));
    } else if (key == "--solvers") {
      settings.solvers.clear();
      std::stringstream list(value);
      for (std::string item; std::getline(list, item, ',');)
        settings.solvers.push_back(hexmesh::parse_solver(item));
    } else if (key == "--relax") {
      settings.hex.relax = std::stod(value);
    } else if (key == "--tolerance") {
      settings.hex.tolerance = std::stod(value);
    } else if (key == "--length-intervals") {
      settings.hex.length_intervals = std::stoi(value);
    } else if (key == "--interpolation") {
      settings.hex.interpolation = hexmesh::parse_interpolation(value);
    } else if (key == "--levels") {
      settings.hex.levels = std::stoi(value);
    } else if (key == "--quality-floor") {
      settings.hex.quality_floor = std::stod(value);
    } else if (key == "--fold-guard") {
      settings.hex.fold_guard = value == "true" || value == "1";
    } else if (key == "--multigrid") {
      settings.hex.multigrid = value == "true" || value == "1";
    } else if (key == "--margin") {
      settings.hex.margin = std::stod(value);
    } else if (key == "--gradation") {
      gradation = std::stod(value);
    } else if (key == "--out") {
      out_path = value;
    } else {
      std::cerr << "bench_hex: unknown option " << key << "\n";
      return 2;
    }
  }
  set_log_quiet(true);

  // The case's options, through the tool's own parser (its case.ini as --config).
  const std::filesystem::path input = settings.case_dir / "input.stl";
  std::vector<std::string> cli = {"octometric", "run", input.string(), "--out", "unused"};
  if (std::filesystem::exists(settings.case_dir / "case.ini")) {
    cli.push_back("--config");
    cli.push_back((settings.case_dir / "case.ini").string());
  }
  std::vector<const char*> cargv;
  for (const auto& s : cli) cargv.push_back(s.c_str());
  auto inv = app::parse_command_line(int(cargv.size()), cargv.data());
  if (gradation >= 0) inv.options.metric.gradation = gradation;

  const std::filesystem::path scratch =
      std::filesystem::temp_directory_path() / ("bench_hex." + std::to_string(getpid()));
  std::filesystem::create_directories(scratch);
  json report;
  report["benchmark"] = "hex";
  report["case"] = settings.case_dir.filename().string();
  report["quick"] = quick;
  report["timing_iterations"] = settings.timing_iterations;
  report["metric_gradation"] = inv.options.metric.gradation;
  report["hex_options"] = {{"relax", settings.hex.relax},
                           {"tolerance", settings.hex.tolerance},
                           {"length_intervals", settings.hex.length_intervals},
                           {"interpolation", hexmesh::to_string(settings.hex.interpolation)},
                           {"margin", settings.hex.margin},
                           {"levels", settings.hex.levels},
                           {"multigrid", settings.hex.multigrid},
                           {"fold_guard", settings.hex.fold_guard},
                           {"quality_floor", settings.hex.quality_floor}};
  report["hardware_threads"] = int(sysconf(_SC_NPROCESSORS_ONLN));
  try {
    report["metric"] = in_child([&] { return build_metric(input, inv.options, scratch); });
    if (report["metric"].contains("error"))
      throw std::runtime_error(report["metric"]["error"].get<std::string>());
    Box3 solid;
    for (int a = 0; a < 3; ++a) {
      solid.min[a] = report["metric"]["box_min"][size_t(a)].get<double>();
      solid.max[a] = report["metric"]["box_max"][size_t(a)].get<double>();
    }
    json grids = json::array();
    for (const int n : settings.grids) {
      std::cerr << "grid " << n << "^3\n";
      json g = in_child([&] { return run_grid(n, solid, scratch, settings); });
      json convergence = json::array();
      for (const auto solver : settings.solvers)
        convergence.push_back(
            in_child([&] { return run_convergence(n, solver, solid, scratch, settings); }));
      g["convergence"] = convergence;
      grids.push_back(g);
    }
    report["grids"] = grids;
  } catch (const std::exception& e) {
    report["error"] = e.what();
  }
  std::filesystem::remove_all(scratch);
  std::ofstream(out_path) << report.dump(2) << "\n";
  std::cout << report.dump(2) << "\n";
  return report.contains("error") ? 1 : 0;
}
