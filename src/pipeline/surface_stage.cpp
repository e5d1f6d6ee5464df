#include "pipeline/surface_stage.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/log.hpp"
#include "core/stopwatch.hpp"
#include "curvature/estimate_curvatures.hpp"

namespace octometric::pipeline {
namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const size_t k = std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
  return v[k];
}

void record_topology(Summary& summary, const surface::PreparedSurface& s) {
  const auto& topo = s.topology;
  summary.set("surface.components", topo.components);
  summary.set("surface.open_edges", topo.open_edges);
  summary.set("surface.nonmanifold_edges", topo.nonmanifold_edges);
  summary.set("surface.nonmanifold_vertices", topo.nonmanifold_vertices);
  summary.set("surface.inconsistent_edges", topo.inconsistent_edges);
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
}

void record_curvature(Summary& summary, const curvature::VertexCurvature& curvature) {
  std::vector<double> k1(curvature.k1.data(), curvature.k1.data() + curvature.k1.size());
  for (auto& k : k1) k = std::abs(k);
  summary.set("curvature.abs_k1_median", quantile(k1, 0.5));
  summary.set("curvature.abs_k1_p95", quantile(k1, 0.95));
  summary.set("curvature.abs_k1_max", k1.empty() ? 0.0 : *std::max_element(k1.begin(), k1.end()));
}

}  // namespace

SurfaceStage run_surface_stage(const surface::TriangleMesh& input, const PipelineOptions& options,
                               const std::string& source) {
  Stopwatch watch;
  SurfaceStage stage;
  stage.surface = surface::prepare_surface(input, options.surface, source);
  stage.prepare_s = watch.seconds();
  watch.restart();
  stage.split = surface::split_patches(stage.surface.mesh, stage.surface.patches);
  stage.curvature = curvature::estimate_curvatures(stage.split.mesh, options.curvature);
  stage.curvature_s = watch.seconds();
  return stage;
}

void SurfaceStage::record(Summary& summary) const {
  const auto& s = surface;
  summary.set("surface.input_vertices", s.input_vertices);
  summary.set("surface.input_triangles", s.input_triangles);
  summary.set("surface.vertices", s.mesh.num_vertices());
  summary.set("surface.triangles", s.mesh.num_triangles());
  summary.set("surface.merged_vertices", s.merged_vertices);
  summary.set("surface.removed_degenerate", s.removed_degenerate);
  summary.set("surface.removed_duplicate", s.removed_duplicate);
  summary.set("surface.flipped_triangles", s.flipped_triangles);
  summary.set("surface.unreferenced_vertices", s.unreferenced_vertices);
  record_topology(summary, s);
  summary.set("surface.patches", s.patches.count);
  summary.set("surface.feature_edges", Index(s.features.edges.rows()));
  summary.set("surface.feature_curves", surface::count_feature_curves(s.mesh, s.features));
  const Box3 box = bounding_box(s.mesh.V);
  summary.set("surface.bbox_min", std::vector<double>{box.min.x(), box.min.y(), box.min.z()});
  summary.set("surface.bbox_max", std::vector<double>{box.max.x(), box.max.y(), box.max.z()});
  record_curvature(summary, curvature);
  summary.set("timing.prepare_s", prepare_s);
  summary.set("timing.curvature_s", curvature_s);
}

void SurfaceStage::log() const {
  const auto& topo = surface.topology;
  log_line("surface", std::to_string(surface.mesh.num_triangles()) + " triangles, " +
                          std::to_string(topo.components) + " components, " +
                          std::to_string(surface.patches.count) + " patches");
  if (topo.open_edges > 0 || topo.nonmanifold_edges > 0)
    log_line("surface", "warning: " + std::to_string(topo.open_edges) + " open and " +
                            std::to_string(topo.nonmanifold_edges) +
                            " non-manifold edges (the surface is not closed)");
  log_line("curvature", "estimated on " + std::to_string(split.mesh.num_vertices()) +
                            " patch vertices in " + std::to_string(curvature_s) + " s");
}

}  // namespace octometric::pipeline
