#include "pipeline/hex_stage.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/log.hpp"
#include "core/memory.hpp"
#include "core/number_text.hpp"
#include "core/stopwatch.hpp"
#include "hexmesh/overlay_grid.hpp"
#include "hexmesh/quality.hpp"

namespace octometric::pipeline {
namespace {

// stage.mesh the uniform grid of `cells` over `solid` padded by the margin.
void set_grid(HexStage& stage, const Box3& solid, const std::array<Index, 3>& cells) {
  stage.cells = cells;
  stage.mesh = hexmesh::overlay_grid(hexmesh::padded_box(solid, cells, stage.options.margin),
                                     cells[0], cells[1], cells[2]);
  stage.grid_vertices = stage.mesh.vertices();
  stage.grid_hexes = stage.mesh.hexes();
}

// The grid before refinement: N³, or the cells per axis the field asks for.
void make_grid(HexStage& stage, const metric::MetricField& field, const Box3& solid) {
  const hexmesh::Options& o = stage.options;
  const Stopwatch watch;
  const Index n = o.grid_cells();
  set_grid(stage, solid,
           o.grid_sized_by_field() ? hexmesh::grid_cells_from_field(field, solid, o.grid_quantile,
                                                                    o.margin, hexmesh::kMaxGrid)
                                   : std::array<Index, 3>{n, n, n});
  stage.grid_s = watch.seconds();
}

// A relocated copy of stage.mesh that the stage can take instead of relocating again.
struct Relocated {
  hexmesh::HexMesh mesh;
  hexmesh::RelocationReport report;
};

// hex.axis-passes: relocate a copy of the grid, re-size each axis from its relocated
// inside edges (hexmesh::resized_axes), a new uniform grid with those cells; until the
// cells stay the same. stage.mesh stays a uniform grid; each pass's cells in
// stage.axis_cells (the field's first). When a pass leaves the cells as they are, its
// relocated copy is returned: it is stage.mesh relocated (timing.hex_axis_s includes it).
std::optional<Relocated> resize_axes(HexStage& stage, const metric::MetricField& field,
                                     const spatial::TriangleBVH& bvh, const Box3& solid) {
  const hexmesh::Options& o = stage.options;
  const Stopwatch watch;
  stage.axis_cells = {stage.cells};
  std::optional<Relocated> kept;
  for (int pass = 0; pass < o.axis_passes; ++pass) {
    Relocated r{stage.mesh, {}};
    r.report = hexmesh::relocate(r.mesh, field, o);
    const hexmesh::InteriorHexes inside = hexmesh::interior_hexes(r.mesh, bvh, o.inside);
    const auto lengths = hexmesh::lattice_axis_lengths(r.mesh, stage.cells, inside.inside, field,
                                                       o.interpolation, o.length_intervals);
    const std::array<Index, 3> cells =
        hexmesh::resized_axes(stage.cells, lengths, o.margin, hexmesh::kMaxGrid);
    if (cells == stage.cells) {
      kept = std::move(r);
      break;
    }
    stage.axis_cells.push_back(cells);
    set_grid(stage, solid, cells);
  }
  stage.axis_s = watch.seconds();
  return kept;
}

// Which hexes are inside, and their statistics (before relocation: also the submesh).
hexmesh::InteriorHexes inside_and_stats(HexStage& stage, const metric::MetricField& field,
                                        const spatial::TriangleBVH& bvh,
                                        hexmesh::MeshStats& stats) {
  const hexmesh::Options& o = stage.options;
  Stopwatch clock;
  hexmesh::InteriorHexes inside = hexmesh::interior_hexes(stage.mesh, bvh, o.inside);
  stage.inside_s += clock.seconds();
  clock.restart();
  stats =
      hexmesh::mesh_stats(stage.mesh, inside.inside, &field, o.interpolation, o.length_intervals);
  stage.stats_s += clock.seconds();
  return inside;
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

void record_refinement(Summary& summary, const hexmesh::RefineReport& r) {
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
}

}  // namespace

nlohmann::json relocation_levels_json(const hexmesh::RelocationReport& report) {
  nlohmann::json levels = nlohmann::json::array();
  for (const auto& l : report.levels)
    levels.push_back({{"cells", std::vector<Index>(l.cells.begin(), l.cells.end())},
                      {"solves", l.solves},
                      {"linear_iterations", l.linear_iterations},
                      {"converged", l.converged},
                      {"max_relative_move", l.max_relative_move},
                      {"seconds", l.seconds}});
  return levels;
}

namespace {

void record_relocation(Summary& summary, const hexmesh::RelocationReport& rel) {
  summary.set("hex.solver", hexmesh::to_string(rel.solver));
  summary.set("hex.relax_iterations", rel.iterations);
  summary.set("hex.linear_iterations", rel.linear_iterations);
  summary.set("hex.step_halvings", rel.step_halvings);
  summary.set("hex.held_vertices", rel.held_vertices);
  summary.set("hex.blended_vertices", std::int64_t(rel.blended_vertices));
  summary.set("hex.equilibrium_residual", rel.equilibrium_residual);
  summary.set("hex.converged", rel.converged);
  summary.set("hex.max_relative_move", rel.max_relative_move);
  summary.set("hex.relocation_history", rel.history);
  summary.set("hex.relocation_levels", relocation_levels_json(rel));
  summary.set("hex.metric_queries", rel.metric_queries);
  summary.set("hex.vertex_updates", rel.vertex_updates);
  summary.set("hex.degenerate_edges", rel.degenerate_edges);
  summary.set("hex.frozen_updates", rel.frozen_updates);
}

// N* of the meshed field, the inside hexes against it and against the target.
void record_budget(Summary& summary, const HexBudget& b, Index target, Index inside) {
  summary.set("hex.predicted_hexes", b.predicted);
  summary.set("hex.inside_to_predicted", b.predicted > 0 ? double(inside) / b.predicted : 0.0);
  summary.set("hex.target_elements", target);
  summary.set("hex.field_scale", b.scale);
  if (target == 0) return;
  summary.set("hex.inside_to_target", double(inside) / double(target));
  summary.set("hex.budget_passes", Index(b.scales.size()));
  summary.set("hex.budget_scales", b.scales);
  summary.set("hex.budget_inside", b.inside);
}

// The inside count against N* (and the target), for the progress line.
std::string budget_text(const HexBudget& b, Index target, Index inside) {
  std::string s = "; " + decimals(b.predicted > 0 ? double(inside) / b.predicted : 0.0) +
                  " x the " + std::to_string(std::llround(b.predicted)) + " predicted";
  if (target > 0)
    s += ", " + decimals(double(inside) / double(target)) + " x the target " +
         std::to_string(target) + " (field scaled by " + decimals(b.scale) + ")";
  return s;
}

void log_refinement(Index n, const hexmesh::RefineReport& r) {
  log_line("hex", std::to_string(n) + "^3 grid refined: " + std::to_string(r.hexes_before) +
                      " -> " + std::to_string(r.hexes_after) + " hexes (" +
                      std::to_string(r.marked) + " marked, " + std::to_string(r.pillowed) +
                      " layer hexes, diced " + std::to_string(r.diced) + "x)");
}

// How the relocation ended, for the progress line.
std::string relocation_end(const hexmesh::RelocationReport& rel, int max_iterations) {
  if (rel.converged) return " (converged)";
  if (rel.iterations >= max_iterations)
    return " (stopped at the cap hex.max-iterations = " + std::to_string(max_iterations) +
           ", not converged)";
  return " (not converged)";
}

}  // namespace

HexStage run_hex_stage(const metric::MetricField& field, const spatial::TriangleBVH& bvh,
                       const Box3& solid, const PipelineOptions& options, const HexBudget& budget) {
  options.hex.validate();
  const Stopwatch watch;
  HexStage stage;
  stage.options = options.hex;
  stage.budget = budget;
  make_grid(stage, field, solid);
  std::optional<Relocated> relocated;
  if (stage.options.axis_passes > 0 && stage.options.grid_sized_by_field())
    relocated = resize_axes(stage, field, bvh, solid);
  if (stage.options.refine > 0) {
    const Stopwatch clock;
    hexmesh::refine_to_metric(stage.mesh, field, stage.options, stage.refinement);
    stage.refine_s = clock.seconds();
    log_refinement(stage.cells[0], stage.refinement);
  }
  const auto inside_before = inside_and_stats(stage, field, bvh, stage.before);
  Stopwatch clock;
  stage.interior_before = hexmesh::extract_hexes(stage.mesh, inside_before.inside, true);
  stage.stats_s += clock.seconds();
  if (relocated) {  // the last axis pass relocated this grid (never refined: grid sized by field)
    stage.mesh = std::move(relocated->mesh);
    stage.relocation = std::move(relocated->report);
  } else {
    stage.relocation = hexmesh::relocate(stage.mesh, field, stage.options);
  }
  stage.inside = inside_and_stats(stage, field, bvh, stage.after);
  clock.restart();
  stage.scaled_jacobian = hexmesh::min_scaled_jacobians(stage.mesh);
  stage.stats_s += clock.seconds();
  stage.seconds = watch.seconds();
  stage.peak_rss_mb = peak_rss_mb();
  return stage;
}

void HexStage::record(Summary& summary) const {
  const auto& o = options;
  summary.set("hex.grid", cells[0] == cells[1] && cells[1] == cells[2] ? cells[0] : Index(0));
  summary.set("hex.grid_cells", std::vector<Index>(cells.begin(), cells.end()));
  summary.set("hex.grid_from_field", o.grid_sized_by_field());
  summary.set("hex.grid_vertices", grid_vertices);
  summary.set("hex.grid_elements", grid_hexes);
  summary.set("hex.margin", o.margin);
  summary.set("hex.inside_test", hexmesh::to_string(o.inside));
  summary.set("hex.interpolation", hexmesh::to_string(o.interpolation));
  summary.set("hex.refine", o.refine);
  if (o.refine > 0) record_refinement(summary, refinement);
  const Index inverted = Index(std::count_if(scaled_jacobian.begin(), scaled_jacobian.end(),
                                             [](double q) { return q <= 0; }));
  summary.set("hex.vertices", mesh.vertices());
  summary.set("hex.elements", mesh.hexes());
  summary.set("hex.inverted", inverted);
  summary.set("hex.min_scaled_jacobian_all",
              scaled_jacobian.empty()
                  ? 1.0
                  : *std::min_element(scaled_jacobian.begin(), scaled_jacobian.end()));
  record_stats(summary, "", after);
  record_stats(summary, "_before", before);
  summary.set("hex.relax", o.relax);
  summary.set("hex.levels", o.levels);
  summary.set("hex.multigrid", o.multigrid);
  summary.set("hex.quality_floor", o.quality_floor);
  summary.set("hex.axis_passes", o.axis_passes);
  if (!axis_cells.empty()) {
    summary.set("hex.axis_cells", axis_cells);
    summary.set("timing.hex_axis_s", axis_s);
  }
  summary.set("hex.fold_guard", o.fold_guard);
  record_relocation(summary, relocation);
  record_budget(summary, budget, o.target_elements, after.hexes);
  summary.set("timing.hex_grid_s", grid_s);
  summary.set("timing.hex_refine_s", refine_s);
  summary.set("timing.hex_relocate_s", relocation.seconds);
  summary.set("timing.hex_inside_s", inside_s);
  summary.set("timing.hex_stats_s", stats_s);
  summary.set("timing.hex_budget_s", budget.seconds);
  summary.set("timing.hex_s", seconds);
  summary.set("memory.hex_peak_rss_mb", peak_rss_mb);
}

void HexStage::log() const {
  const auto& rel = relocation;
  if (axis_cells.size() > 1) {
    std::string text = "cells per axis re-sized from the relocated edges:";
    for (size_t p = 0; p < axis_cells.size(); ++p)
      text += (p ? " -> " : " ") + std::to_string(axis_cells[p][0]) + "x" +
              std::to_string(axis_cells[p][1]) + "x" + std::to_string(axis_cells[p][2]);
    log_line("hex", text);
  }
  log_line("hex", std::to_string(mesh.hexes()) + " hexes, " + std::to_string(after.hexes) +
                      " inside (" + std::to_string(before.hexes) + " before relocation" +
                      budget_text(budget, options.target_elements, after.hexes) + "), " +
                      std::to_string(after.inverted) + " inverted inside, scaled Jacobian " +
                      decimals(after.min_scaled_jacobian) + " min " +
                      decimals(after.mean_scaled_jacobian) + " mean; metric lengths in range " +
                      percent(after.fraction_in_range) + " (" + percent(before.fraction_in_range) +
                      " before); " + std::to_string(rel.iterations) + " " +
                      hexmesh::to_string(rel.solver) + " iterations" +
                      relocation_end(rel, options.max_iterations));
}

}  // namespace octometric::pipeline
