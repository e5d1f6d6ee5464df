#include "pipeline/run_surface.hpp"

#include <omp.h>

#include <algorithm>
#include <vector>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/memory.hpp"
#include "core/output_files.hpp"
#include "core/stopwatch.hpp"
#include "curvature/estimate_curvatures.hpp"
#include "io/read_surface.hpp"
#include "io/write_surface_vtp.hpp"

namespace octometric::pipeline {
namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const size_t k = std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
  return v[k];
}

}  // namespace

SurfaceStage run_surface_stage(const surface::TriangleMesh& input, const PipelineOptions& options,
                               const std::string& source, Summary& summary) {
  Stopwatch watch;
  SurfaceStage stage;
  stage.surface = surface::prepare_surface(input, options.surface, source);
  const auto& s = stage.surface;
  const auto& topo = s.topology;
  log_line("surface", std::to_string(s.mesh.num_triangles()) + " triangles, " +
                          std::to_string(topo.components) + " components, " +
                          std::to_string(s.patches.count) + " patches");
  if (topo.open_edges > 0 || topo.nonmanifold_edges > 0)
    log_line("surface", "warning: " + std::to_string(topo.open_edges) + " open and " +
                            std::to_string(topo.nonmanifold_edges) +
                            " non-manifold edges (the surface is not closed)");
  const double prepare_s = watch.seconds();

  Stopwatch curvature_watch;
  stage.split = surface::split_patches(s.mesh, s.patches);
  stage.curvature = curvature::estimate_curvatures(stage.split.mesh, options.curvature);
  const double curvature_s = curvature_watch.seconds();

  summary.set("surface.input_vertices", s.input_vertices);
  summary.set("surface.input_triangles", s.input_triangles);
  summary.set("surface.vertices", s.mesh.num_vertices());
  summary.set("surface.triangles", s.mesh.num_triangles());
  summary.set("surface.merged_vertices", s.merged_vertices);
  summary.set("surface.removed_degenerate", s.removed_degenerate);
  summary.set("surface.removed_duplicate", s.removed_duplicate);
  summary.set("surface.flipped_triangles", s.flipped_triangles);
  summary.set("surface.components", topo.components);
  summary.set("surface.open_edges", topo.open_edges);
  summary.set("surface.nonmanifold_edges", topo.nonmanifold_edges);
  summary.set("surface.nonmanifold_vertices", topo.nonmanifold_vertices);
  summary.set("surface.inconsistent_edges", topo.inconsistent_edges);
  summary.set("surface.unreferenced_vertices", s.unreferenced_vertices);
  summary.set("surface.as_read.components", s.as_read.components);
  summary.set("surface.as_read.open_edges", s.as_read.open_edges);
  summary.set("surface.as_read.nonmanifold_edges", s.as_read.nonmanifold_edges);
  summary.set("surface.as_read.inconsistent_edges", s.as_read.inconsistent_edges);
  Index closed = 0;
  std::vector<int> genus;
  for (const auto& c : topo.component) {
    if (c.closed) ++closed;
    genus.push_back(c.genus);
  }
  summary.set("surface.closed_components", closed);
  summary.set("surface.genus", genus);
  summary.set("surface.patches", s.patches.count);
  summary.set("surface.feature_edges", Index(s.features.edges.rows()));
  summary.set("surface.feature_curves", surface::count_feature_curves(s.mesh, s.features));
  const Box3 box = bounding_box(s.mesh.V);
  summary.set("surface.bbox_min", std::vector<double>{box.min.x(), box.min.y(), box.min.z()});
  summary.set("surface.bbox_max", std::vector<double>{box.max.x(), box.max.y(), box.max.z()});

  std::vector<double> k1(stage.curvature.k1.data(),
                         stage.curvature.k1.data() + stage.curvature.k1.size());
  for (auto& k : k1) k = std::abs(k);
  summary.set("curvature.abs_k1_median", quantile(k1, 0.5));
  summary.set("curvature.abs_k1_p95", quantile(k1, 0.95));
  summary.set("curvature.abs_k1_max", k1.empty() ? 0.0 : *std::max_element(k1.begin(), k1.end()));
  summary.set("timing.prepare_s", prepare_s);
  summary.set("timing.curvature_s", curvature_s);
  log_line("curvature", "estimated on " + std::to_string(stage.split.mesh.num_vertices()) +
                            " patch vertices in " + std::to_string(curvature_s) + " s");
  return stage;
}

SurfaceStage read_and_run_surface(const std::filesystem::path& input,
                                  const PipelineOptions& options, Summary& summary) {
  options.validate();
  if (options.threads > 0) omp_set_num_threads(options.threads);
  Stopwatch watch;
  const surface::TriangleMesh mesh = io::read_surface(input);
  const double read_s = watch.seconds();
  summary.set("timing.read_s", read_s);
  log_line("read", input.string() + ": " + std::to_string(mesh.num_triangles()) + " triangles in " +
                       std::to_string(read_s) + " s");
  watch.restart();
  SurfaceStage stage = run_surface_stage(mesh, options, input.string(), summary);
  summary.set("timing.surface_s", watch.seconds());
  return stage;
}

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

void run_surface_command(const std::filesystem::path& input, const std::filesystem::path& out_dir,
                         const PipelineOptions& options) {
  Summary summary;
  Stopwatch total;
  const SurfaceStage stage = read_and_run_surface(input, options, summary);
  OutputDirectory out(out_dir);
  out.create();
  Stopwatch watch;
  io::write_surface_vtp(out.file("surface.vtp"), stage.surface, stage.split, stage.curvature);
  finish_command(out, summary, input, total, watch);
}

FieldAndSurface load_field_and_surface(const std::filesystem::path& field_path,
                                       const std::filesystem::path& surface_path,
                                       const PipelineOptions& options, Summary& summary,
                                       const std::string& stage) {
  Stopwatch watch;
  metric::MetricField field = metric::MetricField::load(field_path);
  summary.set("timing.load_field_s", watch.seconds());
  summary.set("field", field_path.string());
  log_line(stage, field_path.string() + ": " + std::to_string(field.tree().size()) + " leaves");
  SurfaceStage surface = read_and_run_surface(surface_path, options, summary);
  // The solid must be the one the field was built on: at least inside its octree's root.
  const Box3 solid = bounding_box(surface.surface.mesh.V);
  const octree::Frame& frame = field.frame();
  const Vec3 root_max = frame.origin + Vec3::Constant(frame.root_size);
  if (solid.empty() || (solid.min.array() < frame.origin.array()).any() ||
      (solid.max.array() > root_max.array()).any())
    throw BadInput(surface_path.string() +
                   ": the surface's bounding box is not inside the octree of " +
                   field_path.string() + ": not the surface the field was built from");
  return {std::move(field), std::move(surface)};
}

}  // namespace octometric::pipeline
