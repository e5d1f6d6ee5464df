#include "pipeline/metric_stage.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/log.hpp"
#include "core/stopwatch.hpp"

namespace octometric::pipeline {
namespace {

// Smallest and largest size and largest anisotropy over the solid's SPD leaves; counts
// the leaves that are not SPD.
void size_range(MetricStage& stage, const std::vector<metric::Metric>& metrics,
                const octree::Octree& octree) {
  for (size_t i = 0; i < metrics.size(); ++i) {
    if (!metrics[i].is_spd()) {
      ++stage.not_spd;
      continue;
    }
    if (octree.cell_class[i] == octree::CellClass::exterior) continue;
    const Vec3 h = metrics[i].sizes();
    stage.h_min = std::min(stage.h_min, h[2]);
    stage.h_max = std::max(stage.h_max, h[0]);
    stage.max_anisotropy = std::max(stage.max_anisotropy, h[0] / h[2]);
  }
}

}  // namespace

MetricStage run_metric_stage(const SurfaceStage& surface, const OctreeStage& octree,
                             const spatial::TriangleBVH& bvh, const SkeletonStage& skeleton,
                             const SizingStage& sizing, const PipelineOptions& options) {
  Stopwatch watch;
  const metric::SurfaceGeometry geometry{bvh, surface.split.mesh, surface.curvature};
  metric::MetricReport report;
  std::vector<metric::Provenance> provenance;
  auto metrics =
      metric::build_metric(octree.octree, geometry, skeleton.skeleton.thickness, options.metric,
                           report, &skeleton.skeleton.graph, sizing.sources, &provenance);
  MetricStage stage{metric::MetricField(octree.octree.frame, octree.octree.tree, std::move(metrics),
                                        report.h_inf, std::move(provenance)),
                    report, options.metric};
  size_range(stage, stage.field.metrics(), octree.octree);
  stage.predicted = metric::predicted_elements(stage.field, bvh);
  stage.seconds = watch.seconds();
  return stage;
}

void MetricStage::record(Summary& summary) const {
  for (int k = 0; k < metric::kProvenanceCount; ++k)
    summary.set("metric.provenance." + std::string(metric::to_string(metric::Provenance(k))),
                report.provenance[size_t(k)]);
  summary.set("metric.lowered_by_sources", report.lowered_by_sources);
  summary.set("metric.diffusion", metric::to_string(options.diffusion));
  summary.set("metric.gradation", options.gradation);
  summary.set("metric.cells_across", options.cells_across);
  summary.set("metric.h_min", h_min);
  summary.set("metric.h_max", h_max);
  summary.set("metric.h_inf", report.h_inf);
  summary.set("metric.max_anisotropy", max_anisotropy);
  summary.set("metric.spd_violations", report.spd_violations + not_spd);
  summary.set("metric.graded", report.graded);
  summary.set("metric.solver_iterations", report.solve.iterations);
  summary.set("metric.solver_residual", report.solve.residual);
  summary.set("metric.predicted_hexes", predicted.count);
  summary.set("timing.metric_predicted_s", predicted.seconds);
  summary.set("timing.metric_boundary_s", report.boundary_s);
  summary.set("timing.metric_diffusion_s", report.diffusion_s);
  summary.set("timing.metric_gradation_s", report.gradation_s);
  summary.set("timing.metric_s", seconds);
}

void MetricStage::log() const {
  log_line("metric", "sizes " + std::to_string(h_min) + " .. " + std::to_string(h_max) +
                         " in the solid, anisotropy up to " + std::to_string(max_anisotropy) +
                         ", " + std::to_string(report.spd_violations + not_spd) +
                         " SPD violations (" + metric::to_string(options.diffusion) +
                         "); predicts " + std::to_string(std::llround(predicted.count)) +
                         " hexes (the integral of sqrt(det M) over the solid)");
}

}  // namespace octometric::pipeline
