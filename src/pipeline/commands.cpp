#include "pipeline/commands.hpp"

#include <omp.h>

#include <cstdio>
#include <istream>
#include <ostream>
#include <sstream>
#include <vector>

#include "core/error.hpp"
#include "core/memory.hpp"
#include "core/output_files.hpp"
#include "core/stopwatch.hpp"
#include "pipeline/driver.hpp"
#include "pipeline/stage_outputs.hpp"

namespace octometric::pipeline {
namespace {

// The end of every command, once its files are written into `out`: records input,
// threads, timing.write_s (the time on `since_write`), timing.total_s and
// memory.peak_rss_mb, writes DIR/summary.json and keeps the folder.
void finish_command(OutputDirectory& out, Summary& summary, const std::filesystem::path& input,
                    const Stopwatch& total, const Stopwatch& since_write) {
  summary.set("input", input.string());
  summary.set("threads", omp_get_max_threads());
  summary.set("timing.write_s", since_write.seconds());
  summary.set("timing.total_s", total.seconds());
  summary.set("memory.peak_rss_mb", peak_rss_mb());
  summary.write(out.file("summary.json"));
  out.commit();
}

// octree.vtu: the octree's arrays, and the skeleton's when it ran.
void write_octree_vtu(OutputDirectory& out, const PipelineRun& run) {
  const auto& octree = run.octree->octree;
  auto fields = octree_fields(octree);
  if (run.skeleton)
    for (auto& f : skeleton_fields(run.skeleton->skeleton)) fields.push_back(std::move(f));
  io::write_octree_vtu(out.file("octree.vtu"), octree.frame, octree.tree, fields);
}

// The end of every command once its stages ran: `write(out)` the files into the folder
// (timed as timing.write_s), then finish_command.
template <typename Write>
void write_and_finish(const std::filesystem::path& out_dir, Summary& summary,
                      const std::filesystem::path& input, const Stopwatch& total, Write&& write) {
  OutputDirectory out(out_dir);
  out.create();
  const Stopwatch watch;
  write(out);
  finish_command(out, summary, input, total, watch);
}

// The one shape of the commands that start from a surface file: run the pipeline up
// to `last`, then `write` the files into the folder and finish.
template <typename Write>
void surface_file_command(const std::filesystem::path& input, const std::filesystem::path& out_dir,
                          Stage last, const PipelineOptions& options, Write&& write) {
  Summary summary;
  const Stopwatch total;
  const PipelineRun run = run_pipeline(input, last, options, summary);
  write_and_finish(out_dir, summary, input, total,
                   [&](OutputDirectory& out) { write(out, run, summary); });
}

std::vector<Vec3> read_points(std::istream& points, const std::string& source) {
  std::vector<Vec3> p;
  std::string line;
  for (size_t number = 1; std::getline(points, line); ++number) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream s(line);
    double x, y, z;
    std::string rest;
    if (!(s >> x >> y >> z) || (s >> rest))
      throw BadInput(source + ":" + std::to_string(number) +
                     ": expected three numbers `x y z`, got '" + line.substr(0, 60) + "'");
    p.emplace_back(x, y, z);
  }
  return p;
}

}  // namespace

void surface_command(const std::filesystem::path& input, const std::filesystem::path& out_dir,
                     const PipelineOptions& options) {
  surface_file_command(input, out_dir, Stage::surface, options,
                       [](OutputDirectory& out, const PipelineRun& run, Summary&) {
                         write_surface_vtp(out.file("surface.vtp"), *run.surface);
                       });
}

void octree_command(const std::filesystem::path& input, const std::filesystem::path& out_dir,
                    const PipelineOptions& options) {
  surface_file_command(input, out_dir, Stage::octree, options,
                       [](OutputDirectory& out, const PipelineRun& run, Summary&) {
                         write_surface_vtp(out.file("surface.vtp"), *run.surface);
                         write_octree_vtu(out, run);
                       });
}

void skeleton_command(const std::filesystem::path& input, const std::filesystem::path& out_dir,
                      const PipelineOptions& options) {
  surface_file_command(input, out_dir, Stage::skeleton, options,
                       [](OutputDirectory& out, const PipelineRun& run, Summary&) {
                         write_surface_vtp(out.file("surface.vtp"), *run.surface);
                         write_octree_vtu(out, run);
                         write_skeleton_vtu(out.file("skeleton.vtu"), run.octree->octree,
                                            run.skeleton->skeleton);
                       });
}

void run_command(const std::filesystem::path& input, const std::filesystem::path& out_dir,
                 const PipelineOptions& options, const ExportOptions* exports) {
  const Stage last = options.hex.requested() ? Stage::hex : Stage::metric;
  surface_file_command(input, out_dir, last, options,
                       [exports](OutputDirectory& out, const PipelineRun& run, Summary& summary) {
                         const auto& octree = run.octree->octree;
                         const auto& skeleton = run.skeleton->skeleton;
                         // The field the hex stage meshed (scaled for hex.target-elements,
                         // its scale recorded in the file).
                         const auto& field = run.hex_field();
                         field.save(out.file("field.omf"));
                         write_metric_vtu(out.file("metric.vtu"), octree, skeleton, field);
                         write_surface_vtp(out.file("surface.vtp"), *run.surface);
                         write_skeleton_vtu(out.file("skeleton.vtu"), octree, skeleton);
                         if (run.hex) write_hex_outputs(out, *run.hex);
                         if (run.hexfit) write_hexfit_outputs(out, *run.hexfit);
                         if (exports) export_into(field, out, *exports, summary);
                       });
}

void hex_command(const std::filesystem::path& field_path, const std::filesystem::path& surface_path,
                 const std::filesystem::path& out_dir, const PipelineOptions& options) {
  Summary summary;
  const Stopwatch total;
  const PipelineRun run =
      run_on_saved_field(field_path, surface_path, Stage::hex, options, summary);
  write_and_finish(out_dir, summary, surface_path, total, [&](OutputDirectory& out) {
    write_hex_outputs(out, *run.hex);
    if (run.hexfit) write_hexfit_outputs(out, *run.hexfit);
  });
}

void tet_command(const std::filesystem::path& input, const std::filesystem::path& field_path,
                 const std::filesystem::path& out_dir, const PipelineOptions& options) {
  Summary summary;
  const Stopwatch total;
  const PipelineRun run = run_on_saved_field(field_path, input, Stage::tet, options, summary);
  write_and_finish(out_dir, summary, input, total,
                   [&](OutputDirectory& out) { write_tet_outputs(out, *run.tet); });
}

void export_command(const std::filesystem::path& field_path, const std::filesystem::path& out_dir,
                    const ExportOptions& options) {
  options.validate();
  Summary summary;
  const Stopwatch total;
  const metric::MetricField field = metric::MetricField::load(field_path);
  write_and_finish(out_dir, summary, field_path, total,
                   [&](OutputDirectory& out) { export_into(field, out, options, summary); });
}

void query_command(const std::filesystem::path& field_path, std::istream& points,
                   const std::string& source, metric::Interpolation how, std::ostream& out) {
  const metric::MetricField field = metric::MetricField::load(field_path);
  const std::vector<Vec3> p = read_points(points, source);
  std::vector<metric::Metric> m(p.size());
  field.metrics_at(p, m, how);
  char buf[400];
  out << "# x y z m_xx m_yy m_zz m_xy m_yz m_xz h1 h2 h3 provenance\n";
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec3 h = m[i].sizes();
    std::snprintf(buf, sizeof buf,
                  "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %s\n",
                  p[i].x(), p[i].y(), p[i].z(), m[i].m[0], m[i].m[1], m[i].m[2], m[i].m[3],
                  m[i].m[4], m[i].m[5], h[0], h[1], h[2],
                  std::string(metric::to_string(field.provenance_at(p[i]))).c_str());
    out << buf;
  }
}

}  // namespace octometric::pipeline
