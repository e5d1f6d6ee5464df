// Metric benchmark: the phases of the metric stage (boundary metrics, diffusion by the
// paper's component-wise scheme and by the log-Euclidean one, gradation) and the point
// queries of MetricField (constant per cell, log-Euclidean interpolation; 1 and 2
// threads) on the large tree of bench_octree — the 1M-triangle torus at a small curvature
// angle and h_min 0.002 — beside VTK's baseline for the same cell queries: the leaves as
// a hexahedral vtkUnstructuredGrid (what metric.vtu holds), vtkStaticCellLocator over it
// and FindCell on the same points. Everything runs in one forked child so its peak RSS
// is its own.
//   bench_metric [--torus-fine-deg DEG (0.6)] [--points N (10M)] [--vtk-points N (auto)]
//                [--vtk-budget-s S (300)] [--repeat R (3)]
//                [--gradation-series DEG,DEG,... (8,4)] [--series-only 0|1] [--seed S]
//                [--out FILE]
// --gradation-series: apply_gradation alone (after the log-Euclidean metric) on the same
// torus at coarser curvature angles — smaller trees, to see how its time grows.
#include <omp.h>
#include <sys/wait.h>
#include <unistd.h>

#include <vtkCellArray.h>
#include <vtkCellType.h>
#include <vtkGenericCell.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkSMP.h>  // VTK_SMP_BACKEND (vtkSMPTools.h does not compile as C++20)
#include <vtkSmartPointer.h>
#include <vtkStaticCellLocator.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/angles.hpp"
#include "core/log.hpp"
#include "core/memory.hpp"
#include "core/stopwatch.hpp"
#include "in_child.hpp"
#include "metric/build_metric.hpp"
#include "metric/field.hpp"
#include "pipeline/driver.hpp"
#include "shapes/shapes.hpp"

using namespace octometric;
using nlohmann::json;
using octometric::bench::in_child;
using octometric::bench::rss;

namespace {

struct Settings {
  size_t points = 10'000'000;
  size_t vtk_points = 0;      ///< 0: all the points if projected within the budget, else 1M
  double vtk_budget_s = 300;  ///< single-thread VTK query time allowed for the full set
  int repeat = 3;             ///< octometric query timings: median of this many
  std::uint64_t seed = 20261213;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// The leaves as hexahedra sharing their corners (VTK corner order), as in metric.vtu.
vtkSmartPointer<vtkUnstructuredGrid> leaf_grid(const octree::Frame& frame,
                                               const octree::LinearOctree& tree) {
  struct Key {  // corner coordinates reach kRootLength (22 bits each): two words
    std::uint64_t hi, lo;
    auto operator<=>(const Key&) const = default;
  };
  static constexpr std::array<std::array<int, 3>, 8> kCorner = {
      {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}};
  const auto& leaves = tree.leaves();
  const size_t n = leaves.size();
  std::vector<Key> keys(8 * n);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(n); ++i) {
    const auto& o = leaves[size_t(i)];
    const std::uint64_t len = o.length();
    for (size_t c = 0; c < 8; ++c) {
      const std::uint64_t x = o.x + kCorner[c][0] * len, y = o.y + kCorner[c][1] * len,
                          z = o.z + kCorner[c][2] * len;
      keys[8 * size_t(i) + c] = {x, (y << 32) | z};
    }
  }
  std::vector<Key> unique = keys;
  std::sort(unique.begin(), unique.end());
  unique.erase(std::unique(unique.begin(), unique.end()), unique.end());

  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(vtkIdType(unique.size()));
  const double unit = frame.unit();
  for (size_t p = 0; p < unique.size(); ++p)
    points->SetPoint(vtkIdType(p), frame.origin.x() + unit * double(unique[p].hi),
                     frame.origin.y() + unit * double(unique[p].lo >> 32),
                     frame.origin.z() + unit * double(unique[p].lo & 0xffffffffu));
  vtkNew<vtkIdTypeArray> connectivity;
  connectivity->SetNumberOfValues(vtkIdType(keys.size()));
  vtkIdType* conn = connectivity->GetPointer(0);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t j = 0; j < std::ptrdiff_t(keys.size()); ++j)
    conn[j] =
        vtkIdType(std::lower_bound(unique.begin(), unique.end(), keys[size_t(j)]) - unique.begin());
  vtkNew<vtkIdTypeArray> offsets;
  offsets->SetNumberOfValues(vtkIdType(n + 1));
  for (size_t i = 0; i <= n; ++i) offsets->SetValue(vtkIdType(i), vtkIdType(8 * i));
  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, connectivity);
  vtkNew<vtkUnsignedCharArray> types;
  types->SetNumberOfValues(vtkIdType(n));
  types->FillValue(VTK_HEXAHEDRON);
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->SetPoints(points);
  grid->SetCells(types, cells);
  return grid;
}

// Timed MetricField::metrics_at over `points` with `threads` threads: median of `repeat`.
json time_queries(const metric::MetricField& field, const std::vector<Vec3>& points,
                  std::vector<metric::Metric>& out, metric::Interpolation how, int threads,
                  int repeat) {
  omp_set_num_threads(threads);
  std::vector<double> s;
  for (int r = 0; r < repeat; ++r) {
    Stopwatch w;
    field.metrics_at(points, out, how);
    s.push_back(w.seconds());
  }
  const double t = median(s);
  json j;
  j["threads"] = threads;
  j["s"] = t;
  j["s_runs"] = s;
  j["queries_per_s"] = double(points.size()) / t;
  j["queries_per_s_per_core"] = double(points.size()) / t / threads;
  j["after"] = rss();
  std::cerr << "  " << (how == metric::Interpolation::cell ? "cell" : "log-euclidean") << ", "
            << threads << " thread(s): " << t << " s, " << double(points.size()) / t / 1e6
            << " M/s\n";
  return j;
}

// The baseline for the Morton-ordered batch: MetricField::metric_at point by point in
// the input order, 2 threads, median of `repeat`; checks it gives `expected` bit for bit.
json time_in_input_order(const metric::MetricField& field, const std::vector<Vec3>& points,
                         const std::vector<metric::Metric>& expected, metric::Interpolation how,
                         int repeat) {
  omp_set_num_threads(2);
  std::vector<metric::Metric> out(points.size());
  std::vector<double> s;
  const std::ptrdiff_t n = std::ptrdiff_t(points.size());
  for (int r = 0; r < repeat; ++r) {
    Stopwatch w;
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < n; ++i) out[size_t(i)] = field.metric_at(points[size_t(i)], how);
    s.push_back(w.seconds());
  }
  json j;
  j["threads"] = 2;
  j["s"] = median(s);
  j["s_runs"] = s;
  j["queries_per_s"] = double(points.size()) / median(s);
  j["identical_to_batch"] = out == expected;
  std::cerr << "  " << (how == metric::Interpolation::cell ? "cell" : "log-euclidean")
            << ", point by point in input order, 2 threads: " << median(s) << " s\n";
  return j;
}

// vtkStaticCellLocator::FindCell on points [0, count) with `threads` threads, one
// vtkGenericCell (and pcoords / weights) per thread. Returns the cell ids in `ids`.
json time_vtk(vtkStaticCellLocator* locator, const std::vector<Vec3>& points, size_t count,
              int threads, std::vector<vtkIdType>& ids) {
  ids.assign(count, -1);
  std::vector<vtkNew<vtkGenericCell>> cells(static_cast<size_t>(threads));
  omp_set_num_threads(threads);
  Stopwatch w;
#pragma omp parallel num_threads(threads)
  {
    vtkGenericCell* cell = cells[size_t(omp_get_thread_num())];
    double pcoords[3], weights[8];
#pragma omp for schedule(static)
    for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(count); ++i) {
      double x[3] = {points[size_t(i)].x(), points[size_t(i)].y(), points[size_t(i)].z()};
      ids[size_t(i)] = locator->FindCell(x, 0.0, cell, pcoords, weights);
    }
  }
  const double t = w.seconds();
  json j;
  j["threads"] = threads;
  j["points"] = count;
  j["s"] = t;
  j["queries_per_s"] = double(count) / t;
  j["queries_per_s_per_core"] = double(count) / t / threads;
  j["after"] = rss();
  j["not_found"] = std::count(ids.begin(), ids.end(), vtkIdType(-1));
  std::cerr << "  vtk FindCell, " << threads << " thread(s), " << count << " points: " << t
            << " s, " << double(count) / t / 1e6 << " M/s\n";
  return j;
}

json run(const surface::TriangleMesh& mesh, const pipeline::PipelineOptions& options,
         const Settings& settings) {
  json r;
  r["triangles"] = mesh.num_triangles();
  r["threads"] = omp_get_max_threads();
  const int max_threads = omp_get_max_threads();
  Summary summary;
  Stopwatch w;
  auto stages = pipeline::run_pipeline(mesh, "bench", pipeline::Stage::surface, options, summary);
  const auto& surface = *stages.surface;
  r["surface_s"] = w.seconds();
  w.restart();
  pipeline::continue_pipeline(stages, pipeline::Stage::octree, options, summary);
  const auto& oct = *stages.octree;
  r["octree_s"] = w.seconds();
  const auto& octree = oct.octree;
  r["leaves"] = octree.tree.size();
  std::cerr << "octree: " << octree.tree.size() << " leaves, " << r["octree_s"] << " s\n";
  w.restart();
  pipeline::continue_pipeline(stages, pipeline::Stage::skeleton, options, summary);
  const auto& skel = *stages.skeleton;
  r["skeleton_s"] = w.seconds();
  std::cerr << "skeleton: " << r["skeleton_s"] << " s\n";
  r["rss_before_metric"] = rss();

  // 1. Metric phases.
  const metric::SurfaceGeometry geometry{*stages.bvh, surface.split.mesh, surface.curvature};
  json phases;
  std::vector<metric::Metric> log_metrics;
  for (const auto scheme : {metric::Diffusion::euclidean, metric::Diffusion::log_euclidean}) {
    metric::Options mo = options.metric;
    mo.diffusion = scheme;
    mo.gradation = 0;
    metric::MetricReport rep;
    json p;
    p["before"] = rss();
    w.restart();
    auto metrics = metric::build_metric(octree, geometry, skel.skeleton.thickness, mo, rep,
                                        &skel.skeleton.graph);
    p["build_metric_s"] = w.seconds();
    p["after"] = rss();
    p["boundary_s"] = rep.boundary_s;
    p["diffusion_s"] = rep.diffusion_s;
    p["boundary_leaves"] = rep.boundary;
    p["interior_leaves"] = rep.interior;
    p["exterior_leaves"] = rep.exterior;
    p["spd_violations"] = rep.spd_violations;
    p["solve_iterations"] = rep.solve.iterations;
    p["solve_residual"] = rep.solve.residual;
    p["solve_converged"] = rep.solve.converged;
    p["h_inf"] = rep.h_inf;
    std::cerr << "  build_metric (" << metric::to_string(scheme) << "): boundary " << rep.boundary_s
              << " s, diffusion " << rep.diffusion_s << " s, " << rep.solve.iterations
              << " iterations\n";
    phases[metric::to_string(scheme)] = p;
    if (scheme == metric::Diffusion::log_euclidean) {
      log_metrics = std::move(metrics);
      r["h_inf"] = rep.h_inf;
    }
  }
  {
    json p = [&] {
      std::vector<metric::Metric> graded = log_metrics;
      json g;
      g["before"] = rss();
      Stopwatch gw;
      metric::GradationReport gr;
      metric::apply_gradation(octree, graded, 0.3, &gr);
      g["s"] = gw.seconds();
      g["after"] = rss();
      g["leaves_changed"] = gr.changed;
      g["pops"] = gr.pops;
      g["containment_tests"] = gr.tests;
      g["updates"] = gr.updates;
      g["leaves_per_s"] = double(octree.tree.size()) / g["s"].get<double>();
      return g;
    }();
    p["rate"] = 0.3;
    std::cerr << "  gradation 0.3: " << p.dump() << "\n";
    phases["gradation"] = p;
  }
  r["metric_phases"] = phases;

  // 2. Point queries.
  const metric::MetricField field(octree.frame, octree.tree, std::move(log_metrics),
                                  r["h_inf"].get<double>());
  const Box3 box = bounding_box(surface.surface.mesh.V);
  std::vector<Vec3> points(settings.points);
  {
    std::mt19937_64 rng(settings.seed);
    std::uniform_real_distribution<double> ux(box.min.x(), box.max.x()),
        uy(box.min.y(), box.max.y()), uz(box.min.z(), box.max.z());
    for (auto& p : points) p = Vec3(ux(rng), uy(rng), uz(rng));
  }
  json q;
  q["points"] = settings.points;
  q["seed"] = settings.seed;
  q["box_min"] = {box.min.x(), box.min.y(), box.min.z()};
  q["box_max"] = {box.max.x(), box.max.y(), box.max.z()};
  q["repeat"] = settings.repeat;
  q["before"] = rss();
  std::vector<metric::Metric> cell1(points.size()), cell2(points.size());
  q["cell_1_thread"] =
      time_queries(field, points, cell1, metric::Interpolation::cell, 1, settings.repeat);
  q["cell_2_threads"] =
      time_queries(field, points, cell2, metric::Interpolation::cell, 2, settings.repeat);
  q["cell_identical"] = cell1 == cell2;
  q["cell_in_input_order_2_threads"] =
      time_in_input_order(field, points, cell2, metric::Interpolation::cell, settings.repeat);
  {
    omp_set_num_threads(max_threads);
    std::vector<metric::Metric> one(1);
    w.restart();
    field.metrics_at(std::span<const Vec3>(points.data(), 1), one,
                     metric::Interpolation::log_euclidean);
    q["corner_table_s"] = w.seconds();
    q["corner_table_threads"] = max_threads;
    q["after_corner_table"] = rss();
    std::cerr << "  corner table: " << q["corner_table_s"] << " s\n";
  }
  {
    std::vector<metric::Metric> log1(points.size()), log2(points.size());
    q["log_euclidean_1_thread"] =
        time_queries(field, points, log1, metric::Interpolation::log_euclidean, 1, settings.repeat);
    q["log_euclidean_2_threads"] =
        time_queries(field, points, log2, metric::Interpolation::log_euclidean, 2, settings.repeat);
    q["log_euclidean_identical"] = log1 == log2;
    q["log_euclidean_in_input_order_2_threads"] = time_in_input_order(
        field, points, log2, metric::Interpolation::log_euclidean, settings.repeat);
  }
  // The leaf of each point (untimed), for checking VTK's answers.
  std::vector<Index> leaf(points.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(points.size()); ++i) {
    std::uint32_t x, y, z;
    leaf[size_t(i)] = octree.frame.to_index(points[size_t(i)], x, y, z)
                          ? octree.tree.find_leaf(x, y, z)
                          : Index(-1);
  }
  r["queries"] = q;
  r["rss_after_queries"] = rss();

  // 3. VTK baseline.
  json v;
  v["vtk_smp_backend"] = VTK_SMP_BACKEND;  // what BuildLocator's vtkSMPTools loops run on
  v["before"] = rss();
  omp_set_num_threads(max_threads);
  w.restart();
  auto grid = leaf_grid(octree.frame, octree.tree);
  v["grid_s"] = w.seconds();
  v["grid_points"] = grid->GetNumberOfPoints();
  v["grid_cells"] = grid->GetNumberOfCells();
  v["after_grid"] = rss();
  std::cerr << "  vtk grid: " << grid->GetNumberOfCells() << " hexahedra, " << v["grid_s"]
            << " s\n";
  vtkNew<vtkStaticCellLocator> locator;
  locator->SetDataSet(grid);
  w.restart();
  locator->BuildLocator();
  v["locator_build_s"] = w.seconds();
  v["locator_divisions"] = {locator->GetDivisions()[0], locator->GetDivisions()[1],
                            locator->GetDivisions()[2]};
  v["after_locator"] = rss();
  std::cerr << "  vtk locator build: " << v["locator_build_s"] << " s\n";
  {
    // Single-threaded first calls (vtkDataSet: GetCell(id, vtkGenericCell*) is thread safe
    // only if first called from a single thread).
    vtkNew<vtkGenericCell> cell;
    grid->GetCell(0, cell);
    double x[3] = {points[0].x(), points[0].y(), points[0].z()}, pc[3], wt[8];
    locator->FindCell(x, 0.0, cell, pc, wt);
  }

  // How many points VTK gets: all if a single-thread pilot projects them within budget.
  size_t vtk_count = settings.vtk_points;
  std::vector<vtkIdType> ids;
  if (vtk_count == 0) {
    const size_t pilot = std::min<size_t>(200'000, points.size());
    const json p = time_vtk(locator, points, pilot, 1, ids);
    const double projected = p["s"].get<double>() * double(points.size()) / double(pilot);
    v["pilot"] = p;
    v["projected_full_s"] = projected;
    vtk_count = projected <= settings.vtk_budget_s ? points.size()
                                                   : std::min<size_t>(1'000'000, points.size());
  }
  vtk_count = std::min(vtk_count, points.size());
  v["points"] = vtk_count;
  v["all_points"] = vtk_count == points.size();
  std::vector<vtkIdType> ids2;
  v["find_cell_1_thread"] = time_vtk(locator, points, vtk_count, 1, ids);
  v["find_cell_2_threads"] = time_vtk(locator, points, vtk_count, 2, ids2);
  v["threads_identical"] = ids == ids2;
  size_t differ = 0;
  for (size_t i = 0; i < vtk_count; ++i) differ += Index(ids[i]) != leaf[i];
  v["cells_differing_from_octometric"] = differ;
  v["after_queries"] = rss();
  const double ours1 = q["cell_1_thread"]["queries_per_s"].get<double>();
  const double ours2 = q["cell_2_threads"]["queries_per_s"].get<double>();
  v["ratio_cell_1_thread"] = ours1 / v["find_cell_1_thread"]["queries_per_s"].get<double>();
  v["ratio_cell_2_threads"] = ours2 / v["find_cell_2_threads"]["queries_per_s"].get<double>();
  r["vtk"] = v;
  const double per_core =
      std::min(ours1, q["cell_2_threads"]["queries_per_s_per_core"].get<double>());
  r["aim_cell_queries_per_s_per_core"] = 5e6;
  r["aim_met"] = per_core >= 5e6;
  r["peak_rss_mb_at_end"] = peak_rss_mb();
  return r;
}

// apply_gradation(·, 0.3) alone on the torus tree at curvature angle `deg`.
json gradation_only(const surface::TriangleMesh& mesh, double deg) {
  pipeline::PipelineOptions options;
  options.octree.curvature_angle = to_radians(deg);
  options.octree.h_min = 0.002;
  Summary summary;
  auto stages = pipeline::run_pipeline(mesh, "bench", pipeline::Stage::surface, options, summary);
  const auto& surface = *stages.surface;
  pipeline::continue_pipeline(stages, pipeline::Stage::octree, options, summary);
  const auto& oct = *stages.octree;
  pipeline::continue_pipeline(stages, pipeline::Stage::skeleton, options, summary);
  const auto& skel = *stages.skeleton;
  const metric::SurfaceGeometry geometry{*stages.bvh, surface.split.mesh, surface.curvature};
  metric::Options mo = options.metric;
  mo.diffusion = metric::Diffusion::log_euclidean;
  mo.gradation = 0;
  metric::MetricReport rep;
  auto metrics = metric::build_metric(oct.octree, geometry, skel.skeleton.thickness, mo, rep,
                                      &skel.skeleton.graph);
  json r = [&] {
    json g;
    Stopwatch w;
    metric::GradationReport gr;
    metric::apply_gradation(oct.octree, metrics, 0.3, &gr);
    g["s"] = w.seconds();
    g["leaves_changed"] = gr.changed;
    g["pops"] = gr.pops;
    g["containment_tests"] = gr.tests;
    g["updates"] = gr.updates;
    return g;
  }();
  r["curvature_deg"] = deg;
  r["leaves"] = oct.octree.tree.size();
  std::cerr << "gradation alone, " << deg << " deg: " << r.dump() << "\n";
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out_path = "bench_metric.json", series = "8,4";
  double torus_fine_deg = 0.6;
  bool series_only = false;
  Settings settings;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--torus-fine-deg")
      torus_fine_deg = std::stod(argv[i + 1]);
    else if (key == "--points")
      settings.points = std::max<size_t>(1, std::stoull(argv[i + 1]));
    else if (key == "--vtk-points")
      settings.vtk_points = std::stoull(argv[i + 1]);
    else if (key == "--vtk-budget-s")
      settings.vtk_budget_s = std::stod(argv[i + 1]);
    else if (key == "--gradation-series")
      series = argv[i + 1];
    else if (key == "--series-only")
      series_only = std::stoi(argv[i + 1]) != 0;
    else if (key == "--repeat")
      settings.repeat = std::max(1, std::stoi(argv[i + 1]));
    else if (key == "--seed")
      settings.seed = std::stoull(argv[i + 1]);
    else if (key == "--out")
      out_path = argv[i + 1];
  }
  set_log_quiet(true);
  json report;
  report["benchmark"] = "metric";
  // bench_octree's torus_1m_fine: a tree of ≥ 5M leaves driven by curvature alone.
  pipeline::PipelineOptions fine;
  fine.octree.curvature_angle = to_radians(torus_fine_deg);
  fine.octree.h_min = 0.002;
  report["torus_fine_deg"] = torus_fine_deg;
  const auto torus = shapes::torus(3.0, 1.0, 1000, 500);
  if (!series_only) report["torus_1m_fine"] = in_child([&] { return run(torus, fine, settings); });
  json grad = json::array();
  for (size_t at = 0; at < series.size();) {
    const size_t comma = std::min(series.find(',', at), series.size());
    const double deg = std::stod(series.substr(at, comma - at));
    grad.push_back(in_child([&] { return gradation_only(torus, deg); }));
    at = comma + 1;
  }
  report["gradation_series"] = grad;
  std::ofstream(out_path) << report.dump(2) << "\n";
  std::cout << report.dump(2) << "\n";
  return 0;
}
