#include "pipeline/octree_stage.hpp"

#include <cstdio>
#include <string>

#include "core/log.hpp"
#include "core/stopwatch.hpp"

namespace octometric::pipeline {
namespace {

std::string hex64(std::uint64_t v) {
  char buf[19];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

std::array<Index, 3> class_counts(const octree::Octree& t) {
  std::array<Index, 3> counts{0, 0, 0};
  for (auto c : t.cell_class) ++counts[size_t(c)];
  return counts;
}

}  // namespace

OctreeStage run_octree_stage(const SurfaceStage& surface, const spatial::TriangleBVH& bvh,
                             const PipelineOptions& options) {
  Stopwatch watch;
  OctreeStage stage;
  // h_min / h_max resolve inside build_octree; the targets are clamped there as well, so
  // pass the curvature-only sizes here (clamped to the diagonal for infinite ones).
  const double diagonal = bounding_box(surface.surface.mesh.V).diagonal();
  const auto targets = octree::triangle_target_sizes(surface.split.mesh, surface.curvature,
                                                     options.octree.curvature_angle, 0.0, diagonal);
  stage.octree = octree::build_octree(bvh, targets, options.octree, stage.report);
  stage.separation = options.octree.separation;
  stage.seconds = watch.seconds();
  return stage;
}

void OctreeStage::record(Summary& summary) const {
  const auto& t = octree;
  const auto& r = report;
  const auto counts = class_counts(t);
  summary.set("octree.leaves", t.tree.size());
  summary.set("octree.levels", t.tree.level_histogram());
  summary.set("octree.boundary", counts[size_t(octree::CellClass::boundary)]);
  summary.set("octree.interior", counts[size_t(octree::CellClass::interior)]);
  summary.set("octree.exterior", counts[size_t(octree::CellClass::exterior)]);
  summary.set("octree.h_min", t.h_min);
  summary.set("octree.h_max", t.h_max);
  summary.set("octree.finest_level", t.finest_level);
  summary.set("octree.coarsest_level", t.coarsest_level);
  summary.set("octree.root_size", t.frame.root_size);
  summary.set("octree.curvature_passes", r.curvature_passes);
  summary.set("octree.separation", separation);
  summary.set("octree.separation_iterations", r.separation_iterations);
  summary.set("octree.separation_refined_per_iteration", r.separation_refined_per_iteration);
  summary.set("octree.separation_refined", r.separation_refined);
  summary.set("octree.separation_unresolved", r.separation_unresolved);
  summary.set("octree.max_leaves", r.max_leaves);
  summary.set("octree.checksum", hex64(t.tree.checksum()));
  summary.set("timing.octree_curvature_s", r.curvature_s);
  summary.set("timing.octree_balance_s", r.balance_s);
  summary.set("timing.octree_classify_s", r.classify_s);
  summary.set("timing.octree_separation_s", r.separation_s);
  summary.set("timing.octree_s", seconds);
}

void OctreeStage::log() const {
  const auto counts = class_counts(octree);
  log_line("octree", std::to_string(octree.tree.size()) + " leaves (" + std::to_string(counts[2]) +
                         " boundary, " + std::to_string(counts[1]) + " interior, " +
                         std::to_string(counts[0]) + " exterior), " +
                         std::to_string(report.separation_iterations) + " separation iterations");
}

}  // namespace octometric::pipeline
