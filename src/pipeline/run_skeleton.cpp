#include "pipeline/run_skeleton.hpp"

#include <algorithm>
#include <numbers>

#include "core/log.hpp"
#include "core/output_files.hpp"
#include "core/stopwatch.hpp"
#include "io/write_surface_vtp.hpp"

namespace octometric::pipeline {

SkeletonStage run_skeleton_stage(const OctreeStage& octree, const PipelineOptions& options,
                                 Summary& summary) {
  Stopwatch watch;
  SkeletonStage stage;
  stage.skeleton =
      skeleton::build_skeleton(octree.octree, *octree.bvh, options.skeleton, stage.report);
  const auto& s = stage.skeleton;
  const auto& r = stage.report;

  std::vector<double> tau;
  tau.reserve(size_t(r.nodes));
  for (size_t i = 0; i < s.thickness.size(); ++i)
    if (octree.octree.cell_class[i] != octree::CellClass::exterior) tau.push_back(s.thickness[i]);
  double t_min = 0, t_median = 0, t_max = 0;
  if (!tau.empty()) {
    const auto mid = tau.begin() + std::ptrdiff_t(tau.size() / 2);
    std::nth_element(tau.begin(), mid, tau.end());
    t_median = *mid;
    const auto [lo, hi] = std::minmax_element(tau.begin(), tau.end());
    t_min = *lo;
    t_max = *hi;
  }
  double d_max = 0;
  for (const double d : s.delta) d_max = std::max(d_max, d);

  summary.set("skeleton.cells", r.cells);
  summary.set("skeleton.pruned", r.pruned);
  summary.set("skeleton.kept", r.cells - r.pruned);
  summary.set("skeleton.prune_angle_deg", skeleton::to_degrees(options.skeleton.prune_angle));
  summary.set("skeleton.delta_max", d_max);
  summary.set("thickness.from", skeleton::to_string(options.skeleton.thickness_from));
  summary.set("thickness.min", t_min);
  summary.set("thickness.median", t_median);
  summary.set("thickness.max", t_max);
  summary.set("thickness.cells", r.nodes);
  summary.set("thickness.unknowns", r.unknowns);
  summary.set("thickness.components", r.components);
  summary.set("thickness.components_reinstated", r.reinstated_components);
  summary.set("thickness.components_uniform", r.uniform_components);
  summary.set("thickness.solver_iterations", r.solve.iterations);
  summary.set("thickness.solver_residual", r.solve.residual);
  summary.set("timing.cell_graph_s", r.graph_s);
  summary.set("timing.distance_s", r.distance_s);
  summary.set("timing.skeleton_s", r.skeleton_s);
  summary.set("timing.thickness_s", r.thickness_s);
  summary.set("timing.skeleton_witness_s", r.witness_s);
  summary.set("timing.thickness_assemble_s", r.assemble_s);
  summary.set("timing.thickness_solve_s", r.solve_s);
  summary.set("timing.skeleton_stage_s", watch.seconds());
  log_line("skeleton", std::to_string(r.cells) + " maximal cells, " + std::to_string(r.pruned) +
                           " pruned; thickness " + std::to_string(t_min) + " .. " +
                           std::to_string(t_max) + " (median " + std::to_string(t_median) + "), " +
                           std::to_string(r.solve.iterations) + " CG iterations");
  return stage;
}

std::vector<io::CellField> skeleton_fields(const skeleton::Skeleton& s) {
  io::CellField delta{"delta", 1, s.delta, false}, tau{"thickness", 1, s.thickness, false};
  io::CellField flag{"skeleton", 1, {}, true};
  flag.values.reserve(s.flag.size());
  for (const auto f : s.flag) flag.values.push_back(double(f));
  return {delta, tau, flag};
}

void write_skeleton_vtu(const std::filesystem::path& path, const octree::Octree& octree,
                        const skeleton::Skeleton& s) {
  std::vector<octree::Octant> cells;
  io::CellField delta{"delta", 1, {}, false}, angle{"separation_angle", 1, {}, false};
  io::CellField estimate{"thickness_estimate", 1, {}, false}, pruned{"pruned", 1, {}, true};
  for (size_t k = 0; k < s.cells.size(); ++k) {
    const Index leaf = s.cells[k];
    cells.push_back(octree.tree.leaf(leaf));
    delta.values.push_back(s.delta[size_t(leaf)]);
    angle.values.push_back(s.angle[k] * 180 / std::numbers::pi);
    estimate.values.push_back(s.cell_thickness[k]);
    pruned.values.push_back(s.flag[size_t(leaf)] == skeleton::SkeletonFlag::pruned ? 1 : 0);
  }
  io::write_cells_vtu(path, octree.frame, cells, {delta, angle, estimate, pruned});
}

void run_skeleton_command(const std::filesystem::path& input, const std::filesystem::path& out_dir,
                          const PipelineOptions& options) {
  Summary summary;
  Stopwatch total;
  const SurfaceStage surface = read_and_run_surface(input, options, summary);
  const OctreeStage octree = run_octree_stage(surface, options, summary);
  const SkeletonStage skel = run_skeleton_stage(octree, options, summary);
  OutputDirectory out(out_dir);
  out.create();
  Stopwatch watch;
  io::write_surface_vtp(out.file("surface.vtp"), surface.surface, surface.split, surface.curvature);
  auto fields = octree_fields(octree.octree);
  for (auto& f : skeleton_fields(skel.skeleton)) fields.push_back(std::move(f));
  io::write_octree_vtu(out.file("octree.vtu"), octree.octree.frame, octree.octree.tree, fields);
  write_skeleton_vtu(out.file("skeleton.vtu"), octree.octree, skel.skeleton);
  finish_command(out, summary, input, total, watch);
}

}  // namespace octometric::pipeline
