#pragma once
// The commands of the octometric tool, each one call: run the pipeline up to the
// command's last stage (pipeline/driver.hpp), write its files into DIR and DIR/summary.json.
// Nothing is left in DIR when a command fails. The files each writes are listed in
// doc/design.md ("Commands and their files").
#include <filesystem>
#include <iosfwd>
#include <string>

#include "metric/field.hpp"
#include "pipeline/export_field.hpp"
#include "pipeline/pipeline_options.hpp"

namespace octometric::pipeline {

/// `octometric surface INPUT --out DIR`: surface.vtp.
void surface_command(const std::filesystem::path& input, const std::filesystem::path& out_dir,
                     const PipelineOptions& options);

/// `octometric octree INPUT --out DIR`: surface.vtp, octree.vtu.
void octree_command(const std::filesystem::path& input, const std::filesystem::path& out_dir,
                    const PipelineOptions& options);

/// `octometric skeleton INPUT --out DIR`: surface.vtp, octree.vtu (with δ, τ and the
/// skeleton flags), skeleton.vtu.
void skeleton_command(const std::filesystem::path& input, const std::filesystem::path& out_dir,
                      const PipelineOptions& options);

/// `octometric run INPUT --out DIR`: every stage up to the metric field; field.omf,
/// metric.vtu, surface.vtp, skeleton.vtu. With options.hex.requested() it goes on to the
/// hex stage (overlay.vtu, hex_interior.vtu, hex_interior_before.vtu); with `exports`,
/// the field is exported into DIR too (pipeline/export_field.hpp).
void run_command(const std::filesystem::path& input, const std::filesystem::path& out_dir,
                 const PipelineOptions& options, const ExportOptions* exports = nullptr);

/// `octometric hex FIELD --surface INPUT --out DIR`: the hex stage on a saved field;
/// overlay.vtu, hex_interior.vtu, hex_interior_before.vtu.
void hex_command(const std::filesystem::path& field_path, const std::filesystem::path& surface_path,
                 const std::filesystem::path& out_dir, const PipelineOptions& options);

/// `octometric tet INPUT --field FIELD --out DIR`: the tet stage on a saved field; tets.vtu.
void tet_command(const std::filesystem::path& input, const std::filesystem::path& field_path,
                 const std::filesystem::path& out_dir, const PipelineOptions& options);

/// `octometric export FIELD --out DIR`: the chosen export formats of a saved field.
void export_command(const std::filesystem::path& field_path, const std::filesystem::path& out_dir,
                    const ExportOptions& options);

/// `octometric query FIELD`: for each `x y z` line of `points`, prints the six packed
/// components (xx yy zz xy yz xz), the three sizes (h1 ≥ h2 ≥ h3) of the metric there and
/// the provenance. A malformed line is BadInput naming `source` and the line number.
void query_command(const std::filesystem::path& field_path, std::istream& points,
                   const std::string& source, metric::Interpolation how, std::ostream& out);

}  // namespace octometric::pipeline
