#include "pipeline/run_metric.hpp"

#include <algorithm>
#include <cstdio>
#include <istream>
#include <optional>
#include <ostream>
#include <sstream>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/output_files.hpp"
#include "core/stopwatch.hpp"
#include "io/write_surface_vtp.hpp"
#include "pipeline/run_hex.hpp"
#include "pipeline/run_sizing.hpp"

namespace octometric::pipeline {

MetricStage run_metric_stage(const SurfaceStage& surface, const OctreeStage& octree,
                             const SkeletonStage& skeleton, const PipelineOptions& options,
                             Summary& summary) {
  Stopwatch watch;
  const metric::SurfaceGeometry geometry{*octree.bvh, surface.split.mesh, surface.curvature};
  metric::MetricReport report;
  const auto sources = run_sizing_stage(surface, octree, skeleton, options, summary);
  std::vector<metric::Provenance> provenance;
  auto metrics =
      metric::build_metric(octree.octree, geometry, skeleton.skeleton.thickness, options.metric,
                           report, &skeleton.skeleton.graph, sources, &provenance);
  double h_min = 1e300, h_max = 0, max_anisotropy = 1;
  Index not_spd = 0;
  for (size_t i = 0; i < metrics.size(); ++i) {
    if (!metrics[i].is_spd()) {
      ++not_spd;
      continue;
    }
    if (octree.octree.cell_class[i] == octree::CellClass::exterior) continue;
    const Vec3 h = metrics[i].sizes();
    h_min = std::min(h_min, h[2]);
    h_max = std::max(h_max, h[0]);
    max_anisotropy = std::max(max_anisotropy, h[0] / h[2]);
  }
  MetricStage stage{metric::MetricField(octree.octree.frame, octree.octree.tree, std::move(metrics),
                                        report.h_inf, std::move(provenance)),
                    report};
  for (int k = 0; k < metric::kProvenanceCount; ++k)
    summary.set("metric.provenance." + std::string(metric::to_string(metric::Provenance(k))),
                report.provenance[size_t(k)]);
  summary.set("metric.lowered_by_sources", report.lowered_by_sources);
  summary.set("metric.diffusion", metric::to_string(options.metric.diffusion));
  summary.set("metric.gradation", options.metric.gradation);
  summary.set("metric.cells_across", options.metric.cells_across);
  summary.set("metric.h_min", h_min);
  summary.set("metric.h_max", h_max);
  summary.set("metric.h_inf", report.h_inf);
  summary.set("metric.max_anisotropy", max_anisotropy);
  summary.set("metric.spd_violations", report.spd_violations + not_spd);
  summary.set("metric.graded", report.graded);
  summary.set("metric.solver_iterations", report.solve.iterations);
  summary.set("metric.solver_residual", report.solve.residual);
  summary.set("timing.metric_boundary_s", report.boundary_s);
  summary.set("timing.metric_diffusion_s", report.diffusion_s);
  summary.set("timing.metric_gradation_s", report.gradation_s);
  summary.set("timing.metric_s", watch.seconds());
  log_line("metric", "sizes " + std::to_string(h_min) + " .. " + std::to_string(h_max) +
                         " in the solid, anisotropy up to " + std::to_string(max_anisotropy) +
                         ", " + std::to_string(report.spd_violations + not_spd) +
                         " SPD violations (" + metric::to_string(options.metric.diffusion) + ")");
  return stage;
}

void write_metric_vtu(const std::filesystem::path& path, const octree::Octree& octree,
                      const skeleton::Skeleton& skeleton, const metric::MetricField& field) {
  const auto& metrics = field.metrics();
  const size_t n = metrics.size();
  io::CellField tensors{"metric", 9, std::vector<double>(9 * n), false};
  io::CellField h1{"h1", 1, std::vector<double>(n), false},
      h2{"h2", 1, std::vector<double>(n), false}, h3{"h3", 1, std::vector<double>(n), false},
      aniso{"anisotropy", 1, std::vector<double>(n), false},
      source{"provenance", 1, std::vector<double>(n), true};
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(n); ++i) {
    metrics[size_t(i)].to_tensor9(&tensors.values[9 * size_t(i)]);
    const Vec3 h = metrics[size_t(i)].sizes();
    h1.values[size_t(i)] = h[0];
    h2.values[size_t(i)] = h[1];
    h3.values[size_t(i)] = h[2];
    aniso.values[size_t(i)] = h[0] / h[2];
    source.values[size_t(i)] = double(field.provenance()[size_t(i)]);
  }
  auto fields = octree_fields(octree);
  for (auto& f : skeleton_fields(skeleton)) fields.push_back(std::move(f));
  for (auto* f : {&tensors, &h1, &h2, &h3, &aniso, &source}) fields.push_back(std::move(*f));
  io::write_octree_vtu(path, octree.frame, octree.tree, fields);
}

namespace {

// The files export_field writes for `o` (pipeline/run_export.hpp).
std::vector<std::string> export_file_names(const ExportOptions& o) {
  std::vector<std::string> names;
  if (o.gmsh_pos) names.push_back(o.name + ".pos");
  if (o.gmsh_msh) names.push_back(o.name + ".msh");
  if (o.mmg)
    for (const char* e : {".mesh", ".sol"}) names.push_back(o.name + e);
  if (o.tetgen)
    for (const char* e : {".b.node", ".b.ele", ".b.mtr"}) names.push_back(o.name + e);
  return names;
}

}  // namespace

void run_command(const std::filesystem::path& input, const std::filesystem::path& out_dir,
                 const PipelineOptions& options, const ExportOptions* exports) {
  Summary summary;
  Stopwatch total;
  const SurfaceStage surface = read_and_run_surface(input, options, summary);
  const OctreeStage octree = run_octree_stage(surface, options, summary);
  const SkeletonStage skel = run_skeleton_stage(octree, options, summary);
  const MetricStage metric = run_metric_stage(surface, octree, skel, options, summary);
  std::optional<HexStage> hex;
  if (options.hex.requested())
    hex = run_hex_stage(metric.field, *octree.bvh, bounding_box(surface.surface.mesh.V), options,
                        summary);
  OutputDirectory out(out_dir);
  out.create();
  Stopwatch watch;
  metric.field.save(out.file("field.omf"));
  write_metric_vtu(out.file("metric.vtu"), octree.octree, skel.skeleton, metric.field);
  io::write_surface_vtp(out.file("surface.vtp"), surface.surface, surface.split, surface.curvature);
  write_skeleton_vtu(out.file("skeleton.vtu"), octree.octree, skel.skeleton);
  if (hex) write_hex_outputs(out, *hex);
  if (exports) {
    // Registered first, so a failure later removes them with the rest.
    for (const auto& name : export_file_names(*exports)) out.file(name);
    export_field(metric.field, out.path(), *exports, summary);
  }
  finish_command(out, summary, input, total, watch);
}

void query_command(const std::filesystem::path& field_path, std::istream& points,
                   const std::string& source, metric::Interpolation how, std::ostream& out) {
  const metric::MetricField field = metric::MetricField::load(field_path);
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
