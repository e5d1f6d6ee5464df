#pragma once
// The metric stage (doc/design.md §5, §7): boundary metrics from curvature and
// thickness, diffusion into the interior, the size sources intersected, gradation
// (metric::build_metric), as a queryable MetricField, and the hex count it predicts
// (metric::predicted_elements). Records "metric.*" and "timing.metric*_s".
#include "core/summary.hpp"
#include "metric/build_metric.hpp"
#include "metric/field.hpp"
#include "metric/predicted_elements.hpp"
#include "pipeline/octree_stage.hpp"
#include "pipeline/pipeline_options.hpp"
#include "pipeline/sizing_stage.hpp"
#include "pipeline/skeleton_stage.hpp"
#include "pipeline/surface_stage.hpp"

namespace octometric::pipeline {

struct MetricStage {
  metric::MetricField field;
  metric::MetricReport report;
  metric::Options options;                              ///< as run, recorded with the figures
  double h_min = 1e300, h_max = 0, max_anisotropy = 1;  ///< over the solid's SPD leaves
  Index not_spd = 0;                                    ///< leaves whose metric is not SPD
  metric::PredictedElements predicted{};                ///< N* = ∫ sqrt(det M) over the solid
  double seconds = 0;

  void record(Summary& summary) const;
  void log() const;
};

MetricStage run_metric_stage(const SurfaceStage& surface, const OctreeStage& octree,
                             const spatial::TriangleBVH& bvh, const SkeletonStage& skeleton,
                             const SizingStage& sizing, const PipelineOptions& options);

}  // namespace octometric::pipeline
