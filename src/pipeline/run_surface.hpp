#pragma once
// The surface stage of a run (DESIGN.md stages 1–2): prepare the mesh (weld, clean,
// orient, topology, features, patches), split it along patches and estimate curvature
// per patch. Records every figure in the summary under "surface.*" and "timing.*".
#include <filesystem>
#include <string>

#include "core/output_files.hpp"
#include "core/stopwatch.hpp"
#include "core/summary.hpp"
#include "curvature/vertex_curvature.hpp"
#include "metric/field.hpp"
#include "pipeline/pipeline_options.hpp"
#include "surface/prepare_surface.hpp"

namespace octometric::pipeline {

struct SurfaceStage {
  surface::PreparedSurface surface;
  surface::PatchSplit split;             ///< surface.mesh cut along patch boundaries
  curvature::VertexCurvature curvature;  ///< per split vertex
};

SurfaceStage run_surface_stage(const surface::TriangleMesh& input, const PipelineOptions& options,
                               const std::string& source, Summary& summary);

/// The start of every command: validates the options, sets the thread count, reads
/// INPUT and runs the surface stage (records timing.read_s and timing.surface_s).
SurfaceStage read_and_run_surface(const std::filesystem::path& input,
                                  const PipelineOptions& options, Summary& summary);

/// The end of every command, once its files are written into `out`: records input,
/// threads, timing.write_s (the time on `since_write`), timing.total_s and
/// memory.peak_rss_mb, writes DIR/summary.json and commits the directory.
/// A saved field and the surface it was built from: the start of the commands that read
/// a field (hex, tet).
struct FieldAndSurface {
  metric::MetricField field;
  SurfaceStage surface;
};
/// Loads `field_path` (records timing.load_field_s and "field"), then
/// read_and_run_surface(surface_path), and checks the surface lies inside the field's
/// octree root: BadInput naming both files otherwise. `stage` tags the progress line.
FieldAndSurface load_field_and_surface(const std::filesystem::path& field_path,
                                       const std::filesystem::path& surface_path,
                                       const PipelineOptions& options, Summary& summary,
                                       const std::string& stage);

void finish_command(OutputDirectory& out, Summary& summary, const std::filesystem::path& input,
                    const Stopwatch& total, const Stopwatch& since_write);

/// `octometric surface INPUT --out DIR`: reads INPUT, runs the stage, writes
/// DIR/surface.vtp and DIR/summary.json. Nothing is left in DIR if it fails.
void run_surface_command(const std::filesystem::path& input, const std::filesystem::path& out_dir,
                         const PipelineOptions& options);

}  // namespace octometric::pipeline
