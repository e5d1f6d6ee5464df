#pragma once
// The surface stage (doc/design.md §1–§2): prepare the mesh (weld, clean, orient,
// topology, features, patches), split it along its patches and estimate the curvature
// per patch. Records "surface.*", "curvature.*", timing.prepare_s and timing.curvature_s.
#include <string>

#include "core/summary.hpp"
#include "curvature/vertex_curvature.hpp"
#include "pipeline/pipeline_options.hpp"
#include "surface/prepare_surface.hpp"

namespace octometric::pipeline {

struct SurfaceStage {
  surface::PreparedSurface surface;
  surface::PatchSplit split;             ///< surface.mesh cut along patch boundaries
  curvature::VertexCurvature curvature;  ///< per split vertex
  double prepare_s = 0, curvature_s = 0;

  /// The stage's figures under "surface.*", "curvature.*" and "timing.*".
  void record(Summary& summary) const;
  /// The stage's progress lines (and the warning for a surface that is not closed).
  void log() const;
};

/// Prepares `input` (`source` names it in errors) and estimates its curvature.
SurfaceStage run_surface_stage(const surface::TriangleMesh& input, const PipelineOptions& options,
                               const std::string& source);

}  // namespace octometric::pipeline
