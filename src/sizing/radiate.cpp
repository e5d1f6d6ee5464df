#include "sizing/radiate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/assert.hpp"
#include "core/error.hpp"
#include "spatial/closest_point.hpp"

namespace octometric::sizing {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr Index kLeafSize = 4;
constexpr int kStackSize = 96;
// Lower bounds are shrunk by this relative margin before pruning: the zhu_loop law is
// monotone in s only up to rounding.
constexpr double kBoundShrink = 1e-13;

double squared_distance_to_box(const Vec3& q, const Box3& b) {
  return (b.min - q).cwiseMax(q - b.max).cwiseMax(0.0).squaredNorm();
}

double max_abs(const Box3& b) {
  return std::max(b.min.cwiseAbs().maxCoeff(), b.max.cwiseAbs().maxCoeff());
}

}  // namespace

const char* to_string(GrowthLaw law) {
  return law == GrowthLaw::linear ? "linear" : "zhu-loop";
}

GrowthLaw parse_growth_law(const std::string& text) {
  for (auto law : {GrowthLaw::linear, GrowthLaw::zhu_loop})
    if (text == to_string(law)) return law;
  throw BadOption("--sizing.growth-law = " + text + ": must be linear or zhu-loop");
}

double distance_to(const SourceEntity& e, const Vec3& q) {
  switch (e.kind) {
    case SourceEntity::Kind::point:
      return (q - e.p[0]).norm();
    case SourceEntity::Kind::segment: {
      const Vec3 d = e.p[1] - e.p[0];
      const double l2 = d.squaredNorm();
      const double t = l2 > 0 ? std::clamp((q - e.p[0]).dot(d) / l2, 0.0, 1.0) : 0.0;
      return (q - (e.p[0] + t * d)).norm();
    }
    case SourceEntity::Kind::triangle:
      return std::sqrt(
          spatial::closest_point_on_triangle(q, e.p[0], e.p[1], e.p[2]).squared_distance);
    case SourceEntity::Kind::box:
      return std::sqrt(squared_distance_to_box(q, Box3{e.p[0], e.p[1]}));
  }
  return kInf;
}

Box3 bounds_of(const SourceEntity& e) {
  Box3 b;
  const int n = e.kind == SourceEntity::Kind::point      ? 1
                : e.kind == SourceEntity::Kind::triangle ? 3
                                                         : 2;
  for (int k = 0; k < n; ++k) b.extend(e.p[size_t(k)]);
  return b;
}

RadiationField::RadiationField(std::vector<SourceEntity> entities, const Radiation& radiation)
    : radiation_(radiation) {
  if (!(radiation.growth >= 1 && std::isfinite(radiation.growth)))
    throw BadOption("radiation: growth must be >= 1");
  if (!(radiation.limit > 0)) throw BadOption("radiation: limit must be > 0");
  // Entities at or above the cap change nothing; non-finite ones would break the build.
  std::erase_if(entities, [&](const SourceEntity& e) {
    return !(e.size < radiation.limit) || !std::isfinite(e.size) || !bounds_of(e).min.allFinite() ||
           !bounds_of(e).max.allFinite();
  });
  entities_ = std::move(entities);
  if (entities_.empty()) return;
  std::vector<Vec3> centre(entities_.size());
  boxes_.resize(entities_.size());
  Box3 all;
  for (size_t i = 0; i < entities_.size(); ++i) {
    boxes_[i] = bounds_of(entities_[i]);
    centre[i] = boxes_[i].center();
    all.extend(boxes_[i]);
  }
  slack_ = 64 * std::numeric_limits<double>::epsilon() * std::max(1.0, max_abs(all));
  nodes_.reserve(2 * entities_.size() / size_t(kLeafSize) + 2);
  nodes_.emplace_back();
  build(0, 0, Index(entities_.size()), centre, 0);
}

// Median split on the longest axis of the centres; entities are permuted in place into
// leaf order (ties by their current position, so the build is deterministic).
void RadiationField::build(Index node, Index begin, Index end, std::vector<Vec3>& centre,
                           int depth) {
  OM_ASSERT(depth < kStackSize - 2, "RadiationField: tree deeper than the query stack");
  Box3 box, centres;
  double min_size = kInf;
  for (Index i = begin; i < end; ++i) {
    box.extend(boxes_[size_t(i)]);
    centres.extend(centre[size_t(i)]);
    min_size = std::min(min_size, entities_[size_t(i)].size);
  }
  nodes_[size_t(node)].box = box;
  nodes_[size_t(node)].min_size = min_size;
  if (end - begin <= kLeafSize) {
    nodes_[size_t(node)].first = begin;
    nodes_[size_t(node)].count = end - begin;
    return;
  }
  Eigen::Index axis = 0;
  centres.extent().maxCoeff(&axis);
  const int k = int(axis);
  std::vector<Index> order(size_t(end - begin));
  std::iota(order.begin(), order.end(), begin);
  const Index mid = (end - begin) / 2;
  std::nth_element(order.begin(), order.begin() + mid, order.end(), [&](Index x, Index y) {
    const double cx = centre[size_t(x)][k], cy = centre[size_t(y)][k];
    return cx < cy || (cx == cy && x < y);
  });
  std::vector<SourceEntity> e(order.size());
  std::vector<Box3> b(order.size());
  std::vector<Vec3> c(order.size());
  for (size_t i = 0; i < order.size(); ++i) {
    e[i] = entities_[size_t(order[i])];
    b[i] = boxes_[size_t(order[i])];
    c[i] = centre[size_t(order[i])];
  }
  std::copy(e.begin(), e.end(), entities_.begin() + begin);
  std::copy(b.begin(), b.end(), boxes_.begin() + begin);
  std::copy(c.begin(), c.end(), centre.begin() + begin);
  const Index left = Index(nodes_.size());
  nodes_.emplace_back();
  nodes_.emplace_back();
  nodes_[size_t(node)].first = left;
  nodes_[size_t(node)].count = 0;
  build(left, begin, begin + mid, centre, depth + 1);
  build(left + 1, begin + mid, end, centre, depth + 1);
}

double RadiationField::size_at(const Vec3& q) const {
  double best = radiation_.limit;
  if (nodes_.empty()) return best;
  const double slack =
      slack_ + 64 * std::numeric_limits<double>::epsilon() * q.cwiseAbs().maxCoeff();
  auto bound = [&](const Node& n) {
    const double d = std::max(0.0, std::sqrt(squared_distance_to_box(q, n.box)) - slack);
    return grown_size(n.min_size, d, radiation_) * (1 - kBoundShrink);
  };
  struct Entry {
    Index node;
    double bound;
  };
  std::array<Entry, kStackSize> stack;
  int top = 0;
  stack[top++] = {0, bound(nodes_[0])};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.bound >= best) continue;
    const Node& n = nodes_[size_t(e.node)];
    if (n.count > 0) {
      for (Index i = n.first; i < n.first + n.count; ++i) {
        const SourceEntity& s = entities_[size_t(i)];
        if (s.size >= best) continue;
        best = std::min(best, grown_size(s.size, distance_to(s, q), radiation_));
      }
      continue;
    }
    const Entry l{n.first, bound(nodes_[size_t(n.first)])};
    const Entry r{n.first + 1, bound(nodes_[size_t(n.first + 1)])};
    const bool left_first = l.bound <= r.bound;
    const Entry& near = left_first ? l : r;
    const Entry& far = left_first ? r : l;
    if (far.bound < best) stack[top++] = far;
    if (near.bound < best) stack[top++] = near;
  }
  return best;
}

std::vector<double> radiate(const RadiationField& field, const std::vector<Vec3>& points,
                            const std::vector<char>& mask) {
  OM_ASSERT(mask.empty() || mask.size() == points.size(), "radiate: mask size");
  std::vector<double> out(points.size(), kInf);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(points.size()); ++i)
    if (mask.empty() || mask[size_t(i)]) out[size_t(i)] = field.size_at(points[size_t(i)]);
  return out;
}

std::vector<double> radiate(const RadiationField& field, const Lattice& lattice) {
  return radiate(field, lattice.point, lattice.solid);
}

std::vector<double> radiate_brute_force(const std::vector<SourceEntity>& entities,
                                        const Radiation& radiation,
                                        const std::vector<Vec3>& points) {
  std::vector<double> out(points.size(), radiation.limit);
  for (size_t i = 0; i < points.size(); ++i)
    for (const auto& e : entities)
      out[i] = std::min(out[i], grown_size(e.size, distance_to(e, points[i]), radiation));
  return out;
}

}  // namespace octometric::sizing
