#pragma once
// The metric stage of a run (DESIGN.md stages 5–7) and the `run` command, which runs
// every stage up to the metric field (and the hex stage when asked). Records "metric.*" and
// "timing.metric_s".
#include <filesystem>
#include <iosfwd>

#include "core/summary.hpp"
#include "metric/build_metric.hpp"
#include "metric/field.hpp"
#include "pipeline/pipeline_options.hpp"
#include "pipeline/run_export.hpp"
#include "pipeline/run_octree.hpp"
#include "pipeline/run_skeleton.hpp"

namespace octometric::pipeline {

struct MetricStage {
  metric::MetricField field;
  metric::MetricReport report;
};

MetricStage run_metric_stage(const SurfaceStage& surface, const OctreeStage& octree,
                             const SkeletonStage& skeleton, const PipelineOptions& options,
                             Summary& summary);

/// metric.vtu: one hexahedron per leaf with the metric as 9-component "Tensors" (for
/// ParaView's Tensor Glyph), sizes h1 ≥ h2 ≥ h3, anisotropy h1 / h3, thickness, delta,
/// skeleton flag and class.
void write_metric_vtu(const std::filesystem::path& path, const octree::Octree& octree,
                      const skeleton::Skeleton& skeleton, const metric::MetricField& field);

/// `octometric run INPUT --out DIR`: every stage up to the metric; writes DIR/field.omf,
/// DIR/metric.vtu, DIR/surface.vtp, DIR/skeleton.vtu and DIR/summary.json. With
/// options.hex.requested() (hex.grid or hex.refine set) it goes on to the hex stage
/// (pipeline/run_hex.hpp) and writes DIR/overlay.vtu, DIR/hex_interior.vtu and
/// DIR/hex_interior_before.vtu too.
/// Nothing is left in DIR if it fails.
/// With `exports`, the field is exported there too (pipeline/run_export.hpp).
void run_command(const std::filesystem::path& input, const std::filesystem::path& out_dir,
                 const PipelineOptions& options, const ExportOptions* exports = nullptr);

/// `octometric query FIELD`: for each `x y z` line of `points`, prints the six packed
/// components (xx yy zz xy yz xz) and the three sizes (h1 ≥ h2 ≥ h3) of the metric there.
/// A malformed line is BadInput naming `source` and the line number.
void query_command(const std::filesystem::path& field_path, std::istream& points,
                   const std::string& source, metric::Interpolation how, std::ostream& out);

}  // namespace octometric::pipeline
