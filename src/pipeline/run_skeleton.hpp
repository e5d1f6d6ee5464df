#pragma once
// The skeleton stage of a run (DESIGN.md stages 4–5): chessboard distance transform,
// maximal cells, separation-angle pruning, thickness. Records "skeleton.*",
// "thickness.*", "timing.distance_s", "timing.skeleton_s" and "timing.thickness_s".
#include <filesystem>

#include "core/summary.hpp"
#include "io/write_octree_vtu.hpp"
#include "pipeline/pipeline_options.hpp"
#include "pipeline/run_octree.hpp"
#include "skeleton/build_skeleton.hpp"

namespace octometric::pipeline {

struct SkeletonStage {
  skeleton::Skeleton skeleton;
  skeleton::SkeletonReport report;
};

SkeletonStage run_skeleton_stage(const OctreeStage& octree, const PipelineOptions& options,
                                 Summary& summary);

/// Per-leaf arrays for octree.vtu: δ ("delta"), τ ("thickness") and "skeleton" (0 none,
/// 1 pruned, 2 kept).
std::vector<io::CellField> skeleton_fields(const skeleton::Skeleton& skeleton);

/// Writes the maximal cells alone, with δ, separation angle (degrees), the τ estimate
/// of each and the pruned flag.
void write_skeleton_vtu(const std::filesystem::path& path, const octree::Octree& octree,
                        const skeleton::Skeleton& skeleton);

/// `octometric skeleton INPUT --out DIR`: surface, octree and skeleton stages; writes
/// DIR/surface.vtp, DIR/octree.vtu (with δ, τ and skeleton flags), DIR/skeleton.vtu and
/// DIR/summary.json. Nothing is left in DIR if it fails.
void run_skeleton_command(const std::filesystem::path& input, const std::filesystem::path& out_dir,
                          const PipelineOptions& options);

}  // namespace octometric::pipeline
