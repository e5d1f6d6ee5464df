#pragma once
// The pipeline driver: runs the stages in order up to a named last stage and keeps each
// stage's result (doc/design.md, "The pipeline"). Every command, the model tests and the
// benchmarks go through it:
//
//   surface → [bvh] → octree → skeleton → sizing → metric → hex | tet
//
// Each stage is a function that computes (run_<stage>_stage) and a result that records
// its figures into the summary (record) and prints its progress line (log); the driver
// calls the three in turn. The consumers of a field (hex, tet) also run on a saved field
// (run_on_saved_field), with the surface stage only. Before the hex stage the driver
// finds the hexes the field predicts (the metric stage's N*, or computed on a saved
// field) and, with hex.target-elements, scales the field to the budget (HexBudget).
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "core/summary.hpp"
#include "metric/field.hpp"
#include "pipeline/hex_stage.hpp"
#include "pipeline/hexfit_stage.hpp"
#include "pipeline/metric_stage.hpp"
#include "pipeline/octree_stage.hpp"
#include "pipeline/pipeline_options.hpp"
#include "pipeline/sizing_stage.hpp"
#include "pipeline/skeleton_stage.hpp"
#include "pipeline/surface_stage.hpp"
#include "pipeline/tet_stage.hpp"
#include "spatial/triangle_bvh.hpp"

namespace octometric::pipeline {

/// The stages in pipeline order; hex and tet each consume the field.
enum class Stage { surface, octree, skeleton, sizing, metric, hex, tet };

std::string_view to_string(Stage stage);

/// What a run has computed so far: the stages that ran hold a value.
struct PipelineRun {
  std::string source;  ///< the input's name in messages (its path for a file)
  /// On the heap, so that the BVH's reference to its mesh survives moving the run.
  std::unique_ptr<SurfaceStage> surface;
  std::unique_ptr<spatial::TriangleBVH> bvh;  ///< over surface->surface.mesh, once needed
  std::optional<OctreeStage> octree;
  std::optional<SkeletonStage> skeleton;
  std::optional<SizingStage> sizing;
  std::optional<MetricStage> metric;
  std::optional<metric::MetricField> saved_field;  ///< a field loaded from a file instead
  /// The field the hex stage meshed when hex.target-elements scaled it (scale() recorded).
  std::optional<metric::MetricField> scaled_field;
  std::optional<HexStage> hex;
  std::optional<HexFitStage> hexfit;  ///< with hex.fit, after the hex stage
  std::optional<TetStage> tet;

  /// The metric stage's field, or the saved one. Precondition: one of them is there.
  const metric::MetricField& field() const;
  /// The field the hex stage meshed: scaled_field if set, else field().
  const metric::MetricField& hex_field() const;
};

/// Validates `options`, then runs the surface stage on `input` and every stage after it up
/// to `last`, recording each into `summary`.
PipelineRun run_pipeline(const surface::TriangleMesh& input, const std::string& source, Stage last,
                         const PipelineOptions& options, Summary& summary);

/// The same from a surface file: reads it first (records timing.read_s; BadInput naming
/// the file for one that cannot be read).
PipelineRun run_pipeline(const std::filesystem::path& input, Stage last,
                         const PipelineOptions& options, Summary& summary);

/// Runs the stages of `run` not yet run, up to `last`.
void continue_pipeline(PipelineRun& run, Stage last, const PipelineOptions& options,
                       Summary& summary);

/// A consumer stage (hex or tet) on a saved field: loads `field_path` (records
/// timing.load_field_s and "field"), reads and prepares `surface_path` and checks that
/// the surface lies inside the field's octree (BadInput naming both files otherwise),
/// then runs `last`.
PipelineRun run_on_saved_field(const std::filesystem::path& field_path,
                               const std::filesystem::path& surface_path, Stage last,
                               const PipelineOptions& options, Summary& summary);

}  // namespace octometric::pipeline
