#include "pipeline/sizing_stage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/log.hpp"
#include "core/stopwatch.hpp"
#include "sizing/lattice.hpp"

namespace octometric::pipeline {
namespace {

// Smallest finite size over the solid leaves (0 if none).
double smallest(const std::vector<double>& size, const octree::Octree& octree) {
  double s = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < size.size(); ++i)
    if (octree.cell_class[i] != octree::CellClass::exterior) s = std::min(s, size[i]);
  return std::isfinite(s) ? s : 0.0;
}

using ZhuField = std::vector<double> (*)(const sizing::Lattice&, const sizing::ZhuInputs&,
                                         const sizing::ZhuOptions&, sizing::ZhuSourceReport*);

void add_zhu(SizingStage& stage, const char* name, metric::Provenance provenance, ZhuField field,
             const sizing::Lattice& lattice, const sizing::ZhuInputs& inputs,
             const sizing::ZhuOptions& options, const octree::Octree& tree) {
  SizingStage::Zhu z{name, {}, 0};
  auto size = field(lattice, inputs, options, &z.report);
  z.min_size = smallest(size, tree);
  stage.zhu.push_back(std::move(z));
  stage.sources.push_back({provenance, std::move(size)});
}

void record_zhu(Summary& summary, const SizingStage::Zhu& z) {
  const std::string k = "sizing." + z.name + ".";
  const auto& r = z.report;
  summary.set(k + "entities", r.entities);
  summary.set(k + "limit", r.limit);
  summary.set(k + "min_source_size", std::isfinite(r.min_size) ? r.min_size : 0.0);
  summary.set(k + "min_size", z.min_size);
  summary.set(k + "sources_s", r.sources_s);
  summary.set(k + "radiate_s", r.radiate_s);
  if (z.name != "proximity") return;
  summary.set("sizing.proximity.rays", r.rays);
  summary.set("sizing.proximity.facets", r.facets);
  summary.set("sizing.proximity.hits", r.hits);
  summary.set("sizing.proximity.edge_sources", r.edge_sources);
}

void record_quadros(Summary& summary, const sizing::QuadrosReport& r) {
  const std::string k = "sizing.quadros.";
  for (int t = 0; t < sizing::kSourceTypes; ++t)
    summary.set(k + "sources." + sizing::to_string(sizing::SourceType(t)), r.sources[size_t(t)]);
  summary.set(k + "curves", r.curves);
  summary.set(k + "d_min", r.bounds.d_min);
  summary.set(k + "d_max", r.bounds.d_max);
  summary.set(k + "min_size", r.min_size);
  summary.set(k + "max_size", r.max_size);
  summary.set(k + "uncovered_filled", r.interpolation.filled);
  summary.set(k + "uncovered_defaulted", r.interpolation.defaulted);
  summary.set(k + "lipschitz.pairs", r.lipschitz.pairs);
  summary.set(k + "lipschitz.violations_before", r.lipschitz.violations_before);
  summary.set(k + "lipschitz.rounds", r.lipschitz.rounds);
  summary.set(k + "lipschitz.violations_after_filters", r.lipschitz.violations_after_filters);
  summary.set(k + "lipschitz.exact_step", r.lipschitz.exact_step);
  summary.set(k + "lipschitz.violations_after", r.lipschitz.violations_after);
  summary.set(k + "sources_s", r.sources_s);
  summary.set(k + "interpolate_s", r.interpolate_s);
  summary.set(k + "lipschitz_s", r.lipschitz_s);
}

}  // namespace

SizingStage run_sizing_stage(const SurfaceStage& surface, const OctreeStage& octree,
                             const spatial::TriangleBVH& bvh, const SkeletonStage& skeleton,
                             const PipelineOptions& options) {
  SizingStage stage;
  const auto& o = options.sizing;
  if (!o.any()) return stage;
  stage.on = true;
  Stopwatch watch;
  const auto& tree = octree.octree;
  const sizing::Lattice lattice = sizing::make_lattice(tree);
  stage.lattice_s = watch.seconds();
  const sizing::ZhuInputs inputs{
      surface.split.mesh, surface.surface.patches.tri2patch, surface.curvature, tree.h_max, &bvh,
      tree.h_min};
  if (!o.zhu.fixed.empty())
    add_zhu(stage, "fixed", metric::Provenance::fixed, sizing::fixed_size_field, lattice, inputs,
            o.zhu, tree);
  if (o.zhu.curvature)
    add_zhu(stage, "curvature", metric::Provenance::curvature, sizing::curvature_size_field,
            lattice, inputs, o.zhu, tree);
  if (o.zhu.proximity)
    add_zhu(stage, "proximity", metric::Provenance::proximity, sizing::proximity_size_field,
            lattice, inputs, o.zhu, tree);
  if (o.quadros_on()) {
    const sizing::QuadrosGeometry geometry{tree,
                                           skeleton.skeleton,
                                           surface.surface.mesh,
                                           surface.surface.features,
                                           surface.split.mesh,
                                           surface.curvature};
    stage.quadros.emplace();
    auto size = sizing::quadros_size_field(geometry, o.quadros, *stage.quadros, &lattice);
    stage.sources.push_back({metric::Provenance::skeleton_source, std::move(size)});
  }
  stage.seconds = watch.seconds();
  return stage;
}

void SizingStage::record(Summary& summary) const {
  if (!on) return;
  summary.set("sizing.lattice_s", lattice_s);
  for (const auto& z : zhu) record_zhu(summary, z);
  if (quadros) record_quadros(summary, *quadros);
  summary.set("timing.sizing_s", seconds);
}

void SizingStage::log() const {
  if (!on) return;
  log_line("sizing",
           std::to_string(sources.size()) + " size source(s) in " + std::to_string(seconds) + " s");
}

}  // namespace octometric::pipeline
