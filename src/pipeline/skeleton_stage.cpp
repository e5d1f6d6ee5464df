#include "pipeline/skeleton_stage.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "core/log.hpp"
#include "core/stopwatch.hpp"

namespace octometric::pipeline {
namespace {

// Smallest, median and largest τ over the leaves not outside the solid.
void thickness_range(SkeletonStage& stage, const octree::Octree& octree) {
  std::vector<double> tau;
  tau.reserve(size_t(stage.report.nodes));
  for (size_t i = 0; i < stage.skeleton.thickness.size(); ++i)
    if (octree.cell_class[i] != octree::CellClass::exterior)
      tau.push_back(stage.skeleton.thickness[i]);
  if (tau.empty()) return;
  const auto mid = tau.begin() + std::ptrdiff_t(tau.size() / 2);
  std::nth_element(tau.begin(), mid, tau.end());
  stage.tau_median = *mid;
  const auto [lo, hi] = std::minmax_element(tau.begin(), tau.end());
  stage.tau_min = *lo;
  stage.tau_max = *hi;
}

}  // namespace

SkeletonStage run_skeleton_stage(const OctreeStage& octree, const spatial::TriangleBVH& bvh,
                                 const PipelineOptions& options) {
  Stopwatch watch;
  SkeletonStage stage;
  stage.options = options.skeleton;
  stage.skeleton = skeleton::build_skeleton(octree.octree, bvh, options.skeleton, stage.report);
  thickness_range(stage, octree.octree);
  stage.seconds = watch.seconds();
  return stage;
}

void SkeletonStage::record(Summary& summary) const {
  const auto& r = report;
  double d_max = 0;
  for (const double d : skeleton.delta) d_max = std::max(d_max, d);
  summary.set("skeleton.cells", r.cells);
  summary.set("skeleton.pruned", r.pruned);
  summary.set("skeleton.kept", r.cells - r.pruned);
  summary.set("skeleton.prune_angle_deg", to_degrees(options.prune_angle));
  summary.set("skeleton.delta_max", d_max);
  summary.set("thickness.from", skeleton::to_string(options.thickness_from));
  summary.set("thickness.min", tau_min);
  summary.set("thickness.median", tau_median);
  summary.set("thickness.max", tau_max);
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
  summary.set("timing.skeleton_stage_s", seconds);
}

void SkeletonStage::log() const {
  log_line("skeleton", std::to_string(report.cells) + " maximal cells, " +
                           std::to_string(report.pruned) + " pruned; thickness " +
                           std::to_string(tau_min) + " .. " + std::to_string(tau_max) +
                           " (median " + std::to_string(tau_median) + "), " +
                           std::to_string(report.solve.iterations) + " CG iterations");
}

}  // namespace octometric::pipeline
