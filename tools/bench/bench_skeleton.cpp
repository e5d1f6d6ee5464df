// Skeleton benchmark: the phases of the skeleton stage (cell graph, chessboard distance
// transform by Dijkstra and by the paper's fixed-point iteration, maximal cells,
// separation-angle witnesses and pruning, thickness assembly, CG solve and the paper's
// Jacobi iteration, Eq. 2) on the large tree of bench_octree — the 1M-triangle torus at a
// small curvature angle and h_min 0.002 — and on a case file at a fine h_min. The
// phases are those of skeleton::build_skeleton, called one by one. Beside them: a tight
// reference solve (the errors in τ are measured against it), the Jacobi iteration run to
// the residual CG reached (jacobi()) and run until its τ is as accurate as CG's
// (jacobi_equal_accuracy()), each stopping early when projected beyond a time budget.
// Each run is a forked child so its peak RSS is its own; progress goes to stderr.
//   bench_skeleton [--torus-fine-deg DEG (0.6; 0 skips the torus)] [--case FILE]
//                  [--case-h-min H] [--case-curvature-deg DEG] [--max-jacobi-sweeps N]
//                  [--jacobi-budget-min M (30)] [--reference-tolerance T (1e-10)]
//                  [--build-skeleton 0|1 (0)] [--out FILE]
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/angles.hpp"
#include "core/log.hpp"
#include "core/memory.hpp"
#include "core/stopwatch.hpp"
#include "in_child.hpp"
#include "io/read_surface.hpp"
#include "pipeline/driver.hpp"
#include "shapes/shapes.hpp"
#include "skeleton/build_skeleton.hpp"
#include "skeleton/cell_graph.hpp"
#include "skeleton/distance_transform.hpp"
#include "skeleton/medial_cells.hpp"
#include "skeleton/thickness.hpp"

using namespace octometric;
using nlohmann::json;
using octometric::bench::in_child;

namespace {

struct Limits {
  int max_jacobi_sweeps = 200000;
  double jacobi_budget_s = 30 * 60;    ///< Jacobi stops early when projected beyond this
  int probe_sweeps = 1000;             ///< sweeps the projection is made from
  bool build_skeleton = false;         ///< also time skeleton::build_skeleton as a whole
  double reference_tolerance = 1e-10;  ///< of the reference solve τ errors are measured by
};

double max_relative_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (size_t i = 0; i < a.size(); ++i)
    d = std::max(d, std::abs(a[i] - b[i]) / std::max(std::abs(b[i]), 1e-300));
  return d;
}

// The paper's Jacobi iteration to `target`, the residual CG reached (SolveReport's
// measure: the largest correction one more sweep would make, relative to the largest τ).
// It first runs probe/2 and then probe sweeps (each call starts again from the system's
// first guess); if it has not converged, the rate of residual decrease over sweeps
// probe/2 … probe gives the sweeps still needed, and their time at the probe's seconds per
// sweep. The full run (to the target, the sweep cap, or the sweeps that fit in the budget,
// whichever comes first) follows only if that projection is within the budget; otherwise
// the result is the probe's, labelled "stopped_early" beside the projection. The
// projection is a log-linear extrapolation, not a bound: the rate of a Jacobi iteration
// tends to its spectral radius, but a maximum over rows can also speed up (it did on
// wj-narrow, doc/benchmarks.md).
json jacobi(const skeleton::CellGraph& graph, const skeleton::ThicknessSystem& system,
            double target, const std::vector<double>& tau_cg, const std::vector<double>& tau_ref,
            double cg_s, const Limits& limits) {
  json r;
  r["target_residual"] = target;
  r["max_sweeps"] = limits.max_jacobi_sweeps;
  auto record = [&](const skeleton::SolveReport& rep, double s, const std::vector<double>& tau) {
    r["s"] = s;
    r["sweeps"] = rep.iterations;
    r["residual"] = rep.residual;
    r["l2_residual"] = rep.l2_residual;
    r["converged"] = rep.converged;
    r["s_per_sweep"] = rep.iterations > 0 ? s / rep.iterations : 0.0;
    r["node_updates_per_s"] = double(system.rows) * rep.iterations / s;
    r["max_rel_diff_vs_cg"] = max_relative_difference(tau, tau_cg);
    if (!tau_ref.empty()) r["max_rel_error"] = max_relative_difference(tau, tau_ref);
  };
  auto run = [&](int sweeps, skeleton::SolveReport& rep, double& s) {
    Stopwatch w;
    auto tau = skeleton::iterate_thickness(graph, system, target, sweeps, rep);
    s = w.seconds();
    std::cerr << "  jacobi: " << rep.iterations << " sweeps, residual " << rep.residual << ", " << s
              << " s\n";
    return tau;
  };

  const int probe = std::min(limits.probe_sweeps, limits.max_jacobi_sweeps);
  skeleton::SolveReport half, full;
  double half_s = 0, full_s = 0;
  auto tau = run(std::max(1, probe / 2), half, half_s);
  if (half.converged || probe / 2 >= limits.max_jacobi_sweeps) {
    record(half, half_s, tau);
    r["status"] = half.converged ? "converged" : "stopped_at_cap";
    r["ratio_to_cg"] = half_s / cg_s;
    return r;
  }
  tau = run(probe, full, full_s);
  r["probe_s"] = half_s + full_s;
  if (full.converged || probe >= limits.max_jacobi_sweeps) {
    record(full, full_s, tau);
    r["status"] = full.converged ? "converged" : "stopped_at_cap";
    r["ratio_to_cg"] = full_s / cg_s;
    return r;
  }

  const double s_per_sweep = full_s / probe;
  const double rate =
      std::pow(full.residual / half.residual, 1.0 / double(full.iterations - half.iterations));
  double needed = std::numeric_limits<double>::infinity();
  if (rate < 1)
    needed = full.iterations + std::ceil(std::log(target / full.residual) / std::log(rate));
  const double projected_s = needed * s_per_sweep;
  json projection;
  projection["from_sweeps"] = {half.iterations, full.iterations};
  projection["residuals"] = {half.residual, full.residual};
  projection["rate_per_sweep"] = rate;
  projection["sweeps_estimate"] = needed;
  projection["s_estimate"] = projected_s;
  projection["ratio_to_cg_estimate"] = projected_s / cg_s;
  projection["note"] =
      "not measured: extrapolated (log-linear) from the residual decrease over the probe "
      "sweeps at the probe's seconds per sweep; an estimate, not a bound";
  r["projection"] = projection;
  std::cerr << "  jacobi projection (estimate): " << needed << " sweeps, " << projected_s << " s\n";
  if (projected_s <= limits.jacobi_budget_s) {
    // Within the budget by the projection; still never more sweeps than fit in it.
    const int budget_sweeps = int(std::min(double(limits.max_jacobi_sweeps),
                                           std::floor(limits.jacobi_budget_s / s_per_sweep)));
    double s = 0;
    tau = run(budget_sweeps, full, s);
    record(full, s, tau);
    r["status"] = full.converged                             ? "converged"
                  : budget_sweeps < limits.max_jacobi_sweeps ? "stopped_at_budget"
                                                             : "stopped_at_cap";
    r["ratio_to_cg"] = s / cg_s;
  } else {
    record(full, full_s, tau);
    r["status"] = "stopped_early";
    r["status_note"] =
        "not run to the target: projected beyond the budget; sweeps / residual / s are "
        "those of the probe, the full figures are only projected";
  }
  r["budget_s"] = limits.jacobi_budget_s;
  return r;
}

// Jacobi run until its τ is as accurate as CG's (largest relative error against the
// reference solve at most `cg_error`): sweep counts doubling from 100, each run from the
// first guess, while the next run (about twice the last) fits in what is left of the
// budget. If the budget runs out first, the error decrease over the last two runs gives a
// projection of the sweeps and seconds needed — an estimate, as in jacobi().
json jacobi_equal_accuracy(const skeleton::CellGraph& graph,
                           const skeleton::ThicknessSystem& system,
                           const std::vector<double>& tau_ref, double cg_error, double cg_s,
                           const Limits& limits) {
  json r, runs = json::array();
  r["target_max_rel_error"] = cg_error;
  double spent = 0, last_s = 0;
  for (int sweeps = 100;; sweeps *= 2) {
    if (sweeps > limits.max_jacobi_sweeps) {
      r["status"] = "stopped_at_cap";
      break;
    }
    if (last_s > 0 && spent + 2 * last_s > limits.jacobi_budget_s) {
      r["status"] = "stopped_at_budget";
      break;
    }
    skeleton::SolveReport rep;
    Stopwatch w;
    const auto tau = skeleton::iterate_thickness(graph, system, 0.0, sweeps, rep);
    last_s = w.seconds();
    spent += last_s;
    const double error = max_relative_difference(tau, tau_ref);
    std::cerr << "  jacobi (equal accuracy): " << sweeps << " sweeps, error " << error << ", "
              << last_s << " s\n";
    runs.push_back({{"sweeps", sweeps},
                    {"s", last_s},
                    {"max_rel_error", error},
                    {"residual", rep.residual},
                    {"l2_residual", rep.l2_residual}});
    if (error <= cg_error) {
      r["status"] = "reached";
      r["sweeps_upper_bound"] = sweeps;  // the previous count (half) did not reach it
      r["s"] = last_s;
      r["ratio_to_cg"] = last_s / cg_s;
      break;
    }
    if (sweeps > std::numeric_limits<int>::max() / 2) break;
  }
  r["runs"] = runs;
  r["spent_s"] = spent;
  r["budget_s"] = limits.jacobi_budget_s;
  if (r["status"] != "reached" && runs.size() >= 2) {
    const auto& a = runs[runs.size() - 2];
    const auto& b = runs[runs.size() - 1];
    const double ea = a["max_rel_error"], eb = b["max_rel_error"];
    const int ka = a["sweeps"], kb = b["sweeps"];
    const double rate = std::pow(eb / ea, 1.0 / double(kb - ka));
    double needed = std::numeric_limits<double>::infinity();
    if (rate < 1) needed = kb + std::ceil(std::log(cg_error / eb) / std::log(rate));
    const double projected_s = needed * b["s"].get<double>() / kb;
    json projection;
    projection["rate_per_sweep"] = rate;
    projection["sweeps_estimate"] = needed;
    projection["s_estimate"] = projected_s;
    projection["ratio_to_cg_estimate"] = projected_s / cg_s;
    projection["note"] =
        "not measured: extrapolated (log-linear) from the error decrease over the last two "
        "runs at the last run's seconds per sweep; an estimate, not a bound";
    r["projection"] = projection;
  }
  return r;
}

json run(const surface::TriangleMesh& mesh, const pipeline::PipelineOptions& options,
         const Limits& limits) {
  json r;
  r["triangles"] = mesh.num_triangles();
  r["threads"] = omp_get_max_threads();
  Summary summary;
  Stopwatch w;
  auto stages = pipeline::run_pipeline(mesh, "bench", pipeline::Stage::surface, options, summary);
  r["surface_s"] = w.seconds();
  w.restart();
  pipeline::continue_pipeline(stages, pipeline::Stage::octree, options, summary);
  const auto& oct = *stages.octree;
  r["octree_s"] = w.seconds();
  const auto& octree = oct.octree;
  const auto& bvh = *stages.bvh;
  r["leaves"] = octree.tree.size();
  std::cerr << "octree: " << octree.tree.size() << " leaves, " << r["octree_s"] << " s\n";
  r["rss_before_skeleton_mb"] = current_rss_mb();
  r["peak_rss_before_skeleton_mb"] = peak_rss_mb();

  const skeleton::Options sk;  // defaults: prune below 2π/3, τ from the Euclidean witness
  r["prune_angle_deg"] = to_degrees(sk.prune_angle);
  r["thickness_from"] = skeleton::to_string(sk.thickness_from);
  r["solver_tolerance"] = sk.solver_tolerance;
  json phases;
  double nodes = 0, stage_s = 0;
  auto phase = [&](const char* name, double s) {
    std::cerr << "  " << name << ": " << s << " s\n";
    phases[name]["s"] = s;
    phases[name]["nodes_per_s"] = nodes / s;
    phases[name]["rss_mb"] = current_rss_mb();  // after the phase
    phases[name]["peak_rss_mb"] = peak_rss_mb();
  };

  // The phases of skeleton::build_skeleton, in its order.
  w.restart();
  const skeleton::CellGraph graph = skeleton::build_cell_graph(octree);
  const double graph_s = w.seconds();
  nodes = double(graph.size());
  phase("graph", graph_s);
  r["nodes"] = graph.size();
  r["vertex_neighbour_entries"] = graph.neighbour.size();

  w.restart();
  const std::vector<std::int64_t> delta = skeleton::chessboard_distance(octree, graph);
  const double dijkstra_s = w.seconds();
  phase("distance_dijkstra", dijkstra_s);
  const double half_unit = octree.frame.unit() / 2;
  std::vector<double> delta_world(delta.size());
  for (size_t n = 0; n < delta.size(); ++n) delta_world[n] = double(delta[n]) * half_unit;
  r["max_delta"] = *std::max_element(delta_world.begin(), delta_world.end());

  w.restart();
  const std::vector<Index> maximal = skeleton::maximal_cells(octree, graph, delta);
  const double maximal_s = w.seconds();
  phase("maximal_cells", maximal_s);

  w.restart();
  std::vector<Index> cells;
  cells.reserve(maximal.size());
  for (const Index n : maximal) cells.push_back(graph.leaf[size_t(n)]);
  const auto witness = skeleton::witness_cells(octree, bvh, cells);
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> dirichlet(size_t(graph.size()), kNaN), maximal_value(dirichlet);
  Index pruned = 0;
  for (size_t k = 0; k < maximal.size(); ++k) {
    const double tau = skeleton::euclidean_thickness(witness[k]);
    maximal_value[size_t(maximal[k])] = tau;
    if (witness[k].angle >= sk.prune_angle)
      dirichlet[size_t(maximal[k])] = tau;
    else
      ++pruned;
  }
  const double witness_s = w.seconds();
  phase("witnesses_pruning", witness_s);
  r["maximal_cells"] = maximal.size();
  r["pruned"] = pruned;
  r["kept"] = Index(maximal.size()) - pruned;

  w.restart();
  const skeleton::ThicknessSystem system =
      skeleton::assemble_thickness(octree, graph, dirichlet, maximal_value, delta_world);
  const double assembly_s = w.seconds();
  phase("assembly", assembly_s);
  r["unknowns"] = system.rows;
  r["couplings"] = system.laplacian.column.size();
  r["components"] = system.components;
  r["reinstated_components"] = system.reinstated_components;
  r["uniform_components"] = system.uniform_components;

  // The set-up part of the CG solve (matrix, incomplete Cholesky factor, first residual):
  // the same call with a tolerance the first guess already meets.
  skeleton::SolveReport setup;
  w.restart();
  try {
    skeleton::solve_thickness(graph, system, 1.0, setup);
  } catch (const std::exception&) {
  }
  const double setup_s = w.seconds();
  std::cerr << "  cg_setup (tolerance 1): " << setup_s << " s, " << setup.iterations
            << " iterations\n";

  skeleton::SolveReport cg;
  std::vector<double> tau_cg;
  w.restart();
  try {
    tau_cg = skeleton::solve_thickness(graph, system, sk.solver_tolerance, cg);
  } catch (const std::exception& e) {
    r["cg_error"] = e.what();
  }
  const double cg_s = w.seconds();
  phase("cg_solve", cg_s);
  phases["cg_solve"]["iterations"] = cg.iterations;
  phases["cg_solve"]["residual"] = cg.residual;
  phases["cg_solve"]["l2_residual"] = cg.l2_residual;
  phases["cg_solve"]["converged"] = cg.converged;
  phases["cg_solve"]["setup_s"] = setup_s;
  phases["cg_solve"]["setup_iterations"] = setup.iterations;
  phases["cg_solve"]["s_per_iteration"] =
      cg.iterations > setup.iterations ? (cg_s - setup_s) / (cg.iterations - setup.iterations)
                                       : 0.0;
  stage_s = graph_s + dijkstra_s + maximal_s + witness_s + assembly_s + cg_s;
  r["skeleton_stage_s"] = stage_s;
  r["skeleton_stage_nodes_per_s"] = nodes / stage_s;
  r["rss_after_skeleton_mb"] = current_rss_mb();
  r["peak_rss_after_skeleton_mb"] = peak_rss_mb();

  // The paper's algorithms beside them.
  int sweeps = 0;
  w.restart();
  const auto delta_iterative = skeleton::chessboard_distance_iterative(octree, graph, sweeps);
  const double iterative_s = w.seconds();
  phase("distance_iterative", iterative_s);
  phases["distance_iterative"]["sweeps"] = sweeps;
  phases["distance_iterative"]["node_updates_per_s"] = nodes * sweeps / iterative_s;
  phases["distance_iterative"]["identical"] = delta_iterative == delta;
  r["distance_iterative_over_dijkstra"] = iterative_s / dijkstra_s;

  // A tight solve as the reference for the errors in τ of CG and Jacobi.
  std::vector<double> tau_ref;
  if (!tau_cg.empty()) {
    skeleton::SolveReport ref;
    w.restart();
    try {
      tau_ref = skeleton::solve_thickness(graph, system, limits.reference_tolerance, ref);
    } catch (const std::exception& e) {
      r["reference_error"] = e.what();
    }
    json reference;
    reference["tolerance"] = limits.reference_tolerance;
    reference["s"] = w.seconds();
    reference["iterations"] = ref.iterations;
    reference["residual"] = ref.residual;
    reference["l2_residual"] = ref.l2_residual;
    std::cerr << "  reference solve: " << ref.iterations << " iterations, " << reference["s"]
              << " s\n";
    r["reference_solve"] = reference;
    if (!tau_ref.empty())
      phases["cg_solve"]["max_rel_error"] = max_relative_difference(tau_cg, tau_ref);
  }

  if (!tau_cg.empty()) {
    phases["jacobi"] = jacobi(graph, system, cg.residual, tau_cg, tau_ref, cg_s, limits);
    auto& j = phases["jacobi"];
    j["nodes_per_s"] = nodes / j["s"].get<double>();
    j["rss_mb"] = current_rss_mb();
    j["peak_rss_mb"] = peak_rss_mb();
    if (j.contains("ratio_to_cg"))
      r["jacobi_s_over_cg_s"] = j["ratio_to_cg"];
    else
      r["jacobi_s_over_cg_s_projected"] = j["projection"]["ratio_to_cg_estimate"];
  }
  if (!tau_ref.empty())
    phases["jacobi_equal_accuracy"] = jacobi_equal_accuracy(
        graph, system, tau_ref, phases["cg_solve"]["max_rel_error"].get<double>(), cg_s, limits);
  r["phases"] = phases;
  r["rss_after_alternatives_mb"] = current_rss_mb();
  r["peak_rss_after_alternatives_mb"] = peak_rss_mb();

  if (limits.build_skeleton) {
    // skeleton::build_skeleton as a whole, as a check that the phases above are its own.
    skeleton::SkeletonReport report;
    w.restart();
    const auto result = skeleton::build_skeleton(octree, bvh, sk, report);
    json b;
    b["s"] = w.seconds();
    b["graph_s"] = report.graph_s;
    b["distance_s"] = report.distance_s;
    b["skeleton_s"] = report.skeleton_s;
    b["thickness_s"] = report.thickness_s;
    b["cells"] = report.cells;
    b["pruned"] = report.pruned;
    b["unknowns"] = report.unknowns;
    b["cg_iterations"] = report.solve.iterations;
    b["same_as_phases"] = report.nodes == graph.size() && report.cells == Index(maximal.size()) &&
                          report.pruned == pruned && report.unknowns == system.rows &&
                          report.solve.iterations == cg.iterations;
    r["build_skeleton"] = b;
  }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  std::string case_path, out_path = "bench_skeleton.json";
  double case_h_min = 0, case_curvature_deg = 22.5, torus_fine_deg = 0.6;
  Limits limits;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--case")
      case_path = argv[i + 1];
    else if (key == "--case-h-min")
      case_h_min = std::stod(argv[i + 1]);
    else if (key == "--case-curvature-deg")
      case_curvature_deg = std::stod(argv[i + 1]);
    else if (key == "--torus-fine-deg")
      torus_fine_deg = std::stod(argv[i + 1]);
    else if (key == "--max-jacobi-sweeps")
      limits.max_jacobi_sweeps = std::max(1, std::stoi(argv[i + 1]));
    else if (key == "--jacobi-budget-min")
      limits.jacobi_budget_s = 60 * std::stod(argv[i + 1]);
    else if (key == "--reference-tolerance")
      limits.reference_tolerance = std::stod(argv[i + 1]);
    else if (key == "--build-skeleton")
      limits.build_skeleton = std::stoi(argv[i + 1]) != 0;
    else if (key == "--out")
      out_path = argv[i + 1];
  }
  set_log_quiet(true);
  json report;
  report["benchmark"] = "skeleton";
  report["max_jacobi_sweeps"] = limits.max_jacobi_sweeps;
  report["jacobi_budget_s"] = limits.jacobi_budget_s;
  report["reference_tolerance"] = limits.reference_tolerance;
  if (torus_fine_deg > 0) {
    // bench_octree's torus_1m_fine: a tree of ≥ 5M leaves driven by curvature alone.
    pipeline::PipelineOptions fine;
    fine.octree.curvature_angle = to_radians(torus_fine_deg);
    fine.octree.h_min = 0.002;
    report["torus_fine_deg"] = torus_fine_deg;
    const auto torus = shapes::torus(3.0, 1.0, 1000, 500);
    report["torus_1m_fine"] = in_child([&] { return run(torus, fine, limits); });
  }
  if (!case_path.empty()) {
    pipeline::PipelineOptions fine;
    fine.octree.h_min = case_h_min;
    fine.octree.curvature_angle = to_radians(case_curvature_deg);
    report["case_curvature_deg"] = case_curvature_deg;
    report["case_h_min"] = case_h_min;
    report["case"] = case_path;
    report["case_fine"] = in_child([&] { return run(io::read_surface(case_path), fine, limits); });
  }
  std::ofstream(out_path) << report.dump(2) << "\n";
  std::cout << report.dump(2) << "\n";
  return 0;
}
