#pragma once
// The TetGen stage and the `tet` command: a quality tetrahedral mesh of the prepared
// surface whose edge lengths follow the field's isotropic size (tetmesh/: the surface
// coarsened to the sizes, then TetGen's refinement sized by the field), or the field's
// smallest size everywhere (tet.uniform). Records "tet.*", "timing.tet*_s" and
// memory.tet_peak_rss_mb.
#include <filesystem>
#include <vector>

#include "core/output_files.hpp"
#include "core/summary.hpp"
#include "metric/field.hpp"
#include "pipeline/pipeline_options.hpp"
#include "surface/triangle_mesh.hpp"
#include "tetmesh/mesh_stats.hpp"
#include "tetmesh/tet_mesh.hpp"

namespace octometric::pipeline {

struct TetStage {
  tetmesh::TetMesh mesh;
  std::vector<tetmesh::TetQuality> quality;  ///< #T
  std::vector<double> node_target;           ///< #V: the wanted edge length at each node
  tetmesh::TetStats stats;  ///< edge ratios against the wanted lengths at edge midpoints
  double uniform_size = 0;  ///< the field's smallest size over the solid
};

/// The stage on the closed, oriented `boundary` (the prepared surface) and `field`.
/// Wanted lengths: field.size_at (log-Euclidean) or, with options.tet.uniform, the
/// uniform size. Throws as tetmesh::generate_tet_mesh; ResourceLimit naming
/// --tet.max-elements when the estimate from the field already exceeds it.
TetStage run_tet_stage(const surface::TriangleMesh& boundary, const metric::MetricField& field,
                       const PipelineOptions& options, Summary& summary);

/// DIR/tets.vtu: the tets with cell data quality (mean ratio, 1 = regular),
/// min_dihedral_deg, max_dihedral_deg, radius_edge, and point data target_size.
void write_tet_outputs(OutputDirectory& out, const TetStage& stage);

/// `octometric tet INPUT --field FIELD --out DIR`: reads and prepares INPUT as `run` does,
/// loads FIELD (field.omf), runs the stage; writes DIR/tets.vtu and DIR/summary.json.
/// BadInput naming the file for an unreadable field or surface, or a surface outside the
/// field's octree. Nothing is left in DIR if it fails.
void tet_command(const std::filesystem::path& input, const std::filesystem::path& field_path,
                 const std::filesystem::path& out_dir, const PipelineOptions& options);

}  // namespace octometric::pipeline
