#pragma once
// The sizing stage of a run (DESIGN.md stage 6): the size sources turned on in
// options.sizing, each an isotropic size per leaf, handed to the metric stage, which
// intersects them with the geometric metric and records which one set each leaf's size.
// Records "sizing.*" (per source: entities or points, smallest size, seconds) and
// "timing.sizing_s".
#include <vector>

#include "core/summary.hpp"
#include "metric/build_metric.hpp"
#include "pipeline/pipeline_options.hpp"
#include "pipeline/run_octree.hpp"
#include "pipeline/run_skeleton.hpp"
#include "pipeline/run_surface.hpp"

namespace octometric::pipeline {

/// One SizeSource per source family that is on, in this order: fixed, curvature,
/// proximity (Zhu), skeleton-source (Quadros: its three point types together). Empty when
/// none is on.
std::vector<metric::SizeSource> run_sizing_stage(const SurfaceStage& surface,
                                                 const OctreeStage& octree,
                                                 const SkeletonStage& skeleton,
                                                 const PipelineOptions& options, Summary& summary);

}  // namespace octometric::pipeline
