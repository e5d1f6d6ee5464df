#include "pipeline/hexfit_stage.hpp"

#include <algorithm>
#include <string>

#include "core/log.hpp"
#include "core/memory.hpp"
#include "core/number_text.hpp"
#include "core/stopwatch.hpp"

namespace octometric::pipeline {
namespace {

hexmesh::FitOptions fit_options(const hexmesh::Options& o) {
  hexmesh::FitOptions f;
  f.buffer_fraction = o.fit_buffer_fraction;
  f.optimize.max_iterations = o.fit_max_iterations;
  f.quality_goal = o.fit_quality_goal;
  f.quality_rounds = o.fit_quality_rounds;
  f.interpolation = o.interpolation;
  return f;
}

// Quality, metric lengths, Hausdorff distance and volumes of the fitted mesh.
void measure(HexFitStage& stage, const metric::MetricField& field,
             const surface::PreparedSurface& surface, const spatial::TriangleBVH& bvh,
             const hexmesh::Options& o) {
  const Stopwatch clock;
  const hexmesh::HexMesh& mesh = stage.fit.mesh;
  stage.stats = hexmesh::mesh_stats(mesh, {}, &field, o.interpolation, o.length_intervals);
  stage.below = hexmesh::share_below(stage.fit.scaled_jacobian);
  stage.hausdorff = hexmesh::hausdorff(mesh, bvh, surface.mesh);
  const Box3 box = bounding_box(surface.mesh.V);
  stage.diagonal = box.extent().norm();
  stage.volume = hexmesh::mesh_volume(mesh);
  stage.surface_volume = hexmesh::enclosed_volume(surface.mesh);
  stage.measure_s = clock.seconds();
}

}  // namespace

HexFitStage run_hexfit_stage(const metric::MetricField& field, const HexStage& hex,
                             const surface::PreparedSurface& surface,
                             const spatial::TriangleBVH& bvh, const PipelineOptions& options) {
  const Stopwatch watch;
  HexFitStage stage;
  const hexmesh::FeatureSet features =
      hexmesh::feature_set(surface.mesh, surface.features, &surface.patches);
  const hexmesh::PatchSurfaces patches = hexmesh::patch_surfaces(surface.mesh, surface.patches);
  stage.fit = hexmesh::fit_body(hex.mesh, hex.inside.inside, field, bvh, features, &patches,
                                fit_options(options.hex));
  measure(stage, field, surface, bvh, options.hex);
  stage.seconds = watch.seconds();
  stage.peak_rss_mb = peak_rss_mb();
  return stage;
}

void HexFitStage::record(Summary& summary) const {
  const auto& f = fit;
  summary.set("hexfit.elements", f.mesh.hexes());
  summary.set("hexfit.vertices", f.mesh.vertices());
  const Index core = Index(std::count(f.layer.begin(), f.layer.end(), 0));
  summary.set("hexfit.core_elements", core);
  summary.set("hexfit.buffer_elements", f.mesh.hexes() - core);
  summary.set("hexfit.buffer_folded_vertices", f.buffer.inverted_vertices);
  summary.set("hexfit.core_added", f.core.added);
  summary.set("hexfit.core_notches_filled", f.core.notches);
  summary.set("hexfit.core_removed", f.core.removed);
  summary.set("hexfit.core_vertex_defects", f.core.vertex_defects);
  summary.set("hexfit.core_edge_defects", f.core.edge_defects);
  summary.set("hexfit.inverted", stats.inverted);
  summary.set("hexfit.min_scaled_jacobian", stats.min_scaled_jacobian);
  summary.set("hexfit.mean_scaled_jacobian", stats.mean_scaled_jacobian);
  summary.set("hexfit.sj_below_0_2", below[0]);
  summary.set("hexfit.sj_below_0_3", below[1]);
  summary.set("hexfit.sj_below_0_5", below[2]);
  summary.set("hexfit.hausdorff", relative(hausdorff.hausdorff));
  summary.set("hexfit.hausdorff_mesh_to_surface", relative(hausdorff.mesh_to_surface_max));
  summary.set("hexfit.hausdorff_surface_to_mesh", relative(hausdorff.surface_to_mesh_max));
  summary.set("hexfit.hausdorff_absolute", hausdorff.hausdorff);
  const Vec3& w = hausdorff.worst_point;
  summary.set("hexfit.hausdorff_where", std::vector<double>{w[0], w[1], w[2]});
  summary.set("hexfit.hausdorff_where_on", hausdorff.worst_on_mesh ? "mesh" : "surface");
  summary.set("hexfit.volume", volume);
  summary.set("hexfit.surface_volume", surface_volume);
  summary.set("hexfit.volume_error", volume_error());
  summary.set("hexfit.feature_corners", f.boundary.corners);
  summary.set("hexfit.feature_corners_captured", f.boundary.corners_captured);
  summary.set("hexfit.feature_curves", f.boundary.curves);
  summary.set("hexfit.feature_curves_captured", f.boundary.curves_captured);
  summary.set("hexfit.feature_length_missed", f.boundary.missed_length);
  summary.set("hexfit.feature_vertices_released", f.boundary.released_vertices);
  summary.set("hexfit.boundary_vertices_freed", f.boundary.freed_vertices);
  summary.set("hexfit.metric_length_in_range", stats.fraction_in_range);
  summary.set("hexfit.metric_length_short", stats.fraction_short);
  summary.set("hexfit.metric_length_long", stats.fraction_long);
  summary.set("hexfit.untangle_iterations", f.optimize.untangle_iterations);
  summary.set("hexfit.smooth_iterations", f.optimize.smooth_iterations);
  summary.set("hexfit.worst_iterations", f.optimize.worst_iterations);
  summary.set("hexfit.inverted_before_optimisation", f.optimize.inverted_before);
  summary.set("hexfit.optimisation_converged", f.optimize.converged);
  summary.set("hexfit.vertex_updates", f.optimize.vertex_updates);
  summary.set("hexfit.polish_min_scaled_jacobian_before", f.polish.min_sj_before);
  summary.set("hexfit.polish_moves", f.polish.vertex_moves);
  summary.set("hexfit.quality_rounds", f.quality_rounds);
  summary.set("timing.hexfit_core_s", f.core_s);
  summary.set("timing.hexfit_buffer_s", f.buffer_s);
  summary.set("timing.hexfit_projection_s", f.projection_s);
  summary.set("timing.hexfit_optimisation_s", f.optimize_s);
  summary.set("timing.hexfit_measure_s", measure_s);
  summary.set("timing.hexfit_s", seconds);
  summary.set("memory.hexfit_peak_rss_mb", peak_rss_mb);
}

void HexFitStage::log() const {
  const auto& b = fit.boundary;
  log_line("hexfit", std::to_string(fit.mesh.hexes()) + " hexes (" +
                         std::to_string(std::count(fit.layer.begin(), fit.layer.end(), 0)) +
                         " core), " + std::to_string(stats.inverted) +
                         " inverted, scaled Jacobian " + decimals(stats.min_scaled_jacobian) +
                         " min " + decimals(stats.mean_scaled_jacobian) + " mean; Hausdorff " +
                         percent(relative(hausdorff.hausdorff)) + " of the diagonal, volume " +
                         percent(volume_error()) + "; " + std::to_string(b.curves_captured) +
                         " of " + std::to_string(b.curves) + " feature curves captured; " +
                         std::to_string(seconds) + " s");
  if (b.freed_vertices > 0)
    log_line("hexfit", "warning: " + std::to_string(b.freed_vertices) +
                           " boundary vertices left the surface to untangle the hexes around "
                           "them (hexfit.boundary_vertices_freed)");
}

}  // namespace octometric::pipeline
