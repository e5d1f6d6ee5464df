#include "octree/build_octree.hpp"

#include "surface/topology.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/assert.hpp"
#include "core/error.hpp"
#include "core/memory.hpp"
#include "core/stopwatch.hpp"
#include "octree/build_steps.hpp"

namespace octometric::octree {

std::int64_t leaf_budget(const Options& options) {
  constexpr std::int64_t kMax = std::numeric_limits<Index>::max();
  if (options.max_leaves > 0) return std::min(options.max_leaves, kMax);
  const double mb = physical_memory_mb();
  if (!(mb > 0)) return std::int64_t(1) << 24;
  const double leaves = 0.5 * mb * 1024.0 * 1024.0 / kBytesPerLeaf;
  return std::max<std::int64_t>(1, std::int64_t(std::min(leaves, double(kMax))));
}

namespace {

// Options resolved against the surface: sizes default relative to the diagonal, and
// whichever of h_min / h_max is defaulted gives way to the other one.
Octree resolve(const Box3& bounds, const Options& options) {
  Octree out;
  const double diagonal = bounds.diagonal();
  out.h_min = options.h_min > 0 ? options.h_min : diagonal / 512;
  out.h_max = options.h_max > 0 ? options.h_max : diagonal / 8;
  if (options.h_max == 0) out.h_max = std::max(out.h_max, out.h_min);
  if (options.h_min == 0) out.h_min = std::min(out.h_min, out.h_max);
  out.frame = Frame::around(bounds, options.padding);
  out.finest_level = std::min(out.frame.level_for_size(out.h_min), kMaxLevel);
  if (options.max_level > 0) out.finest_level = std::min(out.finest_level, options.max_level);
  out.coarsest_level = std::min(out.frame.level_for_size(out.h_max), out.finest_level);
  return out;
}

void check_budget(Index leaves, Index marked, std::int64_t budget, const char* pass) {
  const std::int64_t would = std::int64_t(leaves) + 7 * std::int64_t(marked);
  if (would > budget)
    throw ResourceLimit(std::string("octree: ") + pass + " refinement of " +
                        std::to_string(marked) + " leaves would reach " + std::to_string(would) +
                        " leaves, over the budget of " + std::to_string(budget) +
                        " (raise --octree.max-leaves or --octree.h-min)");
}

Index count_marked(const std::vector<char>& mark) {
  return Index(std::count(mark.begin(), mark.end(), char(1)));
}

std::vector<Index> marked_leaves(const std::vector<char>& mark) {
  std::vector<Index> out;
  for (size_t i = 0; i < mark.size(); ++i)
    if (mark[i]) out.push_back(Index(i));
  return out;
}

bool was_refined(const LeafRemap& remap, Index old) {
  return remap.old2new[size_t(old) + 1] - remap.old2new[size_t(old)] > 1;
}

// Adds to `mark` the boundary vertex-neighbours j of the leaves `from` that are coarser
// than the finest level and pass `accept(from_leaf, j)` (paper step 2b / 4b). Only the
// neighbours of `from` are added, not theirs in turn.
template <typename Accept>
void grow_marks(const LinearOctree& tree, const std::vector<char>& boundary,
                const std::vector<Index>& from, int finest_level, Accept accept,
                std::vector<char>& mark) {
  const detail::Adjacency adj = detail::leaf_neighbours(tree, from, Connectivity::face_edge_vertex);
  for (size_t k = 0; k < from.size(); ++k)
    for (const Index j : adj.of(k))
      if (boundary[size_t(j)] && tree.leaf(j).level < finest_level && accept(from[k], j))
        mark[size_t(j)] = 1;
}

// One refinement pass and what follows it: the budget check, the refinement of the
// marked leaves, optionally the 2:1 face balance, then the boundary flags carried over.
// Holds the state the passes share; times the balance and the classification.
struct Refiner {
  LinearOctree& tree;
  const Frame& frame;
  const spatial::TriangleBVH& bvh;
  OctreeReport& report;
  std::vector<char> boundary = std::vector<char>(1, 1);  // the root meets the surface (step 1)

  LeafRemap refine(const std::vector<char>& mark, const char* pass, bool balance) {
    check_budget(tree.size(), count_marked(mark), report.max_leaves, pass);
    LeafRemap remap = tree.refine(mark);
    if (balance) {
      Stopwatch b;
      remap = compose(remap, tree.balance(Connectivity::face));
      report.balance_s += b.seconds();
    }
    Stopwatch c;
    boundary = detail::follow_boundary(tree, frame, bvh, remap, boundary);
    report.classify_s += c.seconds();
    return remap;
  }
};

// Curvature refinement (Tchon §3.2 step 2): leaves larger than the target size of a
// triangle they interfere with, grown by their boundary vertex-neighbours not finer than
// them, refined and balanced until nothing is marked. Only leaves created by the last
// pass can newly ask for refinement: the test depends on the leaf's box alone.
void refine_for_curvature(const detail::TargetSizeQuery& query, int finest, Refiner& r) {
  LinearOctree& tree = r.tree;
  std::vector<char> candidate(size_t(tree.size()), 1);
  for (;;) {
    const Index n = tree.size();
    std::vector<char> mark(size_t(n), 0);
#pragma omp parallel for schedule(dynamic, 64) if (n > 1024)
    for (Index i = 0; i < n; ++i) {
      const Octant& o = tree.leaf(i);
      if (candidate[size_t(i)] && o.level < finest &&
          query.any_target_below(r.frame.cell_box(o), r.frame.cell_size(o.level)))
        mark[size_t(i)] = 1;
    }
    // Grown by boundary vertex-neighbours that are not finer than the marked leaf:
    // refining an already finer neighbour would not smooth the gradation (the point of
    // the growth) but push a ring of cells one level below what curvature asks for.
    std::vector<char> grown = mark;
    grow_marks(
        tree, r.boundary, marked_leaves(mark), finest,
        [&](Index from, Index j) { return tree.leaf(j).level <= tree.leaf(from).level; }, grown);
    if (count_marked(grown) == 0) break;
    ++r.report.curvature_passes;
    const LeafRemap remap = r.refine(grown, "curvature", true);
    candidate.assign(size_t(tree.size()), 0);
    for (Index i = 0; i < tree.size(); ++i)
      candidate[size_t(i)] = char(was_refined(remap, remap.new2old[size_t(i)]));
  }
}

// Boundary leaves below the finest level that fail the separation test (Tchon §3.2
// step 4) are marked in `mark` and listed in `failing`; returns how many failing ones
// are at the finest level already.
Index mark_failing(const LinearOctree& tree, const std::vector<char>& boundary,
                   const std::vector<char>& passed, int finest, std::vector<char>& mark,
                   std::vector<Index>& failing) {
  Index unresolved = 0;
  for (Index i = 0; i < tree.size(); ++i) {
    if (!boundary[size_t(i)] || passed[size_t(i)]) continue;
    if (tree.leaf(i).level < finest) {
      mark[size_t(i)] = 1;
      failing.push_back(i);
    } else {
      ++unresolved;
    }
  }
  return unresolved;
}

// Separation refinement (Tchon §3.2 step 4): failing boundary leaves and all their
// boundary vertex-neighbours refined, the tree rebalanced and reclassified, until every
// boundary leaf passes or is at the finest level. Results are carried across
// iterations: only leaves near a change are tested again.
void refine_for_separation(bool watertight, Octree& out, Refiner& r) {
  LinearOctree& tree = r.tree;
  OctreeReport& report = r.report;
  const int finest = out.finest_level;
  std::vector<char> passed(size_t(tree.size()), 0), stale(size_t(tree.size()), 1);
  for (;;) {
    std::vector<Index> tested;
    for (Index i = 0; i < tree.size(); ++i)
      if (r.boundary[size_t(i)] && stale[size_t(i)]) tested.push_back(i);
    const std::vector<char> pass = detail::separation_flags(tree, out.cell_class, tested);
    for (size_t k = 0; k < tested.size(); ++k) passed[size_t(tested[k])] = pass[k];
    std::vector<char> mark(size_t(tree.size()), 0);
    std::vector<Index> failing;
    const Index unresolved = mark_failing(tree, r.boundary, passed, finest, mark, failing);
    if (failing.empty()) {
      report.separation_unresolved = unresolved;
      break;
    }
    grow_marks(
        tree, r.boundary, failing, finest, [](Index, Index) { return true; }, mark);
    ++report.separation_iterations;
    report.separation_refined_per_iteration.push_back(count_marked(mark));
    const LeafRemap remap = r.refine(mark, "separation", true);
    std::vector<std::uint8_t> flag = follow(remap, out.separation_refined);
    for (size_t i = 0; i < flag.size(); ++i)
      if (mark[size_t(remap.new2old[i])]) flag[i] = 1;
    out.separation_refined = std::move(flag);
    // Leaves that were not boundary keep their class; new non-boundary leaves whose
    // component holds none of those get a winding-number vote.
    Stopwatch c;
    const std::vector<CellClass> prior = follow(remap, out.cell_class);
    out.cell_class = detail::classify_leaves(tree, r.frame, r.bvh, r.boundary, prior, watertight);
    report.classify_s += c.seconds();
    std::vector<char> changed(size_t(tree.size()));
    for (Index i = 0; i < tree.size(); ++i)
      changed[size_t(i)] = char(was_refined(remap, remap.new2old[size_t(i)]) ||
                                out.cell_class[size_t(i)] != prior[size_t(i)]);
    passed = follow(remap, passed);
    stale = detail::separation_stale(tree, out.cell_class, changed);
  }
}

}  // namespace

Octree build_octree(const spatial::TriangleBVH& bvh, const std::vector<double>& target_size,
                    const Options& options, OctreeReport& report) {
  options.validate();
  OM_ASSERT(Index(target_size.size()) == bvh.mesh().num_triangles(),
            "build_octree: one target size per triangle expected");
  report = OctreeReport{};
  report.max_leaves = leaf_budget(options);
  Octree out = resolve(bvh.bounds(), options);
  LinearOctree& tree = out.tree;

  // The caller's targets are clamped to the resolved sizes (NaN asks for nothing).
  std::vector<double> target(target_size.size());
  for (size_t f = 0; f < target.size(); ++f)
    target[f] =
        std::isnan(target_size[f]) ? out.h_max : std::clamp(target_size[f], out.h_min, out.h_max);
  const detail::TargetSizeQuery query(bvh, target);

  const surface::TopologyReport topology = surface::analyze_topology(bvh.mesh());
  const bool watertight = topology.open_edges == 0 && topology.nonmanifold_edges == 0;
  Refiner refiner{tree, out.frame, bvh, report};
  Stopwatch watch;

  // Uniform grid of h_max cells.
  while (tree.leaf(0).level < out.coarsest_level)
    refiner.refine(std::vector<char>(size_t(tree.size()), 1), "uniform", false);

  refine_for_curvature(query, out.finest_level, refiner);
  report.curvature_s = watch.seconds() - report.balance_s - report.classify_s;

  // Classification (step 3).
  Stopwatch c;
  out.cell_class = detail::classify_leaves(tree, out.frame, bvh, refiner.boundary, {}, watertight);
  report.classify_s += c.seconds();
  out.separation_refined.assign(size_t(tree.size()), 0);

  if (options.separation) {
    watch.restart();
    const double balance0 = report.balance_s, classify0 = report.classify_s;
    refine_for_separation(watertight, out, refiner);
    report.separation_s =
        watch.seconds() - (report.balance_s - balance0) - (report.classify_s - classify0);
  }
  report.separation_refined = Index(
      std::count(out.separation_refined.begin(), out.separation_refined.end(), std::uint8_t(1)));
  return out;
}

}  // namespace octometric::octree
