#include "spatial/triangle_bvh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/assert.hpp"
#include "core/error.hpp"
#include "spatial/triangle_box_overlap.hpp"
#include "spatial/winding_number.hpp"

namespace octometric::spatial {
namespace {

using Node = TriangleBVH::Node;

// Nodes with more triangles are split; median splits then leave 4..8 per leaf.
constexpr Index kMaxLeafSize = 8;
// Median splits halve the count, so the depth is at most ~log2(2^31 / 4) + 1 = 30 and a
// depth-first stack holds at most depth + 1 entries.
constexpr int kStackSize = 64;

struct BuildItem {
  Vec3 centroid;
  Index id;
};

bool boxes_overlap(const Box3& a, const Box3& b) {
  return (a.min.array() <= b.max.array()).all() && (b.min.array() <= a.max.array()).all();
}

double squared_distance_to_box(const Vec3& p, const Box3& b) {
  return (b.min - p).cwiseMax(p - b.max).cwiseMax(0.0).squaredNorm();
}

// Farthest distance from `c` to a point of `b`.
double max_distance_to_box(const Vec3& c, const Box3& b) {
  return (c - b.min).cwiseAbs().cwiseMax((b.max - c).cwiseAbs()).norm();
}

}  // namespace

// Recursive median-split build into a flat array; children of a node are allocated as
// a consecutive pair. Deterministic: the split order is a strict total order (centroid
// coordinate, then triangle id) and leaves are stored in ascending id.
class TriangleBVHBuilder {
 public:
  using Expansion = TriangleBVH::Expansion;

  TriangleBVHBuilder(const surface::TriangleMesh& mesh, TriangleBVH& bvh,
                     std::vector<BuildItem>& items)
      : mesh_(mesh), bvh_(bvh), items_(items) {}

  void run() {
    const Index n = static_cast<Index>(items_.size());
    const size_t count = node_count(n);  // the shape depends on n only: reserve exactly
    bvh_.nodes_.reserve(count);
    bvh_.expansions_.reserve(count);
    areas_.reserve(count);
    add_node();
    build(0, 0, n, 0);
    OM_ASSERT(bvh_.nodes_.size() == count, "TriangleBVH: node count mismatch");
  }

 private:
  static size_t node_count(Index n) {
    return n <= kMaxLeafSize ? 1 : 1 + node_count(n / 2) + node_count(n - n / 2);
  }

  void add_node() {
    bvh_.nodes_.emplace_back();
    bvh_.expansions_.emplace_back();
    areas_.push_back(0.0);
  }

  void build(Index node, Index begin, Index end, int depth) {
    OM_ASSERT(depth < kStackSize - 2, "TriangleBVH: tree deeper than the query stacks");
    if (end - begin <= kMaxLeafSize) {
      make_leaf(node, begin, end);
      return;
    }
    Box3 centroids;
    for (Index i = begin; i < end; ++i) centroids.extend(items_[i].centroid);
    Eigen::Index axis = 0;
    centroids.extent().maxCoeff(&axis);
    const Index mid = begin + (end - begin) / 2;
    const int k = static_cast<int>(axis);
    std::nth_element(items_.begin() + begin, items_.begin() + mid, items_.begin() + end,
                     [k](const BuildItem& x, const BuildItem& y) {
                       return x.centroid[k] < y.centroid[k] ||
                              (x.centroid[k] == y.centroid[k] && x.id < y.id);
                     });
    const Index left = static_cast<Index>(bvh_.nodes_.size());
    add_node();
    add_node();
    bvh_.nodes_[node].first = left;
    bvh_.nodes_[node].count = 0;
    build(left, begin, mid, depth + 1);
    build(left + 1, mid, end, depth + 1);
    combine(node);
  }

  void make_leaf(Index node, Index begin, Index end) {
    std::sort(items_.begin() + begin, items_.begin() + end,
              [](const BuildItem& x, const BuildItem& y) { return x.id < y.id; });
    Node& n = bvh_.nodes_[node];
    n.first = begin;
    n.count = end - begin;
    double area = 0.0;
    Vec3 weighted_centre = Vec3::Zero();
    for (Index i = begin; i < end; ++i) {
      const Index f = items_[i].id;
      const Vec3 a = mesh_.corner(f, 0), b = mesh_.corner(f, 1), c = mesh_.corner(f, 2);
      n.box.extend(a);
      n.box.extend(b);
      n.box.extend(c);
      const Vec3 an = 0.5 * (b - a).cross(c - a);
      const double af = an.norm();
      n.area_normal += an;
      area += af;
      weighted_centre += af * items_[i].centroid;
    }
    n.centre = area > 0 ? Vec3(weighted_centre / area) : n.box.center();
    // Moments about the centre; per triangle ∫ δ dA = A s and
    // ∫ δ δᵀ dA = A (s sᵀ + Σ_v (v − c_t)(v − c_t)ᵀ / 12), δ = x − centre, s = c_t − centre.
    Expansion& x = bvh_.expansions_[node];
    double r2 = 0.0;
    for (Index i = begin; i < end; ++i) {
      const Index f = items_[i].id;
      const Vec3 a = mesh_.corner(f, 0), b = mesh_.corner(f, 1), c = mesh_.corner(f, 2);
      const Vec3 an = 0.5 * (b - a).cross(c - a);
      const Vec3& ct = items_[i].centroid;
      const Vec3 s = ct - n.centre;
      Mat3 spread = s * s.transpose();
      for (const Vec3* v : {&a, &b, &c}) {
        const Vec3 dv = *v - ct;
        spread += dv * dv.transpose() / 12.0;
        r2 = std::max(r2, (*v - n.centre).squaredNorm());
      }
      x.first += an * s.transpose();
      for (int j = 0; j < 3; ++j) x.second[j] += an[j] * spread;
    }
    n.radius = std::sqrt(r2);
    areas_[node] = area;
  }

  void combine(Index node) {
    Node& n = bvh_.nodes_[node];
    const Index children[2] = {n.first, n.first + 1};
    n.box = Box3();
    n.area_normal.setZero();
    double area = 0.0;
    Vec3 weighted_centre = Vec3::Zero();
    for (const Index ch : children) {
      const Node& c = bvh_.nodes_[ch];
      n.box.extend(c.box);
      n.area_normal += c.area_normal;
      area += areas_[ch];
      weighted_centre += areas_[ch] * c.centre;
    }
    n.centre = area > 0 ? Vec3(weighted_centre / area) : n.box.center();
    // Shift each child's moments to the new centre: δ = δ_child + s, s = c_child − centre.
    Expansion& x = bvh_.expansions_[node];
    double from_children = 0.0;
    for (const Index ch : children) {
      const Node& c = bvh_.nodes_[ch];
      const Expansion& xc = bvh_.expansions_[ch];
      const Vec3 s = c.centre - n.centre;
      x.first += xc.first + c.area_normal * s.transpose();
      for (int i = 0; i < 3; ++i) {
        const Vec3 m1_row = xc.first.row(i).transpose();
        x.second[i] += xc.second[i] + m1_row * s.transpose() + s * m1_row.transpose() +
                       c.area_normal[i] * s * s.transpose();
      }
      from_children = std::max(from_children, s.norm() + c.radius);
    }
    // Two valid upper bounds of the distance from the centre to the node's triangles.
    n.radius = std::min(from_children, max_distance_to_box(n.centre, n.box));
    areas_[node] = area;
  }

  const surface::TriangleMesh& mesh_;
  TriangleBVH& bvh_;
  std::vector<BuildItem>& items_;
  std::vector<double> areas_;  // total triangle area per node, build only
};

TriangleBVH::TriangleBVH(const surface::TriangleMesh& mesh) : mesh_(&mesh) {
  const Index nf = mesh.num_triangles();
  if (nf == 0) return;
  // NaN would break the strict ordering of the split (undefined behaviour in
  // nth_element) and a bad index would read out of bounds: refuse both up front.
  if (!mesh.V.allFinite()) throw BadInput("TriangleBVH: mesh has non-finite vertex coordinates");
  if (mesh.F.minCoeff() < 0 || mesh.F.maxCoeff() >= mesh.num_vertices())
    throw BadInput("TriangleBVH: triangle refers to a vertex out of range");
  std::vector<BuildItem> items(static_cast<size_t>(nf));
  for (Index f = 0; f < nf; ++f)
    items[f] = {(mesh.corner(f, 0) + mesh.corner(f, 1) + mesh.corner(f, 2)) / 3.0, f};
  TriangleBVHBuilder(mesh, *this, items).run();
  order_.resize(items.size());
  for (size_t i = 0; i < items.size(); ++i) order_[i] = items[i].id;
}

Box3 TriangleBVH::bounds() const {
  return nodes_.empty() ? Box3() : nodes_[0].box;
}

namespace {

// Visits, depth-first, every triangle of a leaf whose node box overlaps `box`, calling
// visit(f); stops early when visit returns true. Returns whether it stopped early.
template <typename Visit>
bool walk_overlapping(const std::vector<TriangleBVH::Node>& nodes, const std::vector<Index>& order,
                      const Box3& box, Visit&& visit) {
  if (nodes.empty() || box.empty()) return false;
  std::array<Index, kStackSize> stack;
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const TriangleBVH::Node& n = nodes[stack[--top]];
    if (!boxes_overlap(n.box, box)) continue;
    if (n.count > 0) {
      for (Index k = n.first; k < n.first + n.count; ++k)
        if (visit(order[k])) return true;
    } else {
      stack[top++] = n.first + 1;
      stack[top++] = n.first;
    }
  }
  return false;
}

}  // namespace

std::vector<Index> TriangleBVH::triangles_overlapping(const Box3& box) const {
  std::vector<Index> out;
  walk_overlapping(nodes_, order_, box, [&](Index f) {
    if (triangle_box_overlap(mesh_->corner(f, 0), mesh_->corner(f, 1), mesh_->corner(f, 2), box))
      out.push_back(f);
    return false;
  });
  std::sort(out.begin(), out.end());
  return out;
}

bool TriangleBVH::any_triangle_overlaps(const Box3& box) const {
  return walk_overlapping(nodes_, order_, box, [&](Index f) {
    return triangle_box_overlap(mesh_->corner(f, 0), mesh_->corner(f, 1), mesh_->corner(f, 2), box);
  });
}

std::vector<Index> TriangleBVH::triangles_with_bounds_overlapping(const Box3& box) const {
  std::vector<Index> out;
  walk_overlapping(nodes_, order_, box, [&](Index f) {
    Box3 tb;
    for (int c = 0; c < 3; ++c) tb.extend(mesh_->corner(f, c));
    if (boxes_overlap(tb, box)) out.push_back(f);
    return false;
  });
  std::sort(out.begin(), out.end());
  return out;
}

// Depth-first, nearer child first, pruned by box distance (measured faster than
// best-first with a heap on large meshes, though it visits ~10% more nodes). The result
// is the lexicographic minimum of (computed squared distance, triangle id) over all
// triangles, i.e. exactly what a brute-force loop returns: a box is pruned only if it is
// farther than the best distance by more than `slack`, which bounds how much the computed
// distance to a triangle can fall below the computed distance to its (exact) bounding box
// through rounding (the closest point is a rounded convex combination of vertices).
// The closest point of p among the triangles f with accept(f), within sqrt(limit_d2);
// triangle -1 when there is none.
template <typename Accept>
MeshPoint TriangleBVH::closest_point_if(const Vec3& p, Accept accept, double limit_d2) const {
  MeshPoint best;
  best.distance = std::numeric_limits<double>::infinity();
  if (nodes_.empty()) return best;
  const Box3& root = nodes_[0].box;
  const double magnitude = std::max(
      {p.cwiseAbs().maxCoeff(), root.min.cwiseAbs().maxCoeff(), root.max.cwiseAbs().maxCoeff()});
  const double slack = 64.0 * std::numeric_limits<double>::epsilon() * magnitude;
  double best_d2 = limit_d2;
  double prune_d2 = best_d2;

  struct Entry {
    Index node;
    double d2;
  };
  std::array<Entry, kStackSize> stack;
  int top = 0;
  stack[top++] = {0, squared_distance_to_box(p, root)};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.d2 > prune_d2) continue;
    const Node& n = nodes_[e.node];
    if (n.count > 0) {
      for (Index k = n.first; k < n.first + n.count; ++k) {
        const Index f = order_[k];
        if (!accept(f)) continue;
        const ClosestPoint cp = closest_point_on_triangle(p, mesh_->corner(f, 0),
                                                          mesh_->corner(f, 1), mesh_->corner(f, 2));
        if (cp.squared_distance < best_d2 || (cp.squared_distance == best_d2 &&
                                              closer_tie(cp.point, f, best.point, best.triangle))) {
          best_d2 = cp.squared_distance;
          best.triangle = f;
          best.point = cp.point;
          best.barycentric = cp.barycentric;
          const double bound = std::sqrt(best_d2) + slack;
          prune_d2 = bound * bound;
        }
      }
    } else {
      const Entry l{n.first, squared_distance_to_box(p, nodes_[n.first].box)};
      const Entry r{n.first + 1, squared_distance_to_box(p, nodes_[n.first + 1].box)};
      const bool left_first = l.d2 <= r.d2;
      const Entry& near = left_first ? l : r;
      const Entry& far = left_first ? r : l;
      if (far.d2 <= prune_d2) stack[top++] = far;
      if (near.d2 <= prune_d2) stack[top++] = near;
    }
  }
  best.distance = best.triangle >= 0 ? std::sqrt(best_d2) : std::numeric_limits<double>::infinity();
  return best;
}

MeshPoint TriangleBVH::closest_point(const Vec3& p) const {
  return closest_point_if(
      p, [](Index) { return true; }, std::numeric_limits<double>::infinity());
}

MeshPoint TriangleBVH::closest_point_facing(const Vec3& p, const Vec3& n, double reach) const {
  const auto facing = [&](Index f) {
    const Vec3 a = mesh_->corner(f, 0), b = mesh_->corner(f, 1), c = mesh_->corner(f, 2);
    return (b - a).cross(c - a).dot(n) > 0;
  };
  return closest_point_if(p, facing, reach * reach);
}

// Barill et al. 2018: a node seen from farther than β times its radius contributes its
// far-field expansion instead of its triangles. With r = c − p (c = Node::centre) and the
// kernel g(r) = r / |r|³ (4π w = Σ ∫ n · g(x − p) dA), the Taylor terms are
//   order 0: N · g = N · r / |r|³ (the dipole; positive when p is behind the outward
//            normals, so a closed outward surface gives +1 inside, like the exact term),
//   order 1: Σ M1_ij ∂_j g_i = tr M1 / |r|³ − 3 rᵀ M1 r / |r|⁵,
//   order 2: ½ Σ M2_ijk ∂_j ∂_k g_i
//          = ½ [−3 (2 Σ_i (M2_i r)_i + Σ_i r_i tr M2_i) / |r|⁵ + 15 Σ_i r_i rᵀ M2_i r / |r|⁷].
// Near leaves are summed exactly.
double TriangleBVH::winding_number(const Vec3& p, double accuracy) const {
  if (nodes_.empty()) return 0.0;
  const double beta2 = accuracy * accuracy;
  double omega = 0.0;
  std::array<Index, kStackSize> stack;
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Index i = stack[--top];
    const Node& n = nodes_[i];
    const Vec3 r = n.centre - p;
    const double r2 = r.squaredNorm();
    if (r2 > beta2 * n.radius * n.radius) {
      const Expansion& x = expansions_[i];
      const double inv_r = 1.0 / std::sqrt(r2);
      const double inv_r3 = inv_r / r2, inv_r5 = inv_r3 / r2, inv_r7 = inv_r5 / r2;
      double linear = 0.0, trace = 0.0, cubic = 0.0;
      for (int k = 0; k < 3; ++k) {
        const Vec3 m2r = x.second[k] * r;
        linear += m2r[k];
        trace += r[k] * x.second[k].trace();
        cubic += r[k] * r.dot(m2r);
      }
      omega += n.area_normal.dot(r) * inv_r3 +
               (x.first.trace() * inv_r3 - 3.0 * r.dot(x.first * r) * inv_r5) +
               0.5 * (-3.0 * (2.0 * linear + trace) * inv_r5 + 15.0 * cubic * inv_r7);
    } else if (n.count > 0) {
      for (Index k = n.first; k < n.first + n.count; ++k) {
        const Index f = order_[k];
        omega +=
            triangle_solid_angle(p, mesh_->corner(f, 0), mesh_->corner(f, 1), mesh_->corner(f, 2));
      }
    } else {
      stack[top++] = n.first + 1;
      stack[top++] = n.first;
    }
  }
  return omega / (4.0 * std::numbers::pi);
}

}  // namespace octometric::spatial
