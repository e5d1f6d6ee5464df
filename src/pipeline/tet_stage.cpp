#include "pipeline/tet_stage.hpp"

#include <string>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/memory.hpp"
#include "core/number_text.hpp"
#include "core/stopwatch.hpp"

namespace octometric::pipeline {
namespace {

// The field's h_min (log-Euclidean) at each point.
std::vector<double> smallest_sizes(const metric::MetricField& field, std::vector<Vec3> p) {
  std::vector<metric::Metric> m(p.size());
  field.metrics_at(p, m, metric::Interpolation::log_euclidean);
  std::vector<double> h(m.size());
  for (size_t i = 0; i < m.size(); ++i) h[i] = m[i].h_min();
  return h;
}

std::vector<Vec3> rows(const Points& V) {
  std::vector<Vec3> p(size_t(V.rows()));
  for (Index v = 0; v < V.rows(); ++v) p[size_t(v)] = V.row(v);
  return p;
}

// The boundary coarsened to the field's sizes (the uniform size with tet.uniform).
surface::TriangleMesh coarsen_to_field(TetStage& stage, const surface::TriangleMesh& boundary,
                                       const metric::MetricField& field,
                                       const PipelineOptions& options) {
  const auto& o = stage.options;
  const std::vector<double> target =
      o.uniform ? std::vector<double>(size_t(boundary.V.rows()), stage.uniform_size)
                : smallest_sizes(field, rows(boundary.V));
  tetmesh::CoarsenOptions co;
  co.max_normal_turn = o.coarsen_angle;
  co.feature_angle = options.surface.feature_angle;
  surface::TriangleMesh coarse = tetmesh::coarsen_surface(boundary, target, co, &stage.coarsen);
  stage.coarse_triangles = coarse.num_triangles();
  log_line("tet", "surface coarsened to the sizes: " + std::to_string(boundary.num_triangles()) +
                      " -> " + std::to_string(coarse.num_triangles()) + " triangles");
  return coarse;
}

// The wanted edge lengths at the edges' midpoints and at the nodes, and the statistics.
void measure(TetStage& stage, const metric::MetricField& field) {
  const Edges edges = tetmesh::unique_edges(stage.mesh.T);
  std::vector<double> edge_target(size_t(edges.rows()), stage.uniform_size);
  stage.node_target.assign(size_t(stage.mesh.V.rows()), stage.uniform_size);
  if (!stage.options.uniform) {
    std::vector<Vec3> mid(size_t(edges.rows()));
    for (Index e = 0; e < edges.rows(); ++e)
      mid[size_t(e)] = 0.5 * (stage.mesh.V.row(edges(e, 0)) + stage.mesh.V.row(edges(e, 1)));
    edge_target = smallest_sizes(field, std::move(mid));
    stage.node_target = smallest_sizes(field, rows(stage.mesh.V));
  }
  stage.stats = tetmesh::tet_stats(stage.mesh, edges, edge_target, &stage.quality);
}

void record_distribution(Summary& summary, const std::string& key, const tetmesh::Distribution& d) {
  summary.set(key + ".min", d.min);
  summary.set(key + ".p05", d.p05);
  summary.set(key + ".p10", d.p10);
  summary.set(key + ".median", d.median);
  summary.set(key + ".p90", d.p90);
  summary.set(key + ".p95", d.p95);
  summary.set(key + ".max", d.max);
  summary.set(key + ".mean", d.mean);
}

}  // namespace

TetStage run_tet_stage(const surface::TriangleMesh& boundary, const metric::MetricField& field,
                       const PipelineOptions& options) {
  options.tet.validate();
  const Stopwatch watch;
  TetStage stage;
  stage.options = options.tet;
  const auto& o = stage.options;
  stage.sizes = tetmesh::field_sizes(field, bounding_box(boundary.V), o.uniform);
  stage.uniform_size = stage.sizes.min_size;
  const double estimate = stage.sizes.estimated_elements;
  log_line("tet", std::string(o.uniform ? "uniform size " : "sizes from the field, smallest ") +
                      decimals(stage.uniform_size, 4) + "; about " +
                      std::to_string(long(estimate)) + " tets expected");
  if (estimate > double(o.max_elements))
    throw ResourceLimit("--tet.max-elements = " + std::to_string(o.max_elements) + ": about " +
                        std::to_string(long(estimate)) + " tets expected at these sizes");
  Stopwatch clock;
  const surface::TriangleMesh coarse =
      o.coarsen ? coarsen_to_field(stage, boundary, field, options) : surface::TriangleMesh{};
  stage.coarsen_s = clock.seconds();
  const double h_uniform = stage.uniform_size;
  const tetmesh::SizeFunction size =
      o.uniform ? tetmesh::SizeFunction([h_uniform](const Vec3&) { return h_uniform; })
                : tetmesh::SizeFunction([&field](const Vec3& p) {
                    return field.size_at(p, metric::Interpolation::log_euclidean);
                  });
  stage.mesh = tetmesh::generate_tet_mesh(o.coarsen ? coarse : boundary, size, o, &stage.tetgen);
  clock.restart();
  measure(stage, field);
  stage.stats_s = clock.seconds();
  stage.seconds = watch.seconds();
  stage.peak_rss_mb = peak_rss_mb();
  return stage;
}

void TetStage::record(Summary& summary) const {
  const auto& o = options;
  summary.set("tet.mode", o.uniform ? "uniform" : "adapted");
  summary.set("tet.uniform_size", uniform_size);
  summary.set("tet.size_factor", o.size_factor);
  summary.set("tet.radius_edge_bound", o.radius_edge);
  summary.set("tet.max_elements", o.max_elements);
  summary.set("tet.estimated_elements", sizes.estimated_elements);
  summary.set("tet.field_leaves", sizes.leaves);
  if (o.coarsen) {
    summary.set("tet.coarsen.collapses", coarsen.collapses);
    summary.set("tet.coarsen.passes", coarsen.passes);
    summary.set("tet.coarsen.locked_vertices", coarsen.locked_vertices);
    summary.set("tet.coarsen.triangles", coarse_triangles);
  }
  summary.set("tet.coarsen.enabled", o.coarsen);
  const tetmesh::TetStats& s = stats;
  summary.set("tet.elements", s.tets);
  summary.set("tet.nodes", s.nodes);
  summary.set("tet.edges", s.edges);
  summary.set("tet.non_positive", s.non_positive);
  summary.set("tet.volume", s.volume);
  summary.set("tet.steiner_cap", tetgen.steiner_cap);
  summary.set("tet.size_queries", tetgen.size_queries);
  record_distribution(summary, "tet.edge_ratio", s.edge_ratio);
  summary.set("tet.edge_ratio.share_0p5_2", s.ratio_within_half_double);
  summary.set("tet.edge_ratio.share_0p8_1p25", s.ratio_within_08_125);
  record_distribution(summary, "tet.min_dihedral_deg", s.min_dihedral_deg);
  record_distribution(summary, "tet.max_dihedral_deg", s.max_dihedral_deg);
  record_distribution(summary, "tet.radius_edge", s.radius_edge);
  record_distribution(summary, "tet.quality", s.mean_ratio);
  summary.set("timing.tet_coarsen_s", coarsen_s);
  summary.set("timing.tetgen_s", tetgen.seconds);
  summary.set("timing.tet_stats_s", stats_s);
  summary.set("timing.tet_s", seconds);
  summary.set("memory.tet_peak_rss_mb", peak_rss_mb);
}

void TetStage::log() const {
  const tetmesh::TetStats& s = stats;
  log_line("tet", std::to_string(s.tets) + " tets, " + std::to_string(s.nodes) + " nodes in " +
                      decimals(tetgen.seconds, 2) + " s; edge / target median " +
                      decimals(s.edge_ratio.median) + ", " +
                      decimals(100 * s.ratio_within_half_double, 1) +
                      "% in [0.5, 2]; min dihedral " + decimals(s.min_dihedral_deg.min, 1) +
                      " deg, quality min " + decimals(s.mean_ratio.min) + " mean " +
                      decimals(s.mean_ratio.mean));
}

}  // namespace octometric::pipeline
