#pragma once
// Runs the surface, octree and skeleton stages on a generated shape, for the skeleton
// tests.
#include <memory>

#include "core/log.hpp"
#include "pipeline/driver.hpp"

namespace octometric::testing {

struct SkeletonRun {
  pipeline::SurfaceStage surface;
  pipeline::OctreeStage octree;
  pipeline::SkeletonStage skeleton;
  std::unique_ptr<spatial::TriangleBVH> bvh;
  Summary summary;

  const octree::Octree& tree() const { return octree.octree; }
  const skeleton::Skeleton& skel() const { return skeleton.skeleton; }
};

inline std::unique_ptr<SkeletonRun> run_skeleton(const surface::TriangleMesh& mesh,
                                                 const pipeline::PipelineOptions& options) {
  set_log_quiet(true);
  auto r = std::make_unique<SkeletonRun>();
  auto run = pipeline::run_pipeline(mesh, "test", pipeline::Stage::skeleton, options, r->summary);
  r->surface = std::move(*run.surface);
  r->octree = std::move(*run.octree);
  r->skeleton = std::move(*run.skeleton);
  r->bvh = std::make_unique<spatial::TriangleBVH>(r->surface.surface.mesh);  // over the moved mesh
  return r;
}

}  // namespace octometric::testing
