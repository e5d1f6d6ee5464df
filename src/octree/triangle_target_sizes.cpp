#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/assert.hpp"
#include "octree/build_steps.hpp"

namespace octometric::octree {

std::vector<double> triangle_target_sizes(const surface::TriangleMesh& mesh,
                                          const curvature::VertexCurvature& curvature,
                                          double curvature_angle, double h_min, double h_max) {
  OM_ASSERT(curvature.k1.size() == mesh.num_vertices(),
            "triangle_target_sizes: curvature is not per vertex of the mesh");
  OM_ASSERT(h_min <= h_max, "triangle_target_sizes: h_min > h_max");
  const Index nf = mesh.num_triangles();
  std::vector<double> target(static_cast<size_t>(nf));
#pragma omp parallel for schedule(static) if (nf > 4096)
  for (Index f = 0; f < nf; ++f) {
    double k = 0;
    for (int c = 0; c < 3; ++c) k = std::max(k, std::abs(curvature.k1[mesh.F(f, c)]));
    // Flat triangles (k = 0) ask for nothing: θ / 0 = ∞, clamped to h_max.
    const double h = k > 0 ? curvature_angle / k : std::numeric_limits<double>::infinity();
    target[size_t(f)] = std::clamp(h, h_min, h_max);
  }
  return target;
}

namespace detail {
namespace {

// Depth-first stacks of the BVH walk: the BVH is at most ~30 deep (triangle_bvh.cpp).
constexpr int kStackSize = 64;

bool boxes_overlap(const Box3& a, const Box3& b) {
  return (a.min.array() <= b.max.array()).all() && (b.min.array() <= a.max.array()).all();
}

}  // namespace

TargetSizeQuery::TargetSizeQuery(const spatial::TriangleBVH& bvh,
                                 const std::vector<double>& target_size)
    : bvh_(bvh), target_(target_size) {
  OM_ASSERT(Index(target_size.size()) == bvh.mesh().num_triangles(),
            "TargetSizeQuery: one target per triangle expected");
  const auto nodes = bvh.nodes();
  const auto order = bvh.leaf_order();
  node_min_.assign(nodes.size(), std::numeric_limits<double>::infinity());
  // Children are allocated after their parent, so a reverse sweep sees them first.
  for (size_t i = nodes.size(); i-- > 0;) {
    const auto& n = nodes[i];
    double m = std::numeric_limits<double>::infinity();
    if (n.count > 0) {
      for (Index k = n.first; k < n.first + n.count; ++k)
        m = std::min(m, target_[size_t(order[size_t(k)])]);
    } else {
      OM_ASSERT(size_t(n.first) > i, "TargetSizeQuery: BVH child stored before its parent");
      m = std::min(node_min_[size_t(n.first)], node_min_[size_t(n.first) + 1]);
    }
    node_min_[i] = m;
  }
}

bool TargetSizeQuery::any_target_below(const Box3& box, double size) const {
  const auto nodes = bvh_.nodes();
  if (nodes.empty() || box.empty()) return false;
  const auto order = bvh_.leaf_order();
  const surface::TriangleMesh& mesh = bvh_.mesh();
  std::array<Index, kStackSize> stack;
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Index id = stack[--top];
    const auto& n = nodes[size_t(id)];
    // A node box is the union of its triangles' bounding boxes (triangle_bvh.cpp).
    if (!(node_min_[size_t(id)] < size) || !boxes_overlap(n.box, box)) continue;
    if (n.count > 0) {
      for (Index k = n.first; k < n.first + n.count; ++k) {
        const Index f = order[size_t(k)];
        if (!(target_[size_t(f)] < size)) continue;
        Box3 tb;
        for (int c = 0; c < 3; ++c) tb.extend(mesh.corner(f, c));
        if (boxes_overlap(tb, box)) return true;
      }
    } else {
      stack[top++] = n.first + 1;
      stack[top++] = n.first;
    }
  }
  return false;
}

}  // namespace detail
}  // namespace octometric::octree
