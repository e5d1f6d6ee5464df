#include "sizing/interpolate_sources.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/assert.hpp"
#include "core/stopwatch.hpp"

namespace octometric::sizing {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Eq. 12 in one pass: Σ f_i (W_i_dist + W_i_size) / 2 = (Σ f_i d_i⁻² / Σ d_j⁻² +
// Σ f_i f_i⁻² / Σ f_j⁻²) / 2. Sources closer than kZero (squared distance below 1e-300,
// where d⁻² would overflow) are at the point: they share the whole distance weight.
struct Eq12Sums {
  static constexpr double kZero = 1e-300;
  double w_dist = 0, f_dist = 0;  // Σ d⁻², Σ f d⁻² (over sources away from the point)
  double w_size = 0, f_size = 0;  // Σ f⁻², Σ f f⁻²
  double f_zero = 0;              // Σ f over sources at the point
  std::int64_t zero = 0, count = 0;

  void add(double f, double d2) {
    ++count;
    if (d2 < kZero) {
      ++zero;
      f_zero += f;
    } else {
      w_dist += 1 / d2;
      f_dist += f / d2;
    }
    const double wf = 1 / (f * f);
    w_size += wf;
    f_size += f * wf;
  }
  double size() const {
    const double by_dist = zero > 0 ? f_zero / double(zero) : f_dist / w_dist;
    return (by_dist + f_size / w_size) / 2;
  }
};

// Bounding-volume tree over the scope balls of a range of sources: each node holds the
// box of its balls, each leaf up to kLeafSize sources. A query returns exactly the
// sources whose ball contains the point, in ascending source order.
class ScopeTree {
 public:
  ScopeTree(const std::vector<SourcePoint>& sources, Index begin, Index end)
      : sources_(sources), order_(size_t(end - begin)) {
    std::iota(order_.begin(), order_.end(), begin);
    if (!order_.empty()) build(0, Index(order_.size()));
  }

  bool empty() const { return order_.empty(); }

  /// Calls visit(source index) for every source whose ball contains p (|p − c|² ≤ scope²),
  /// in a fixed order (the tree's), the same for every thread and every call.
  template <typename Visit>
  void query(const Vec3& p, Visit&& visit) const {
    if (nodes_.empty()) return;
    Index stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& node = nodes_[size_t(stack[--top])];
      if ((p.array() < node.box.min.array()).any() || (p.array() > node.box.max.array()).any())
        continue;
      if (node.left < 0) {
        for (Index k = node.first; k < node.first + node.count; ++k) {
          const Index s = order_[size_t(k)];
          const SourcePoint& src = sources_[size_t(s)];
          const double d2 = (p - src.centre).squaredNorm();
          if (d2 <= src.scope * src.scope) visit(src, d2);
        }
      } else {
        stack[top++] = node.right;
        stack[top++] = node.left;
      }
    }
  }

  /// Whether a source whose ball contains p has a size ≤ cut. Subtrees whose smallest
  /// size is above the cut are not entered, so this is cheap where every source is large.
  bool any_at_most(const Vec3& p, double cut) const {
    if (nodes_.empty()) return false;
    Index stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& node = nodes_[size_t(stack[--top])];
      if (node.min_size > cut || (p.array() < node.box.min.array()).any() ||
          (p.array() > node.box.max.array()).any())
        continue;
      if (node.left < 0) {
        for (Index k = node.first; k < node.first + node.count; ++k) {
          const SourcePoint& src = sources_[size_t(order_[size_t(k)])];
          if (src.size <= cut && (p - src.centre).squaredNorm() <= src.scope * src.scope)
            return true;
        }
      } else {
        stack[top++] = node.right;
        stack[top++] = node.left;
      }
    }
    return false;
  }

 private:
  static constexpr Index kLeafSize = 8;
  struct Node {
    Box3 box;
    double min_size = 0;  // smallest source size below the node
    Index first = 0, count = 0;
    Index left = -1, right = -1;
  };

  // Depth stays below 64: each split halves the range (median), so depth ≤ log2(#sources).
  Index build(Index first, Index count) {
    const Index id = Index(nodes_.size());
    nodes_.emplace_back();
    Box3 box, centres;
    double min_size = kInf;
    for (Index k = first; k < first + count; ++k) {
      const SourcePoint& s = sources_[size_t(order_[size_t(k)])];
      box.extend(s.centre - Vec3::Constant(s.scope));
      box.extend(s.centre + Vec3::Constant(s.scope));
      centres.extend(s.centre);
      min_size = std::min(min_size, s.size);
    }
    nodes_[size_t(id)].box = box;
    nodes_[size_t(id)].min_size = min_size;
    nodes_[size_t(id)].first = first;
    nodes_[size_t(id)].count = count;
    if (count <= kLeafSize) return id;
    int axis = 0;
    centres.extent().maxCoeff(&axis);
    const auto b = order_.begin() + first, m = b + count / 2, e = b + count;
    std::nth_element(b, m, e, [&](Index x, Index y) {
      const double cx = sources_[size_t(x)].centre[axis], cy = sources_[size_t(y)].centre[axis];
      return cx < cy || (cx == cy && x < y);
    });
    const Index left = build(first, count / 2);
    const Index right = build(first + count / 2, count - count / 2);
    nodes_[size_t(id)].left = left;
    nodes_[size_t(id)].right = right;
    return id;
  }

  const std::vector<SourcePoint>& sources_;
  std::vector<Index> order_;
  std::vector<Node> nodes_;
};

// Step 3: uncovered solid points (NaN) take the mean of their sized neighbours, a front
// at a time (each front reads only the sizes set before it); what no front reaches gets
// d_max.
void fill_uncovered(const LatticeGraph& g, const std::vector<char>& solid,
                    std::vector<double>& size, double d_max, InterpolationReport& report) {
  const Index n = g.size();
  std::vector<char> queued(size_t(n), 0);
  std::vector<Index> front, next;
  for (Index v = 0; v < n; ++v) {
    if (!solid[size_t(v)] || !std::isnan(size[size_t(v)])) continue;
    for (Index k = g.offset[size_t(v)]; k < g.offset[size_t(v) + 1]; ++k)
      if (!std::isnan(size[size_t(g.neighbour[size_t(k)])])) {
        front.push_back(v);
        queued[size_t(v)] = 1;
        break;
      }
  }
  std::vector<double> value;
  while (!front.empty()) {
    value.assign(front.size(), 0.0);
    for (size_t f = 0; f < front.size(); ++f) {
      const Index v = front[f];
      double sum = 0;
      int count = 0;
      for (Index k = g.offset[size_t(v)]; k < g.offset[size_t(v) + 1]; ++k) {
        const double s = size[size_t(g.neighbour[size_t(k)])];
        if (!std::isnan(s)) {
          sum += s;
          ++count;
        }
      }
      value[f] = sum / count;
    }
    next.clear();
    for (size_t f = 0; f < front.size(); ++f) {
      const Index v = front[f];
      size[size_t(v)] = value[f];
      ++report.filled;
      for (Index k = g.offset[size_t(v)]; k < g.offset[size_t(v) + 1]; ++k) {
        const Index w = g.neighbour[size_t(k)];
        if (std::isnan(size[size_t(w)]) && !queued[size_t(w)]) {
          queued[size_t(w)] = 1;
          next.push_back(w);
        }
      }
    }
    std::sort(next.begin(), next.end());
    front.swap(next);
  }
  for (Index v = 0; v < n; ++v)
    if (solid[size_t(v)] && std::isnan(size[size_t(v)])) {
      size[size_t(v)] = d_max;
      ++report.defaulted;
    }
}

}  // namespace

double eq12_size(std::span<const double> f, std::span<const double> d) {
  OM_ASSERT(!f.empty() && f.size() == d.size(), "eq12_size: one distance per size");
  Eq12Sums sums;
  for (size_t i = 0; i < f.size(); ++i) sums.add(f[i], d[i] * d[i]);
  return sums.size();
}

double type_weight(const QuadrosOptions& options, SourceType t) {
  switch (t) {
    case SourceType::skeleton:
      return options.skeleton_weight;
    case SourceType::curvature:
      return options.curvature_weight;
    case SourceType::curve:
      return options.curve_weight;
  }
  return 1;
}

std::vector<double> interpolate_sources(const Lattice& lattice,
                                        const std::vector<SourcePoint>& input,
                                        const QuadrosOptions& options, SizeBounds bounds,
                                        InterpolationReport& report, const LatticeGraph* graph) {
  Stopwatch watch;
  report = {};
  std::vector<SourcePoint> sources = input;
  sort_sources(sources);
  // Sorted by type first: type t occupies [first[t], first[t + 1]).
  std::array<Index, kSourceTypes + 1> first{};
  for (const auto& s : sources) ++first[size_t(s.type) + 1];
  for (int t = 0; t < kSourceTypes; ++t) {
    report.sources[size_t(t)] = first[size_t(t) + 1];
    first[size_t(t) + 1] += first[size_t(t)];
  }
  std::vector<ScopeTree> trees;
  trees.reserve(kSourceTypes);
  for (int t = 0; t < kSourceTypes; ++t)
    trees.emplace_back(sources, first[size_t(t)], first[size_t(t) + 1]);
  std::array<double, kSourceTypes> weight{};
  for (int t = 0; t < kSourceTypes; ++t) weight[size_t(t)] = type_weight(options, SourceType(t));

  // The cheap types first: skeleton, curve, then curvature (many small-scope sources on
  // fine facets); the order changes which types are skipped, never the result.
  constexpr std::array<int, kSourceTypes> kTypeOrder = {0, 2, 1};
  // Relative slack on the skip test, far above the rounding of Eq. 12's sums, so that a
  // skipped type's computed s_k · w_k would have been above the minimum.
  constexpr double kSkipSlack = 1 + 1e-9;
  const double floor = 1 - options.end_factor;
  const Index n = Index(lattice.point.size());
  std::vector<double> size(size_t(n), kInf);
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  Index points = 0, summed0 = 0, summed1 = 0, summed2 = 0;
  std::int64_t links0 = 0, links1 = 0, links2 = 0;
#pragma omp parallel reduction(+ : points, links0, links1, links2, summed0, summed1, summed2)
  {
#pragma omp for schedule(dynamic, 256)
    for (Index v = 0; v < n; ++v) {
      if (!lattice.solid[size_t(v)]) continue;
      ++points;
      const Vec3& p = lattice.point[size_t(v)];
      double best = kInf;
      for (const int t : kTypeOrder) {
        // Eq. 12 is a convex combination of f_i ≥ (1 − end_factor) s_i, so a type whose
        // sources in scope are all larger than the cut cannot lower the minimum.
        if (best < kInf &&
            !trees[size_t(t)].any_at_most(p, best * kSkipSlack / (floor * weight[size_t(t)])))
          continue;
        Eq12Sums sums;
        trees[size_t(t)].query(p, [&](const SourcePoint& src, double d2) {
          const double d = std::sqrt(d2);
          sums.add(local_size(src, std::min(d, src.scope), options.end_factor), d2);
        });
        if (sums.count == 0) continue;
        (t == 0 ? links0 : t == 1 ? links1 : links2) += sums.count;
        (t == 0 ? summed0 : t == 1 ? summed1 : summed2) += 1;
        best = std::min(best, sums.size() * weight[size_t(t)]);
      }
      size[size_t(v)] =
          best < kInf ? std::max(std::min(best * options.overall_scale, bounds.d_max), bounds.d_min)
                      : kNaN;
    }
  }
  report.points = points;
  report.summed = {summed0, summed1, summed2};
  report.links = {links0, links1, links2};

  if (std::any_of(size.begin(), size.end(), [](double s) { return std::isnan(s); })) {
    LatticeGraph own;
    if (!graph) {
      own = solid_graph(lattice);
      graph = &own;
    }
    fill_uncovered(*graph, lattice.solid, size, bounds.d_max, report);
  }
  report.seconds = watch.seconds();
  return size;
}

}  // namespace octometric::sizing
