#include "pipeline/run_hex.hpp"

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/memory.hpp"
#include "core/stopwatch.hpp"
#include "hexmesh/overlay_grid.hpp"
#include "hexmesh/quality.hpp"
#include "io/write_hex_vtu.hpp"
#include "pipeline/run_surface.hpp"

namespace octometric::pipeline {
namespace {

std::string fixed(double v, int digits = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string percent(double fraction) {
  return fixed(100 * fraction, 1) + "%";
}

void record_stats(Summary& summary, const std::string& suffix, const hexmesh::MeshStats& s) {
  summary.set("hex.elements_inside" + suffix, s.hexes);
  summary.set("hex.inverted_inside" + suffix, s.inverted);
  summary.set("hex.min_scaled_jacobian" + suffix, s.min_scaled_jacobian);
  summary.set("hex.mean_scaled_jacobian" + suffix, s.mean_scaled_jacobian);
  summary.set("hex.edges_inside" + suffix, s.edges);
  summary.set("hex.metric_length_in_range" + suffix, s.fraction_in_range);
  summary.set("hex.metric_length_short" + suffix, s.fraction_short);
  summary.set("hex.metric_length_long" + suffix, s.fraction_long);
  summary.set("hex.metric_length_mean" + suffix, s.mean_metric_length);
  summary.set("hex.metric_length_min" + suffix, s.min_metric_length);
  summary.set("hex.metric_length_max" + suffix, s.max_metric_length);
}

nlohmann::json step_json(const hexmesh::RefineStep& s) {
  return {{"name", s.name},
          {"hexes_before", s.hexes_before},
          {"hexes_after", s.hexes_after},
          {"vertices_after", s.vertices_after},
          {"marked", s.marked},
          {"shrink", s.shrink},
          {"closed", s.closed},
          {"opened", s.opened},
          {"new_hexes", s.new_hexes},
          {"inverted", s.conformity.inverted_hexes},
          {"min_scaled_jacobian", s.conformity.min_scaled_jacobian},
          {"seconds", s.seconds}};
}

// The inside hexes of `mesh` and the vertices they use, renumbered in ascending order.
void interior_mesh(const hexmesh::HexMesh& mesh, const std::vector<std::uint8_t>& inside, Points& V,
                   Hexes& H, std::vector<Index>& kept) {
  std::vector<Index> old2new(size_t(mesh.vertices()), -1);
  kept.clear();
  for (Index h = 0; h < mesh.hexes(); ++h)
    if (inside[size_t(h)]) {
      kept.push_back(h);
      for (int c = 0; c < 8; ++c) old2new[size_t(mesh.H(h, c))] = 0;
    }
  Index nv = 0;
  for (auto& id : old2new)
    if (id == 0) id = nv++;
  V.resize(nv, 3);
  for (Index v = 0; v < mesh.vertices(); ++v)
    if (old2new[size_t(v)] >= 0) V.row(old2new[size_t(v)]) = mesh.V.row(v);
  H.resize(Index(kept.size()), 8);
  for (size_t i = 0; i < kept.size(); ++i)
    for (int c = 0; c < 8; ++c) H(Index(i), c) = old2new[size_t(mesh.H(kept[i], c))];
}

// The same as a HexSubmesh, with the kept hexes' quality and levels.
HexSubmesh interior_submesh(const hexmesh::HexMesh& mesh, const std::vector<std::uint8_t>& inside) {
  HexSubmesh sub;
  std::vector<Index> kept;
  interior_mesh(mesh, inside, sub.V, sub.H, kept);
  sub.scaled_jacobian.resize(kept.size());
  sub.level.resize(kept.size());
  for (size_t i = 0; i < kept.size(); ++i) {
    sub.scaled_jacobian[i] = hexmesh::min_scaled_jacobian(mesh, kept[i]);
    sub.level[i] = mesh.level[size_t(kept[i])];
  }
  return sub;
}

}  // namespace

HexStage run_hex_stage(const metric::MetricField& field, const spatial::TriangleBVH& bvh,
                       const Box3& solid, const PipelineOptions& options, Summary& summary) {
  const hexmesh::Options& o = options.hex;
  o.validate();
  const Stopwatch watch;
  HexStage stage;
  const Index n = o.grid_cells();
  std::array<Index, 3> cells{n, n, n};
  if (o.grid_from_field && o.refine == 0)
    cells =
        hexmesh::grid_cells_from_field(field, solid, o.grid_quantile, o.margin, hexmesh::kMaxGrid);
  stage.mesh = hexmesh::overlay_grid(hexmesh::padded_box(solid, cells, o.margin), cells[0],
                                     cells[1], cells[2]);
  const double grid_s = watch.seconds();
  summary.set("hex.grid", cells[0] == cells[1] && cells[1] == cells[2] ? cells[0] : Index(0));
  summary.set("hex.grid_cells", std::vector<Index>(cells.begin(), cells.end()));
  summary.set("hex.grid_from_field", o.grid_from_field);
  summary.set("hex.grid_vertices", stage.mesh.vertices());
  summary.set("hex.grid_elements", stage.mesh.hexes());
  summary.set("hex.margin", o.margin);
  summary.set("hex.inside_test", hexmesh::to_string(o.inside));
  summary.set("hex.interpolation", hexmesh::to_string(o.interpolation));
  summary.set("hex.refine", o.refine);

  double refine_s = 0;
  if (o.refine > 0) {
    const Stopwatch clock;
    hexmesh::refine_to_metric(stage.mesh, field, o, stage.refinement);
    refine_s = clock.seconds();
    const auto& r = stage.refinement;
    Index pillow_steps = 0;
    nlohmann::json steps = nlohmann::json::array();
    for (const auto& s : r.steps) {
      pillow_steps += s.name.rfind("pillow", 0) == 0;
      steps.push_back(step_json(s));
    }
    summary.set("hex.refinement.marked", r.marked);
    summary.set("hex.refinement.pillowed", r.pillowed);
    summary.set("hex.refinement.pillow_steps", pillow_steps);
    summary.set("hex.refinement.diced", r.diced);
    summary.set("hex.refinement.elements_before", r.hexes_before);
    summary.set("hex.refinement.elements_after", r.hexes_after);
    summary.set("hex.refinement.steps", steps);
    log_line("hex", std::to_string(n) + "^3 grid refined: " + std::to_string(r.hexes_before) +
                        " -> " + std::to_string(r.hexes_after) + " hexes (" +
                        std::to_string(r.marked) + " marked, " + std::to_string(r.pillowed) +
                        " layer hexes, diced " + std::to_string(r.diced) + "x)");
  }

  Stopwatch clock;
  const hexmesh::InteriorHexes inside_before = hexmesh::interior_hexes(stage.mesh, bvh, o.inside);
  double inside_s = clock.seconds();
  clock.restart();
  stage.before = hexmesh::mesh_stats(stage.mesh, inside_before.inside, &field, o.interpolation,
                                     o.length_intervals);
  stage.interior_before = interior_submesh(stage.mesh, inside_before.inside);
  double stats_s = clock.seconds();

  stage.relocation = hexmesh::relocate(stage.mesh, field, o);
  const auto& rel = stage.relocation;

  clock.restart();
  stage.inside = hexmesh::interior_hexes(stage.mesh, bvh, o.inside);
  inside_s += clock.seconds();
  clock.restart();
  stage.after = hexmesh::mesh_stats(stage.mesh, stage.inside.inside, &field, o.interpolation,
                                    o.length_intervals);
  stage.scaled_jacobian = hexmesh::min_scaled_jacobians(stage.mesh);
  stats_s += clock.seconds();
  const Index inverted = Index(std::count_if(
      stage.scaled_jacobian.begin(), stage.scaled_jacobian.end(), [](double q) { return q <= 0; }));
  const double min_sj =
      stage.scaled_jacobian.empty()
          ? 1.0
          : *std::min_element(stage.scaled_jacobian.begin(), stage.scaled_jacobian.end());

  summary.set("hex.vertices", stage.mesh.vertices());
  summary.set("hex.elements", stage.mesh.hexes());
  summary.set("hex.inverted", inverted);
  summary.set("hex.min_scaled_jacobian_all", min_sj);
  record_stats(summary, "", stage.after);
  record_stats(summary, "_before", stage.before);
  summary.set("hex.relax", o.relax);
  summary.set("hex.relax_iterations", rel.iterations);
  summary.set("hex.converged", rel.converged);
  summary.set("hex.max_relative_move", rel.max_relative_move);
  summary.set("hex.metric_queries", rel.metric_queries);
  summary.set("hex.vertex_updates", rel.vertex_updates);
  summary.set("hex.degenerate_edges", rel.degenerate_edges);
  summary.set("hex.frozen_updates", rel.frozen_updates);
  summary.set("timing.hex_grid_s", grid_s);
  summary.set("timing.hex_refine_s", refine_s);
  summary.set("timing.hex_relocate_s", rel.seconds);
  summary.set("timing.hex_inside_s", inside_s);
  summary.set("timing.hex_stats_s", stats_s);
  summary.set("timing.hex_s", watch.seconds());
  summary.set("memory.hex_peak_rss_mb", peak_rss_mb());
  log_line("hex", std::to_string(stage.mesh.hexes()) + " hexes, " +
                      std::to_string(stage.after.hexes) + " inside (" +
                      std::to_string(stage.before.hexes) + " before relocation), " +
                      std::to_string(stage.after.inverted) + " inverted inside, scaled Jacobian " +
                      fixed(stage.after.min_scaled_jacobian) + " min " +
                      fixed(stage.after.mean_scaled_jacobian) + " mean; metric lengths in range " +
                      percent(stage.after.fraction_in_range) + " (" +
                      percent(stage.before.fraction_in_range) + " before); " +
                      std::to_string(rel.iterations) + " relaxation iterations" +
                      (rel.converged ? " (converged)" : " (not converged)"));
  return stage;
}

void write_hex_outputs(OutputDirectory& out, const HexStage& stage) {
  const auto& mesh = stage.mesh;
  const size_t nh = size_t(mesh.hexes());
  io::CellField sj{"scaled_jacobian", 1, stage.scaled_jacobian, false};
  io::CellField inside{"inside", 1, std::vector<double>(nh), true};
  io::CellField level{"level", 1, std::vector<double>(nh), true};
  for (size_t h = 0; h < nh; ++h) {
    inside.values[h] = stage.inside.inside[h];
    level.values[h] = mesh.level[h];
  }
  io::write_hex_vtu(out.file("overlay.vtu"), mesh.V, mesh.H, {sj, inside, level});

  Points V;
  Hexes H;
  std::vector<Index> kept;
  interior_mesh(mesh, stage.inside.inside, V, H, kept);
  for (io::CellField* f : {&sj, &inside, &level}) {
    std::vector<double> subset(kept.size());
    for (size_t i = 0; i < kept.size(); ++i) subset[i] = f->values[size_t(kept[i])];
    f->values = std::move(subset);
  }
  io::write_hex_vtu(out.file("hex_interior.vtu"), V, H, {sj, inside, level});

  const HexSubmesh& before = stage.interior_before;
  const size_t nb = before.scaled_jacobian.size();
  sj.values = before.scaled_jacobian;
  inside.values.assign(nb, 1.0);
  level.values.assign(before.level.begin(), before.level.end());
  io::write_hex_vtu(out.file("hex_interior_before.vtu"), before.V, before.H, {sj, inside, level});
}

void run_hex_command(const std::filesystem::path& field_path,
                     const std::filesystem::path& surface_path,
                     const std::filesystem::path& out_dir, const PipelineOptions& options) {
  options.validate();
  Summary summary;
  Stopwatch total;
  Stopwatch watch;
  const FieldAndSurface input =
      load_field_and_surface(field_path, surface_path, options, summary, "hex");
  const metric::MetricField& field = input.field;
  const SurfaceStage& surface = input.surface;
  const Box3 solid = bounding_box(surface.surface.mesh.V);

  watch.restart();
  const spatial::TriangleBVH bvh(surface.surface.mesh);
  summary.set("timing.bvh_s", watch.seconds());
  const HexStage stage = run_hex_stage(field, bvh, solid, options, summary);
  OutputDirectory out(out_dir);
  out.create();
  watch.restart();
  write_hex_outputs(out, stage);
  finish_command(out, summary, surface_path, total, watch);
}

}  // namespace octometric::pipeline
