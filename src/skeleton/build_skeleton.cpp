#include "skeleton/build_skeleton.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "skeleton/cell_graph.hpp"
#include "skeleton/distance_transform.hpp"
#include "skeleton/medial_cells.hpp"

namespace octometric::skeleton {

namespace {

// δ of the solid's graph nodes, in half-units and in world units.
struct Distances {
  std::vector<std::int64_t> delta;
  std::vector<double> world;
};

// Chessboard distance transform (Tchon §2.3): δ per node, and in world units per leaf.
Distances world_distances(const octree::Octree& octree, const CellGraph& graph, Skeleton& out) {
  const size_t leaves = size_t(octree.tree.size());
  Distances d;
  d.delta = chessboard_distance(octree, graph);
  const double half_unit = octree.frame.unit() / 2;
  d.world.resize(size_t(graph.size()));
  for (Index n = 0; n < graph.size(); ++n) {
    if (d.delta[size_t(n)] == std::numeric_limits<std::int64_t>::max())
      throw InternalError("skeleton: a cell of the solid is not reached from the exterior");
    d.world[size_t(n)] = double(d.delta[size_t(n)]) * half_unit;
  }
  out.delta.assign(leaves, 0.0);
  for (Index n = 0; n < graph.size(); ++n)
    out.delta[size_t(graph.leaf[size_t(n)])] = d.world[size_t(n)];
  return d;
}

// One maximal cell's τ estimate (Tchon §4.2; options.thickness_from: 2δ, centre or euclidean).
double cell_thickness(ThicknessFrom from, double delta_world, const CellWitness& w) {
  double tau = 0;
  switch (from) {
    case ThicknessFrom::chessboard:
      tau = 2 * delta_world;
      break;
    case ThicknessFrom::centre:
      tau = 2 * w.centre_distance;
      break;
    case ThicknessFrom::euclidean:
      tau = euclidean_thickness(w);
      break;
  }
  return tau;
}

// Per graph node, NaN elsewhere: τ at the kept maximal cells (Dirichlet), at all maximal ones.
struct CellValues {
  std::vector<double> dirichlet, maximal;
};

// Maximal cells, separation angles, τ estimates, pruning below prune_angle (Tchon §2.3, §3.3).
CellValues skeleton_cells(const octree::Octree& octree, const spatial::TriangleBVH& bvh,
                          const Options& options, const CellGraph& graph, const Distances& d,
                          Skeleton& out, SkeletonReport& report) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const size_t leaves = size_t(octree.tree.size());
  const std::vector<Index> maximal = maximal_cells(octree, graph, d.delta);
  out.cells.reserve(maximal.size());
  for (const Index n : maximal) out.cells.push_back(graph.leaf[size_t(n)]);
  Stopwatch witness_watch;
  const auto witness = witness_cells(octree, bvh, out.cells);
  report.witness_s = witness_watch.seconds();
  out.flag.assign(leaves, SkeletonFlag::none);
  out.angle.resize(maximal.size());
  out.cell_thickness.resize(maximal.size());
  CellValues v;
  v.dirichlet.assign(size_t(graph.size()), kNaN);
  v.maximal = v.dirichlet;
  for (size_t k = 0; k < maximal.size(); ++k) {
    const Index n = maximal[k];
    const auto& w = witness[k];
    out.angle[k] = w.angle;
    const double tau = cell_thickness(options.thickness_from, d.world[size_t(n)], w);
    out.cell_thickness[k] = tau;
    v.maximal[size_t(n)] = tau;
    const bool kept = w.angle >= options.prune_angle;
    out.flag[size_t(out.cells[k])] = kept ? SkeletonFlag::kept : SkeletonFlag::pruned;
    if (kept)
      v.dirichlet[size_t(n)] = tau;
    else
      ++report.pruned;
  }
  report.cells = Index(maximal.size());
  return v;
}

// Thickness τ per leaf (Tchon Eq. 2, §4.2): assembled and solved from the Dirichlet cells.
void diffuse_thickness(const octree::Octree& octree, const Options& options, const CellGraph& graph,
                       const CellValues& v, const Distances& d, Skeleton& out,
                       SkeletonReport& report) {
  const size_t leaves = size_t(octree.tree.size());
  Stopwatch watch;
  const ThicknessSystem system = assemble_thickness(octree, graph, v.dirichlet, v.maximal, d.world);
  report.components = system.components;
  report.reinstated_components = system.reinstated_components;
  report.uniform_components = system.uniform_components;
  report.unknowns = system.rows;
  report.assemble_s = watch.seconds();
  const std::vector<double> tau =
      solve_thickness(graph, system, options.solver_tolerance, report.solve);
  report.solve_s = watch.seconds() - report.assemble_s;
  out.thickness.assign(leaves, 0.0);
  for (Index n = 0; n < graph.size(); ++n)
    out.thickness[size_t(graph.leaf[size_t(n)])] = tau[size_t(n)];
  report.thickness_s = watch.seconds();
}

}  // namespace

Skeleton build_skeleton(const octree::Octree& octree, const spatial::TriangleBVH& bvh,
                        const Options& options, SkeletonReport& report) {
  options.validate();
  report = {};
  Skeleton out;

  // The cell graph: the solid's leaves and their vertex neighbours.
  Stopwatch watch;
  out.graph = build_cell_graph(octree);
  const CellGraph& graph = out.graph;
  report.nodes = graph.size();
  report.graph_s = watch.seconds();

  watch.restart();
  const Distances d = world_distances(octree, graph, out);
  report.distance_s = watch.seconds();

  watch.restart();
  const CellValues values = skeleton_cells(octree, bvh, options, graph, d, out, report);
  report.skeleton_s = watch.seconds();

  diffuse_thickness(octree, options, graph, values, d, out, report);
  return out;
}

}  // namespace octometric::skeleton
