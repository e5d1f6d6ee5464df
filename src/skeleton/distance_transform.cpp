#include "skeleton/distance_transform.hpp"

#include <cstddef>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

namespace octometric::skeleton {
namespace {

std::vector<std::int64_t> node_half_sizes(const octree::Octree& octree, const CellGraph& graph) {
  std::vector<std::int64_t> h(size_t(graph.size()));
  for (Index n = 0; n < graph.size(); ++n)
    h[size_t(n)] = half_size(octree.tree.leaf(graph.leaf[size_t(n)]).level);
  return h;
}

}  // namespace

std::vector<std::int64_t> chessboard_distance(const octree::Octree& octree,
                                              const CellGraph& graph) {
  constexpr std::int64_t kUnreached = std::numeric_limits<std::int64_t>::max();
  const auto h = node_half_sizes(octree, graph);
  std::vector<std::int64_t> d(size_t(graph.size()), kUnreached);
  std::vector<char> done(size_t(graph.size()), 0);
  using Entry = std::pair<std::int64_t, Index>;  // (δ, node): ties by node id
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  // A node next to an exterior cell j: δ⁰_i + (δ⁰_j + δ_j) = δ⁰_i.
  for (Index n = 0; n < graph.size(); ++n)
    if (graph.touches_exterior[size_t(n)]) {
      d[size_t(n)] = h[size_t(n)];
      queue.emplace(d[size_t(n)], n);
    }
  while (!queue.empty()) {
    const auto [dn, n] = queue.top();
    queue.pop();
    if (done[size_t(n)]) continue;
    done[size_t(n)] = 1;
    for (const Index m : graph.of(n)) {
      if (done[size_t(m)]) continue;
      // The update's own order of additions: δ⁰_m + (δ⁰_n + δ_n).
      const std::int64_t candidate = h[size_t(m)] + (h[size_t(n)] + dn);
      if (candidate < d[size_t(m)]) {
        d[size_t(m)] = candidate;
        queue.emplace(candidate, m);
      }
    }
  }
  return d;
}

std::vector<std::int64_t> chessboard_distance_iterative(const octree::Octree& octree,
                                                        const CellGraph& graph, int& sweeps) {
  const auto h = node_half_sizes(octree, graph);
  const std::ptrdiff_t n = graph.size();
  std::vector<std::int64_t> d = h;
  std::vector<std::int64_t> next(d.size());
  sweeps = 0;
  for (bool changed = true; changed;) {
    changed = false;
    ++sweeps;
#pragma omp parallel for schedule(static) reduction(|| : changed)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      // Exterior neighbours: δ⁰_j + δ_j = 0.
      std::int64_t best =
          graph.touches_exterior[size_t(i)] ? 0 : std::numeric_limits<std::int64_t>::max();
      for (const Index j : graph.of(Index(i))) best = std::min(best, h[size_t(j)] + d[size_t(j)]);
      next[size_t(i)] =
          best == std::numeric_limits<std::int64_t>::max() ? d[size_t(i)] : h[size_t(i)] + best;
      if (next[size_t(i)] != d[size_t(i)]) changed = true;
    }
    d.swap(next);
  }
  return d;
}

}  // namespace octometric::skeleton
