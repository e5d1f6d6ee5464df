#include "pipeline/run_sizing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/log.hpp"
#include "core/stopwatch.hpp"
#include "sizing/lattice.hpp"
#include "sizing/quadros_size_field.hpp"
#include "sizing/zhu_sizes.hpp"

namespace octometric::pipeline {
namespace {

// Smallest finite size over the solid leaves (+∞ if none).
double smallest(const std::vector<double>& size, const octree::Octree& octree) {
  double s = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < size.size(); ++i)
    if (octree.cell_class[i] != octree::CellClass::exterior) s = std::min(s, size[i]);
  return s;
}

void record_zhu(Summary& summary, const std::string& name, const sizing::ZhuSourceReport& r,
                const std::vector<double>& size, const octree::Octree& octree) {
  const std::string k = "sizing." + name + ".";
  summary.set(k + "entities", r.entities);
  summary.set(k + "limit", r.limit);
  summary.set(k + "min_source_size", std::isfinite(r.min_size) ? r.min_size : 0.0);
  summary.set(k + "min_size", std::isfinite(smallest(size, octree)) ? smallest(size, octree) : 0.0);
  summary.set(k + "sources_s", r.sources_s);
  summary.set(k + "radiate_s", r.radiate_s);
}

}  // namespace

std::vector<metric::SizeSource> run_sizing_stage(const SurfaceStage& surface,
                                                 const OctreeStage& octree,
                                                 const SkeletonStage& skeleton,
                                                 const PipelineOptions& options, Summary& summary) {
  std::vector<metric::SizeSource> sources;
  const auto& o = options.sizing;
  if (!o.any()) return sources;
  Stopwatch watch;
  const auto& tree = octree.octree;
  const sizing::Lattice lattice = sizing::make_lattice(tree);
  summary.set("sizing.lattice_s", watch.seconds());
  const sizing::ZhuInputs inputs{surface.split.mesh, surface.surface.patches.tri2patch,
                                 surface.curvature,  tree.h_max,
                                 octree.bvh.get(),   tree.h_min};
  if (!o.zhu.fixed.empty()) {
    sizing::ZhuSourceReport r;
    auto size = sizing::fixed_size_field(lattice, inputs, o.zhu, &r);
    record_zhu(summary, "fixed", r, size, tree);
    sources.push_back({metric::Provenance::fixed, std::move(size)});
  }
  if (o.zhu.curvature) {
    sizing::ZhuSourceReport r;
    auto size = sizing::curvature_size_field(lattice, inputs, o.zhu, &r);
    record_zhu(summary, "curvature", r, size, tree);
    sources.push_back({metric::Provenance::curvature, std::move(size)});
  }
  if (o.zhu.proximity) {
    sizing::ZhuSourceReport r;
    auto size = sizing::proximity_size_field(lattice, inputs, o.zhu, &r);
    record_zhu(summary, "proximity", r, size, tree);
    summary.set("sizing.proximity.rays", r.rays);
    summary.set("sizing.proximity.facets", r.facets);
    summary.set("sizing.proximity.hits", r.hits);
    summary.set("sizing.proximity.edge_sources", r.edge_sources);
    sources.push_back({metric::Provenance::proximity, std::move(size)});
  }
  if (o.quadros_on()) {
    const sizing::QuadrosGeometry geometry{tree,
                                           skeleton.skeleton,
                                           surface.surface.mesh,
                                           surface.surface.features,
                                           surface.split.mesh,
                                           surface.curvature};
    sizing::QuadrosReport r;
    auto size = sizing::quadros_size_field(geometry, o.quadros, r, &lattice);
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
    sources.push_back({metric::Provenance::skeleton_source, std::move(size)});
  }
  summary.set("timing.sizing_s", watch.seconds());
  log_line("sizing", std::to_string(sources.size()) + " size source(s) in " +
                         std::to_string(watch.seconds()) + " s");
  return sources;
}

}  // namespace octometric::pipeline
