#pragma once
// The octree stage of a run (DESIGN.md stage 3): BVH over the prepared surface, target
// sizes from the patch curvature, curvature refinement, classification, separation
// criterion. Records "octree.*" and "timing.octree_s" in the summary.
#include <filesystem>
#include <memory>

#include "core/summary.hpp"
#include "io/write_octree_vtu.hpp"
#include "octree/build_octree.hpp"
#include "pipeline/pipeline_options.hpp"
#include "pipeline/run_surface.hpp"
#include "spatial/triangle_bvh.hpp"

namespace octometric::pipeline {

struct OctreeStage {
  std::unique_ptr<spatial::TriangleBVH> bvh;  ///< over surface.mesh (kept by the stage)
  octree::Octree octree;
  octree::OctreeReport report;
};

OctreeStage run_octree_stage(const SurfaceStage& surface, const PipelineOptions& options,
                             Summary& summary);

/// Per-leaf arrays of the octree for octree.vtu: class (0 exterior, 1 interior,
/// 2 boundary) and the separation_refined flag.
std::vector<io::CellField> octree_fields(const octree::Octree& octree);

/// `octometric octree INPUT --out DIR`: surface and octree stages; writes DIR/surface.vtp,
/// DIR/octree.vtu and DIR/summary.json. Nothing is left in DIR if it fails.
void run_octree_command(const std::filesystem::path& input, const std::filesystem::path& out_dir,
                        const PipelineOptions& options);

}  // namespace octometric::pipeline
