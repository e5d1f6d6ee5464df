#pragma once
// The sizing stage (doc/design.md §6): the size sources turned on in
// options.sizing, each an isotropic size per leaf, handed to the metric stage, which
// intersects them with the geometric metric and records which one set each leaf's size.
// Records "sizing.*" (per source: entities or points, smallest size, seconds) and
// timing.sizing_s.
#include <optional>
#include <string>
#include <vector>

#include "core/summary.hpp"
#include "metric/build_metric.hpp"
#include "pipeline/octree_stage.hpp"
#include "pipeline/pipeline_options.hpp"
#include "pipeline/skeleton_stage.hpp"
#include "pipeline/surface_stage.hpp"
#include "sizing/quadros_size_field.hpp"
#include "sizing/zhu_sizes.hpp"

namespace octometric::pipeline {

struct SizingStage {
  /// One SizeSource per source family that is on, in this order: fixed, curvature,
  /// proximity (Zhu), skeleton-source (Quadros: its three point types together). Empty
  /// when none is on.
  std::vector<metric::SizeSource> sources;
  struct Zhu {
    std::string name;  ///< fixed, curvature or proximity
    sizing::ZhuSourceReport report;
    double min_size = 0;  ///< the smallest size it gives a solid leaf (0: none finite)
  };
  std::vector<Zhu> zhu;                          ///< the Zhu sources that ran, in order
  std::optional<sizing::QuadrosReport> quadros;  ///< when Quadros's sources ran
  bool on = false;                               ///< any source was asked for (the stage ran)
  double lattice_s = 0, seconds = 0;

  void record(Summary& summary) const;
  void log() const;
};

SizingStage run_sizing_stage(const SurfaceStage& surface, const OctreeStage& octree,
                             const spatial::TriangleBVH& bvh, const SkeletonStage& skeleton,
                             const PipelineOptions& options);

}  // namespace octometric::pipeline
