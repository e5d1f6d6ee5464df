#pragma once
// The tet stage: a TetGen quality tetrahedral mesh of the prepared surface whose edge
// lengths follow the field's isotropic size (tetmesh/: the surface coarsened to the
// sizes, then TetGen's refinement sized by the field), or the field's smallest size
// everywhere (tet.uniform). Records "tet.*", "timing.tet*_s" and memory.tet_peak_rss_mb.
#include <vector>

#include "core/summary.hpp"
#include "metric/field.hpp"
#include "pipeline/pipeline_options.hpp"
#include "surface/triangle_mesh.hpp"
#include "tetmesh/coarsen_surface.hpp"
#include "tetmesh/field_sizes.hpp"
#include "tetmesh/generate_tet_mesh.hpp"
#include "tetmesh/mesh_stats.hpp"
#include "tetmesh/tet_mesh.hpp"

namespace octometric::pipeline {

struct TetStage {
  tetmesh::TetMesh mesh;
  std::vector<tetmesh::TetQuality> quality;  ///< #T
  std::vector<double> node_target;           ///< #V: the wanted edge length at each node
  tetmesh::TetStats stats;  ///< edge ratios against the wanted lengths at edge midpoints
  double uniform_size = 0;  ///< the field's smallest size over the solid
  tetmesh::FieldSizes sizes;
  tetmesh::CoarsenReport coarsen;
  Index coarse_triangles = 0;  ///< of the coarsened surface (0 unless tet.coarsen)
  tetmesh::TetgenReport tetgen;
  tetmesh::Options options;  ///< as run, recorded with the figures
  double coarsen_s = 0, stats_s = 0, seconds = 0, peak_rss_mb = 0;

  void record(Summary& summary) const;
  void log() const;
};

/// The stage on the closed, oriented `boundary` (the prepared surface) and `field`.
/// Wanted lengths: field.size_at (log-Euclidean) or, with options.tet.uniform, the
/// uniform size. Throws as tetmesh::generate_tet_mesh; ResourceLimit naming
/// --tet.max-elements when the estimate from the field already exceeds it.
TetStage run_tet_stage(const surface::TriangleMesh& boundary, const metric::MetricField& field,
                       const PipelineOptions& options);

}  // namespace octometric::pipeline
