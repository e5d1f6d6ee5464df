#include "pipeline/run_tet.hpp"

#include <cstdio>
#include <string>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/memory.hpp"
#include "core/stopwatch.hpp"
#include "io/write_tet_vtu.hpp"
#include "pipeline/run_surface.hpp"
#include "tetmesh/coarsen_surface.hpp"
#include "tetmesh/field_sizes.hpp"
#include "tetmesh/generate_tet_mesh.hpp"

namespace octometric::pipeline {
namespace {

std::string fixed(double v, int digits = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

void record(Summary& summary, const std::string& key, const tetmesh::Distribution& d) {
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
                       const PipelineOptions& options, Summary& summary) {
  const tetmesh::Options& o = options.tet;
  o.validate();
  const Stopwatch watch;
  TetStage stage;
  const Box3 solid = bounding_box(boundary.V);
  const tetmesh::FieldSizes sizes = tetmesh::field_sizes(field, solid, o.uniform);
  stage.uniform_size = sizes.min_size;
  const double estimate = sizes.estimated_elements;
  summary.set("tet.mode", o.uniform ? "uniform" : "adapted");
  summary.set("tet.uniform_size", stage.uniform_size);
  summary.set("tet.size_factor", o.size_factor);
  summary.set("tet.radius_edge_bound", o.radius_edge);
  summary.set("tet.max_elements", o.max_elements);
  summary.set("tet.estimated_elements", estimate);
  summary.set("tet.field_leaves", sizes.leaves);
  log_line("tet", std::string(o.uniform ? "uniform size " : "sizes from the field, smallest ") +
                      fixed(stage.uniform_size, 4) + "; about " + std::to_string(long(estimate)) +
                      " tets expected");
  if (estimate > double(o.max_elements))
    throw ResourceLimit("--tet.max-elements = " + std::to_string(o.max_elements) + ": about " +
                        std::to_string(long(estimate)) + " tets expected at these sizes");

  Stopwatch clock;
  surface::TriangleMesh coarse;
  if (o.coarsen) {
    std::vector<double> target(size_t(boundary.V.rows()), stage.uniform_size);
    if (!o.uniform) {
      std::vector<Vec3> p(target.size());
      for (Index v = 0; v < Index(p.size()); ++v) p[size_t(v)] = boundary.V.row(v);
      std::vector<metric::Metric> m(p.size());
      field.metrics_at(p, m, metric::Interpolation::log_euclidean);
      for (size_t v = 0; v < m.size(); ++v) target[v] = m[v].h_min();
    }
    tetmesh::CoarsenOptions co;
    co.max_normal_turn_deg = o.coarsen_angle_deg;
    co.feature_angle_deg = options.surface.feature_angle_deg;
    tetmesh::CoarsenReport cr;
    coarse = tetmesh::coarsen_surface(boundary, target, co, &cr);
    summary.set("tet.coarsen.collapses", cr.collapses);
    summary.set("tet.coarsen.passes", cr.passes);
    summary.set("tet.coarsen.locked_vertices", cr.locked_vertices);
    summary.set("tet.coarsen.triangles", coarse.num_triangles());
    log_line("tet", "surface coarsened to the sizes: " + std::to_string(boundary.num_triangles()) +
                        " -> " + std::to_string(coarse.num_triangles()) + " triangles");
  }
  summary.set("tet.coarsen.enabled", o.coarsen);
  const double coarsen_s = clock.seconds();

  const double h_uniform = stage.uniform_size;
  const tetmesh::SizeFunction size =
      o.uniform ? tetmesh::SizeFunction([h_uniform](const Vec3&) { return h_uniform; })
                : tetmesh::SizeFunction([&field](const Vec3& p) {
                    return field.size_at(p, metric::Interpolation::log_euclidean);
                  });
  tetmesh::TetgenReport report;
  stage.mesh = tetmesh::generate_tet_mesh(o.coarsen ? coarse : boundary, size, o, &report);

  clock.restart();
  const Edges edges = tetmesh::unique_edges(stage.mesh.T);
  const Index nv = Index(stage.mesh.V.rows());
  std::vector<double> edge_target(size_t(edges.rows()), stage.uniform_size);
  stage.node_target.assign(size_t(nv), stage.uniform_size);
  if (!o.uniform) {
    std::vector<Vec3> p(size_t(edges.rows()));
    for (Index e = 0; e < edges.rows(); ++e)
      p[size_t(e)] = 0.5 * (stage.mesh.V.row(edges(e, 0)) + stage.mesh.V.row(edges(e, 1)));
    std::vector<metric::Metric> m(p.size());
    field.metrics_at(p, m, metric::Interpolation::log_euclidean);
    for (size_t e = 0; e < m.size(); ++e) edge_target[e] = m[e].h_min();
    p.resize(size_t(nv));
    for (Index v = 0; v < nv; ++v) p[size_t(v)] = stage.mesh.V.row(v);
    m.resize(p.size());
    field.metrics_at(p, m, metric::Interpolation::log_euclidean);
    for (size_t v = 0; v < m.size(); ++v) stage.node_target[v] = m[v].h_min();
  }
  stage.stats = tetmesh::tet_stats(stage.mesh, edges, edge_target, &stage.quality);
  const double stats_s = clock.seconds();
  const tetmesh::TetStats& s = stage.stats;

  summary.set("tet.elements", s.tets);
  summary.set("tet.nodes", s.nodes);
  summary.set("tet.edges", s.edges);
  summary.set("tet.non_positive", s.non_positive);
  summary.set("tet.volume", s.volume);
  summary.set("tet.steiner_cap", report.steiner_cap);
  summary.set("tet.size_queries", report.size_queries);
  record(summary, "tet.edge_ratio", s.edge_ratio);
  summary.set("tet.edge_ratio.share_0p5_2", s.ratio_within_half_double);
  summary.set("tet.edge_ratio.share_0p8_1p25", s.ratio_within_08_125);
  record(summary, "tet.min_dihedral_deg", s.min_dihedral_deg);
  record(summary, "tet.max_dihedral_deg", s.max_dihedral_deg);
  record(summary, "tet.radius_edge", s.radius_edge);
  record(summary, "tet.quality", s.mean_ratio);
  summary.set("timing.tet_coarsen_s", coarsen_s);
  summary.set("timing.tetgen_s", report.seconds);
  summary.set("timing.tet_stats_s", stats_s);
  summary.set("timing.tet_s", watch.seconds());
  summary.set("memory.tet_peak_rss_mb", peak_rss_mb());
  log_line("tet", std::to_string(s.tets) + " tets, " + std::to_string(s.nodes) + " nodes in " +
                      fixed(report.seconds, 2) + " s; edge / target median " +
                      fixed(s.edge_ratio.median) + ", " +
                      fixed(100 * s.ratio_within_half_double, 1) + "% in [0.5, 2]; min dihedral " +
                      fixed(s.min_dihedral_deg.min, 1) + " deg, quality min " +
                      fixed(s.mean_ratio.min) + " mean " + fixed(s.mean_ratio.mean));
  return stage;
}

void write_tet_outputs(OutputDirectory& out, const TetStage& stage) {
  const size_t nt = stage.quality.size();
  io::CellField quality{"quality", 1, std::vector<double>(nt), false};
  io::CellField min_dihedral{"min_dihedral_deg", 1, std::vector<double>(nt), false};
  io::CellField max_dihedral{"max_dihedral_deg", 1, std::vector<double>(nt), false};
  io::CellField radius_edge{"radius_edge", 1, std::vector<double>(nt), false};
  for (size_t t = 0; t < nt; ++t) {
    const tetmesh::TetQuality& q = stage.quality[t];
    quality.values[t] = q.mean_ratio;
    min_dihedral.values[t] = q.min_dihedral_deg;
    max_dihedral.values[t] = q.max_dihedral_deg;
    radius_edge.values[t] = q.radius_edge;
  }
  const io::CellField target{"target_size", 1, stage.node_target, false};
  io::write_tet_vtu(out.file("tets.vtu"), stage.mesh.V, stage.mesh.T,
                    {quality, min_dihedral, max_dihedral, radius_edge}, {target});
}

void tet_command(const std::filesystem::path& input, const std::filesystem::path& field_path,
                 const std::filesystem::path& out_dir, const PipelineOptions& options) {
  options.validate();
  Summary summary;
  Stopwatch total;
  Stopwatch watch;
  const FieldAndSurface loaded = load_field_and_surface(field_path, input, options, summary, "tet");
  const metric::MetricField& field = loaded.field;
  const SurfaceStage& surface = loaded.surface;

  TetStage stage;
  try {
    stage = run_tet_stage(surface.surface.mesh, field, options, summary);
  } catch (const BadInput& e) {
    throw BadInput(input.string() + ": " + e.what());
  }
  OutputDirectory out(out_dir);
  out.create();
  watch.restart();
  write_tet_outputs(out, stage);
  finish_command(out, summary, input, total, watch);
}

}  // namespace octometric::pipeline
