#pragma once
// Runs the surface, octree and skeleton stages on a generated shape, for the skeleton
// tests.
#include <memory>

#include "core/log.hpp"
#include "pipeline/run_octree.hpp"
#include "pipeline/run_skeleton.hpp"
#include "pipeline/run_surface.hpp"

namespace octometric::testing {

struct SkeletonRun {
  pipeline::SurfaceStage surface;
  pipeline::OctreeStage octree;
  pipeline::SkeletonStage skeleton;
  Summary summary;

  const octree::Octree& tree() const { return octree.octree; }
  const skeleton::Skeleton& skel() const { return skeleton.skeleton; }
};

inline std::unique_ptr<SkeletonRun> run_skeleton(const surface::TriangleMesh& mesh,
                                                 const pipeline::PipelineOptions& options) {
  set_log_quiet(true);
  auto r = std::make_unique<SkeletonRun>();
  r->surface = pipeline::run_surface_stage(mesh, options, "test", r->summary);
  r->octree = pipeline::run_octree_stage(r->surface, options, r->summary);
  r->skeleton = pipeline::run_skeleton_stage(r->octree, options, r->summary);
  return r;
}

}  // namespace octometric::testing
