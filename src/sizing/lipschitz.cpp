#include "sizing/lipschitz.hpp"

#include <algorithm>
#include <queue>
#include <utility>

#include "core/assert.hpp"
#include "core/stopwatch.hpp"

namespace octometric::sizing {
namespace {

// The bound of one pair as both the check and the front compute it: with the same
// operands in the same order, a front that left s_j ≤ s_i + step passes the check exactly.
inline bool above(double hi, double lo, double step) {
  return hi > lo + step;
}

std::vector<double> steps(const LatticeGraph& graph, double alpha) {
  std::vector<double> out(graph.length.size());
  for (size_t e = 0; e < out.size(); ++e) out[e] = alpha * graph.length[e];
  return out;
}

Index count_violations(const LatticeGraph& graph, const std::vector<double>& size,
                       const std::vector<double>& step, double* worst_ratio) {
  const auto n = std::int64_t(graph.pairs.size());
  Index count = 0;
  double worst = 0;
#pragma omp parallel for schedule(static) reduction(+ : count) reduction(max : worst)
  for (std::int64_t e = 0; e < n; ++e) {
    const auto [i, j] = graph.pairs[size_t(e)];
    const double a = size[size_t(i)], b = size[size_t(j)];
    const double hi = std::max(a, b), lo = std::min(a, b);
    if (above(hi, lo, step[size_t(e)])) ++count;
    if (worst_ratio) worst = std::max(worst, (hi - lo) / step[size_t(e)]);
  }
  if (worst_ratio) *worst_ratio = worst;
  return count;
}

bool has_neighbours(const LatticeGraph& g, Index n) {
  return g.offset[size_t(n) + 1] > g.offset[size_t(n)];
}

void median_sweep(const LatticeGraph& g, const std::vector<double>& in, std::vector<double>& out) {
  const Index n = g.size();
#pragma omp parallel
  {
    std::vector<double> values;
#pragma omp for schedule(static)
    for (Index v = 0; v < n; ++v) {
      if (!has_neighbours(g, v)) continue;
      values.assign(1, in[size_t(v)]);
      for (Index k = g.offset[size_t(v)]; k < g.offset[size_t(v) + 1]; ++k)
        values.push_back(in[size_t(g.neighbour[size_t(k)])]);
      // The lower median: on an even count the smaller middle value, respecting small sizes.
      const auto mid = values.begin() + std::ptrdiff_t((values.size() - 1) / 2);
      std::nth_element(values.begin(), mid, values.end());
      out[size_t(v)] = *mid;
    }
  }
}

void mean_sweep(const LatticeGraph& g, const std::vector<double>& in, std::vector<double>& out) {
  const Index n = g.size();
#pragma omp parallel for schedule(static)
  for (Index v = 0; v < n; ++v) {
    if (!has_neighbours(g, v)) continue;
    double sum = 0;
    for (Index k = g.offset[size_t(v)]; k < g.offset[size_t(v) + 1]; ++k)
      sum += in[size_t(g.neighbour[size_t(k)])];
    const double mean = sum / double(g.offset[size_t(v) + 1] - g.offset[size_t(v)]);
    out[size_t(v)] = std::min(in[size_t(v)], mean);
  }
}

Index front(const LatticeGraph& g, std::vector<double>& size, const std::vector<double>& step) {
  using Entry = std::pair<double, Index>;  // (size, leaf): ties broken by leaf id
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  const Index n = g.size();
  for (Index v = 0; v < n; ++v)
    if (has_neighbours(g, v)) queue.emplace(size[size_t(v)], v);
  std::vector<char> lowered(size_t(n), 0);
  while (!queue.empty()) {
    const auto [s, v] = queue.top();
    queue.pop();
    if (s != size[size_t(v)]) continue;  // stale entry
    for (Index k = g.offset[size_t(v)]; k < g.offset[size_t(v) + 1]; ++k) {
      const Index w = g.neighbour[size_t(k)];
      const double bound = s + step[size_t(g.pair_of[size_t(k)])];
      if (bound < size[size_t(w)]) {
        size[size_t(w)] = bound;
        lowered[size_t(w)] = 1;
        queue.emplace(bound, w);
      }
    }
  }
  Index count = 0;
  for (const char c : lowered) count += c;
  return count;
}

}  // namespace

LatticeGraph solid_graph(const Lattice& lattice) {
  LatticeGraph g;
  const size_t n = lattice.point.size();
  for (const auto& [i, j] : lattice.pairs)
    if (lattice.solid[size_t(i)] && lattice.solid[size_t(j)]) {
      g.pairs.emplace_back(i, j);
      g.length.push_back((lattice.point[size_t(i)] - lattice.point[size_t(j)]).norm());
    }
  g.offset.assign(n + 1, 0);
  for (const auto& [i, j] : g.pairs) {
    ++g.offset[size_t(i) + 1];
    ++g.offset[size_t(j) + 1];
  }
  for (size_t v = 0; v < n; ++v) g.offset[v + 1] += g.offset[v];
  g.neighbour.resize(size_t(g.offset[n]));
  g.pair_of.resize(g.neighbour.size());
  std::vector<Index> fill(g.offset.begin(), g.offset.end() - 1);
  // Pairs are sorted, so each leaf's list comes out ascending: first the pairs (i, v) with
  // i < v, then the pairs (v, j). The mean sweep sums in this fixed order.
  for (size_t e = 0; e < g.pairs.size(); ++e) {
    const auto [i, j] = g.pairs[e];
    g.neighbour[size_t(fill[size_t(i)])] = j;
    g.pair_of[size_t(fill[size_t(i)]++)] = Index(e);
    g.neighbour[size_t(fill[size_t(j)])] = i;
    g.pair_of[size_t(fill[size_t(j)]++)] = Index(e);
  }
  return g;
}

Index count_lipschitz_violations(const LatticeGraph& graph, const std::vector<double>& size,
                                 double alpha, double* worst_ratio) {
  return count_violations(graph, size, steps(graph, alpha), worst_ratio);
}

Index lipschitz_front(const LatticeGraph& graph, std::vector<double>& size, double alpha) {
  return front(graph, size, steps(graph, alpha));
}

LipschitzReport make_lipschitz(const Lattice& lattice, std::vector<double>& size, double alpha,
                               const FilterSchedule& schedule, const LatticeGraph* graph) {
  OM_ASSERT(size.size() == lattice.point.size(), "make_lipschitz: one size per leaf");
  OM_ASSERT(alpha > 0, "make_lipschitz: α must be > 0");
  Stopwatch watch;
  LatticeGraph own;
  if (!graph) {
    own = solid_graph(lattice);
    graph = &own;
  }
  const LatticeGraph& g = *graph;
  LipschitzReport report;
  report.pairs = Index(g.pairs.size());
  const std::vector<double> step = steps(g, alpha);
  Index violations = count_violations(g, size, step, &report.worst_ratio_before);
  report.violations_before = violations;
  if (violations == 0) {
    report.seconds = watch.seconds();
    return report;
  }
  const std::vector<double> input = size;
  std::vector<double> other = size;
  auto sweep = [&](auto&& filter) {
    filter(g, size, other);
    size.swap(other);
    // Leaves the filter skipped (no solid neighbour) keep their value in both buffers.
    ++report.sweeps;
  };
  while (violations > 0 && report.rounds < schedule.max_rounds) {
    if (report.rounds == 0)
      for (int k = 0; k < schedule.median_passes; ++k) sweep(median_sweep);
    for (int k = 0; k < schedule.mean_sweeps; ++k) sweep(mean_sweep);
    ++report.rounds;
    violations = count_violations(g, size, step, nullptr);
  }
  report.violations_after_filters = violations;
  if (violations > 0) {
    report.exact_step = true;
    report.exact_lowered = front(g, size, step);
    violations = count_violations(g, size, step, nullptr);
  }
  report.violations_after = violations;
  OM_ASSERT(violations == 0, "make_lipschitz: the min-plus front left a pair above the bound");
  double sum = 0;
  Index count = 0;
  for (Index v = 0; v < g.size(); ++v) {
    if (!has_neighbours(g, v)) continue;
    const double drop = (input[size_t(v)] - size[size_t(v)]) / input[size_t(v)];
    sum += drop;
    report.largest_drop = std::max(report.largest_drop, drop);
    ++count;
  }
  report.mean_drop = count > 0 ? sum / count : 0.0;
  report.seconds = watch.seconds();
  return report;
}

}  // namespace octometric::sizing
