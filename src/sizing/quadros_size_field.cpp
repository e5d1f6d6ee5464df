#include "sizing/quadros_size_field.hpp"

#include <algorithm>
#include <limits>

#include "core/stopwatch.hpp"

namespace octometric::sizing {

FilterSchedule filter_schedule(const QuadrosOptions& options) {
  return {options.median_passes, options.mean_sweeps, options.max_filter_rounds};
}

std::vector<double> quadros_size_field(const QuadrosGeometry& geometry,
                                       const QuadrosOptions& options, QuadrosReport& report,
                                       const Lattice* lattice) {
  options.validate();
  report = {};
  Stopwatch total, watch;
  report.bounds = resolve_bounds(options, geometry.octree);
  Lattice own;
  if (!lattice) {
    own = make_lattice(geometry.octree);
    lattice = &own;
  }
  const LatticeGraph graph = solid_graph(*lattice);
  report.lattice_s = watch.seconds();

  watch.restart();
  std::vector<SourcePoint> sources;
  auto add = [&](std::vector<SourcePoint> more, SourceType t) {
    report.sources[size_t(t)] = Index(more.size());
    sources.insert(sources.end(), more.begin(), more.end());
  };
  if (options.skeleton_sources)
    add(skeleton_sources(geometry.octree, geometry.skeleton, options, report.bounds),
        SourceType::skeleton);
  if (options.curvature_sources)
    add(curvature_sources(geometry.split, geometry.curvature, options, report.bounds),
        SourceType::curvature);
  if (options.curve_sources)
    add(curve_sources(geometry.mesh, geometry.features, options, report.bounds, &report.curves),
        SourceType::curve);
  report.sources_s = watch.seconds();

  std::vector<double> size =
      interpolate_sources(*lattice, sources, options, report.bounds, report.interpolation, &graph);
  report.interpolate_s = report.interpolation.seconds;

  report.lipschitz =
      make_lipschitz(*lattice, size, options.lipschitz, filter_schedule(options), &graph);
  report.lipschitz_s = report.lipschitz.seconds;

  report.min_size = std::numeric_limits<double>::infinity();
  report.max_size = 0;
  for (size_t i = 0; i < size.size(); ++i)
    if (lattice->solid[i]) {
      report.min_size = std::min(report.min_size, size[i]);
      report.max_size = std::max(report.max_size, size[i]);
    }
  if (report.max_size == 0) report.min_size = 0;
  report.total_s = total.seconds();
  return size;
}

}  // namespace octometric::sizing
