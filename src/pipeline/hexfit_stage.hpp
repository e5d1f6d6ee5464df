#pragma once
// The body-fitted hex mesh (hex.fit; hexmesh/body_fit.hpp, doc/hexmesh.md "Body-fitted
// mesh") after the overlay hex stage, and how well it fits: quality, the two-sided
// Hausdorff distance to the input surface, the volume error, the feature curves captured
// and the metric edge lengths. Records "hexfit.*", "timing.hexfit*_s" and
// memory.hexfit_peak_rss_mb.
#include <array>

#include "core/summary.hpp"
#include "hexmesh/body_fit.hpp"
#include "hexmesh/fit_measures.hpp"
#include "hexmesh/mesh_stats.hpp"
#include "pipeline/hex_stage.hpp"
#include "pipeline/pipeline_options.hpp"
#include "surface/prepare_surface.hpp"

namespace octometric::pipeline {

struct HexFitStage {
  hexmesh::BodyFit fit;
  hexmesh::MeshStats stats;       ///< quality and metric lengths over all its hexes
  std::array<double, 3> below{};  ///< shares of hexes with scaled Jacobian < 0.2, 0.3, 0.5
  hexmesh::HausdorffReport hausdorff;
  double diagonal = 0;  ///< of the surface's bounding box
  double volume = 0, surface_volume = 0;
  double measure_s = 0, seconds = 0;
  double peak_rss_mb = 0;

  /// A length of the surface's bounding-box diagonal (0 for an empty box).
  double relative(double length) const { return diagonal > 0 ? length / diagonal : 0.0; }
  double volume_error() const {
    return surface_volume != 0 ? (volume - surface_volume) / surface_volume : 0.0;
  }
  void record(Summary& summary) const;
  void log() const;
};

/// The stage on the hex stage's relocated mesh and inside hexes, the field it meshed,
/// the prepared surface and its BVH.
HexFitStage run_hexfit_stage(const metric::MetricField& field, const HexStage& hex,
                             const surface::PreparedSurface& surface,
                             const spatial::TriangleBVH& bvh, const PipelineOptions& options);

}  // namespace octometric::pipeline
