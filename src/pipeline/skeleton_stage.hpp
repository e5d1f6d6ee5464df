#pragma once
// The skeleton stage (doc/design.md §4): chessboard distance transform, maximal
// cells, separation-angle pruning and the thickness τ (skeleton::build_skeleton).
// Records "skeleton.*", "thickness.*" and their "timing.*".
#include "core/summary.hpp"
#include "pipeline/octree_stage.hpp"
#include "pipeline/pipeline_options.hpp"
#include "skeleton/build_skeleton.hpp"

namespace octometric::pipeline {

struct SkeletonStage {
  skeleton::Skeleton skeleton;
  skeleton::SkeletonReport report;
  skeleton::Options options;                        ///< as run, recorded with the figures
  double tau_min = 0, tau_median = 0, tau_max = 0;  ///< over the leaves not outside the solid
  double seconds = 0;

  void record(Summary& summary) const;
  void log() const;
};

SkeletonStage run_skeleton_stage(const OctreeStage& octree, const spatial::TriangleBVH& bvh,
                                 const PipelineOptions& options);

}  // namespace octometric::pipeline
