#pragma once
// Each stage's state as files for a look in ParaView: the arrays per leaf, per hex or per
// tet that the commands write (doc/design.md lists which command writes which file).
#include <filesystem>
#include <vector>

#include "core/output_files.hpp"
#include "io/write_octree_vtu.hpp"
#include "metric/field.hpp"
#include "octree/build_octree.hpp"
#include "pipeline/hex_stage.hpp"
#include "pipeline/hexfit_stage.hpp"
#include "pipeline/surface_stage.hpp"
#include "pipeline/tet_stage.hpp"
#include "skeleton/build_skeleton.hpp"

namespace octometric::pipeline {

/// surface.vtp: the prepared surface with its patches, features and curvature.
void write_surface_vtp(const std::filesystem::path& path, const SurfaceStage& surface);

/// Per-leaf arrays of the octree for octree.vtu: class (0 exterior, 1 interior,
/// 2 boundary) and the separation_refined flag.
std::vector<io::CellField> octree_fields(const octree::Octree& octree);

/// Per-leaf arrays for octree.vtu: δ ("delta"), τ ("thickness") and "skeleton" (0 none,
/// 1 pruned, 2 kept).
std::vector<io::CellField> skeleton_fields(const skeleton::Skeleton& skeleton);

/// skeleton.vtu: the maximal cells alone, with δ, separation angle (degrees), the τ
/// estimate of each and the pruned flag.
void write_skeleton_vtu(const std::filesystem::path& path, const octree::Octree& octree,
                        const skeleton::Skeleton& skeleton);

/// metric.vtu: one hexahedron per leaf with the metric as 9-component "Tensors" (for
/// ParaView's Tensor Glyph), sizes h1 ≥ h2 ≥ h3, anisotropy h1 / h3, provenance, and the
/// octree and skeleton arrays.
void write_metric_vtu(const std::filesystem::path& path, const octree::Octree& octree,
                      const skeleton::Skeleton& skeleton, const metric::MetricField& field);

/// DIR/overlay.vtu (every hex of the relocated mesh), DIR/hex_interior.vtu (the inside
/// hexes and their vertices only) and DIR/hex_interior_before.vtu (the same before
/// relocation: stage.interior_before), all with cell data scaled_jacobian (Float64, the
/// smallest corner value), inside (Int32, 0/1) and level (Int32, refinement level).
void write_hex_outputs(OutputDirectory& out, const HexStage& stage);
/// hex_mesh.vtu (cell data scaled_jacobian, layer, core), hex_mesh.msh (Gmsh 4.1) and
/// hex_mesh.exo (Exodus II): the body-fitted mesh.
void write_hexfit_outputs(OutputDirectory& out, const HexFitStage& stage);

/// DIR/tets.vtu: the tets with cell data quality (mean ratio, 1 = regular),
/// min_dihedral_deg, max_dihedral_deg, radius_edge, and point data target_size.
void write_tet_outputs(OutputDirectory& out, const TetStage& stage);

}  // namespace octometric::pipeline
