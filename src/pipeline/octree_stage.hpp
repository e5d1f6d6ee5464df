#pragma once
// The octree stage (doc/design.md §3): target sizes from the patch curvature,
// curvature refinement, 2:1 balance, classification and the separation criterion
// (octree::build_octree). Records "octree.*" and "timing.octree*_s".
#include "core/summary.hpp"
#include "octree/build_octree.hpp"
#include "pipeline/pipeline_options.hpp"
#include "pipeline/surface_stage.hpp"
#include "spatial/triangle_bvh.hpp"

namespace octometric::pipeline {

struct OctreeStage {
  octree::Octree octree;
  octree::OctreeReport report;
  bool separation = true;  ///< options.octree.separation, recorded with the figures
  double seconds = 0;

  void record(Summary& summary) const;
  void log() const;
};

/// The octree of the solid whose prepared surface `bvh` holds.
OctreeStage run_octree_stage(const SurfaceStage& surface, const spatial::TriangleBVH& bvh,
                             const PipelineOptions& options);

}  // namespace octometric::pipeline
