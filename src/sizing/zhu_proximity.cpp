// Zhu §3.3: the gaps of the proximity size function, face–face by rays along the facet
// normals (with the paper's splitting of slender facets) and edge–edge within a patch.
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <numbers>
#include <tuple>

#include "core/assert.hpp"
#include "sizing/zhu_sizes.hpp"
#include "spatial/closest_point.hpp"

namespace octometric::sizing {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kStackSize = 64;
// Mutual visibility of two boundary edges: each within 30° of the other's inward side, so
// their inward directions are within 60° of opposite. At 45° the two edges at a right
// corner would see each other (across the corner's diagonal).
const double kVisibleCos = std::cos(std::numbers::pi / 6);

// Möller–Trumbore; t of the hit or +infinity. Edges and vertices count as hits (a
// margin of a few ulps on the barycentrics), so no ray slips between two triangles.
double ray_triangle(const Vec3& o, const Vec3& d, const Vec3& a, const Vec3& b, const Vec3& c) {
  constexpr double margin = 1e-12;
  const Vec3 e1 = b - a, e2 = c - a;
  const Vec3 pv = d.cross(e2);
  const double det = e1.dot(pv);
  if (!(std::abs(det) > 0)) return kInf;
  const double inv = 1 / det;
  const Vec3 tv = o - a;
  const double u = tv.dot(pv) * inv;
  if (u < -margin || u > 1 + margin) return kInf;
  const Vec3 qv = tv.cross(e1);
  const double v = d.dot(qv) * inv;
  if (v < -margin || u + v > 1 + margin) return kInf;
  const double t = e2.dot(qv) * inv;
  return t > 0 ? t : kInf;
}

// Entry parameter of the ray into the box grown by `slack`, +infinity if it misses.
double ray_box(const Vec3& o, const Vec3& d, const Box3& box, double slack) {
  double t0 = 0, t1 = kInf;
  for (int k = 0; k < 3; ++k) {
    const double lo = box.min[k] - slack, hi = box.max[k] + slack;
    if (d[k] == 0) {
      if (o[k] < lo || o[k] > hi) return kInf;
      continue;
    }
    double a = (lo - o[k]) / d[k], b = (hi - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return kInf;
  }
  return t0;
}

struct Facet {
  Vec3 a, b, c;
  int depth;
};

}  // namespace

double first_hit(const spatial::TriangleBVH& bvh, const Vec3& o, const Vec3& d, Index skip) {
  const auto nodes = bvh.nodes();
  const auto order = bvh.leaf_order();
  if (nodes.empty()) return kInf;
  const auto& mesh = bvh.mesh();
  const Box3& root = nodes[0].box;
  const double slack =
      1e-9 * std::max({root.diagonal(), o.cwiseAbs().maxCoeff(), root.min.cwiseAbs().maxCoeff(),
                       root.max.cwiseAbs().maxCoeff()});
  double best = kInf;
  const bool has_skip = skip >= 0 && skip < mesh.num_triangles();
  const Index s0 = has_skip ? mesh.F(skip, 0) : -1, s1 = has_skip ? mesh.F(skip, 1) : -1,
              s2 = has_skip ? mesh.F(skip, 2) : -1;
  auto touches_skip = [&](Index f) {
    if (!has_skip) return false;
    for (int k = 0; k < 3; ++k) {
      const Index v = mesh.F(f, k);
      if (v == s0 || v == s1 || v == s2) return true;
    }
    return false;
  };
  // Best-first: boxes in order of the ray's entry into them, stopping at the first box
  // entered beyond the best hit — only boxes the ray enters before the answer are opened.
  // (A depth-first walk, near child first, opened ~100× more boxes on a 1.55M-triangle
  // surface: before its first hit every box the whole ray crosses is a candidate.)
  struct Entry {
    double t;
    Index node;
    bool operator>(const Entry& o) const { return t > o.t || (t == o.t && node > o.node); }
  };
  thread_local std::vector<Entry> heap;
  heap.clear();
  auto push = [&](Index node) {
    const double t = ray_box(o, d, nodes[size_t(node)].box, slack);
    if (t <= best) {
      heap.push_back({t, node});
      std::push_heap(heap.begin(), heap.end(), std::greater<>{});
    }
  };
  push(0);
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), std::greater<>{});
    const Entry e = heap.back();
    heap.pop_back();
    if (!(e.t <= best)) break;  // every box left is entered beyond the best hit
    const auto& n = nodes[size_t(e.node)];
    if (n.count > 0) {
      for (Index k = n.first; k < n.first + n.count; ++k) {
        const Index f = order[size_t(k)];
        if (touches_skip(f)) continue;
        best = std::min(
            best, ray_triangle(o, d, mesh.corner(f, 0), mesh.corner(f, 1), mesh.corner(f, 2)));
      }
      continue;
    }
    push(n.first);
    push(n.first + 1);
  }
  return best;
}

namespace {

double squared_distance_to_box(const Vec3& q, const Box3& b) {
  return (b.min - q).cwiseMax(q - b.max).cwiseMax(0.0).squaredNorm();
}

// The distance from o to the nearest triangle (other than `skip`) that lies ahead of o
// along d (its closest point q has (q − o)·d > 0) and faces o: its normal n_t has
// sign·(n_t·d) > kFacingCos |n_t| (sign +1: the ray would leave the solid through it, −1:
// enter it). +infinity if none. Used only to decide whether a facet whose ray missed is
// split.
constexpr double kFacingCos = 0.1;
double nearest_facing(const spatial::TriangleBVH& bvh, const Vec3& o, const Vec3& d, double sign,
                      Index skip) {
  const auto nodes = bvh.nodes();
  const auto order = bvh.leaf_order();
  if (nodes.empty()) return kInf;
  const auto& mesh = bvh.mesh();
  double best2 = kInf;
  struct Entry {
    Index node;
    double d2;
  };
  std::array<Entry, kStackSize> stack;
  int top = 0;
  stack[top++] = {0, squared_distance_to_box(o, nodes[0].box)};
  while (top > 0) {
    const Entry e = stack[--top];
    if (!(e.d2 < best2)) continue;
    const auto& n = nodes[size_t(e.node)];
    if (n.count > 0) {
      for (Index k = n.first; k < n.first + n.count; ++k) {
        const Index f = order[size_t(k)];
        if (f == skip) continue;
        const Vec3 a = mesh.corner(f, 0), b = mesh.corner(f, 1), c = mesh.corner(f, 2);
        const Vec3 normal = (b - a).cross(c - a);
        const double len = normal.norm();
        if (!(len > 0) || !(sign * normal.dot(d) > kFacingCos * len)) continue;
        const auto cp = spatial::closest_point_on_triangle(o, a, b, c);
        if (cp.squared_distance < best2 && (cp.point - o).dot(d) > 0) best2 = cp.squared_distance;
      }
      continue;
    }
    const Entry l{n.first, squared_distance_to_box(o, nodes[size_t(n.first)].box)};
    const Entry r{n.first + 1, squared_distance_to_box(o, nodes[size_t(n.first + 1)].box)};
    const bool left_first = l.d2 <= r.d2;
    const Entry& near = left_first ? l : r;
    const Entry& far = left_first ? r : l;
    if (far.d2 < best2) stack[top++] = far;
    if (near.d2 < best2) stack[top++] = near;
  }
  return std::sqrt(best2);
}

}  // namespace

std::vector<SourceEntity> face_proximity_sources(const ZhuInputs& inputs, double cells,
                                                 ProximitySide side, ZhuSourceReport* report) {
  const auto& m = inputs.mesh;
  std::unique_ptr<spatial::TriangleBVH> own;
  if (!inputs.bvh) own = std::make_unique<spatial::TriangleBVH>(m);
  const spatial::TriangleBVH& bvh = inputs.bvh ? *inputs.bvh : *own;
  OM_ASSERT(bvh.mesh().num_triangles() == m.num_triangles(),
            "face_proximity_sources: the BVH is over other triangles");
  const Index nf = m.num_triangles();
  std::vector<std::vector<SourceEntity>> per_triangle(static_cast<size_t>(nf));
  std::vector<Index> rays(size_t(nf), 0), hits(size_t(nf), 0), facets(size_t(nf), 0);
#pragma omp parallel for schedule(dynamic, 64)
  for (std::ptrdiff_t fi = 0; fi < std::ptrdiff_t(nf); ++fi) {
    const Index f = Index(fi);
    const Vec3 normal = (m.corner(f, 1) - m.corner(f, 0)).cross(m.corner(f, 2) - m.corner(f, 0));
    if (!(normal.norm() > 0)) continue;
    const Vec3 n = normal.normalized();
    std::vector<Facet> stack{{m.corner(f, 0), m.corner(f, 1), m.corner(f, 2), 0}};
    while (!stack.empty()) {
      const Facet t = stack.back();
      stack.pop_back();
      const Vec3 o = (t.a + t.b + t.c) / 3;
      double gap = kInf;
      if (side != ProximitySide::outside) {
        gap = std::min(gap, first_hit(bvh, o, -n, f));
        ++rays[size_t(f)];
      }
      if (side != ProximitySide::inside) {
        gap = std::min(gap, first_hit(bvh, o, n, f));
        ++rays[size_t(f)];
      }
      // The length the facet is compared with: its gap or, when its ray missed, the
      // distance to the nearest facing triangle ahead (a part of the facet may see it:
      // a big facet under a small plate).
      double scale = gap;
      if (!std::isfinite(gap)) {
        if (side != ProximitySide::outside)
          scale = std::min(scale, nearest_facing(bvh, o, -n, 1.0, f));
        if (side != ProximitySide::inside)
          scale = std::min(scale, nearest_facing(bvh, o, n, -1.0, f));
      }
      // The longest edge, and the vertex opposite it.
      const std::array<double, 3> len = {(t.b - t.a).norm(), (t.c - t.b).norm(),
                                         (t.a - t.c).norm()};
      const int e = int(std::max_element(len.begin(), len.end()) - len.begin());
      if (len[size_t(e)] > kFacetRatio * scale && len[size_t(e)] > inputs.h_min &&
          t.depth < kFacetDepth) {
        const std::array<Vec3, 3> v = {t.a, t.b, t.c};
        const Vec3& p = v[size_t(e)];
        const Vec3& q = v[size_t((e + 1) % 3)];
        const Vec3& r = v[size_t((e + 2) % 3)];
        const Vec3 mid = (p + q) / 2;
        stack.push_back({p, mid, r, t.depth + 1});
        stack.push_back({mid, q, r, t.depth + 1});
        continue;
      }
      ++facets[size_t(f)];
      if (!std::isfinite(gap)) continue;
      ++hits[size_t(f)];
      per_triangle[size_t(f)].push_back(SourceEntity::triangle(t.a, t.b, t.c, gap / cells));
    }
  }
  std::vector<SourceEntity> out;
  ZhuSourceReport r;
  for (Index f = 0; f < nf; ++f) {
    out.insert(out.end(), per_triangle[size_t(f)].begin(), per_triangle[size_t(f)].end());
    r.rays += rays[size_t(f)];
    r.hits += hits[size_t(f)];
    r.facets += facets[size_t(f)];
  }
  if (report) {
    report->rays = r.rays;
    report->hits = r.hits;
    report->facets = r.facets;
  }
  return out;
}

namespace {

struct BoundaryEdge {
  Vec3 a, b;    // the segment
  Vec3 inward;  // unit, in its triangle's plane, orthogonal to b − a, towards the triangle
};

// The boundary edges of each patch: edges of the patch's triangles used once within it
// (open and patch-boundary edges alike), in order of (patch, vertex pair).
std::vector<std::vector<BoundaryEdge>> patch_boundaries(const ZhuInputs& inputs) {
  const auto& m = inputs.mesh;
  using Key = std::tuple<Index, Index, Index>;  // patch, lower vertex, higher vertex
  std::map<Key, std::pair<int, Index>> uses;    // count, the (last) triangle
  Index patches = 0;
  for (Index f = 0; f < m.num_triangles(); ++f) {
    const Index p = inputs.tri2patch[size_t(f)];
    patches = std::max(patches, p + 1);
    for (int k = 0; k < 3; ++k) {
      const Index u = m.F(f, k), v = m.F(f, (k + 1) % 3);
      auto& e = uses[{p, std::min(u, v), std::max(u, v)}];
      ++e.first;
      e.second = f;
    }
  }
  std::vector<std::vector<BoundaryEdge>> out(static_cast<size_t>(patches));
  for (const auto& [key, use] : uses) {
    if (use.first != 1) continue;
    const auto [p, u, v] = key;
    const Index f = use.second;
    Index w = 0;
    for (int k = 0; k < 3; ++k)
      if (m.F(f, k) != u && m.F(f, k) != v) w = m.F(f, k);
    const Vec3 a = m.vertex(u), b = m.vertex(v), c = m.vertex(w);
    const Vec3 axis = b - a;
    if (!(axis.squaredNorm() > 0)) continue;
    Vec3 in = (c - a) - (c - a).dot(axis) / axis.squaredNorm() * axis;
    if (!(in.norm() > 0)) continue;
    out[size_t(p)].push_back({a, b, in.normalized()});
  }
  return out;
}

Vec3 closest_on_segment(const Vec3& q, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double l2 = d.squaredNorm();
  const double t = l2 > 0 ? std::clamp((q - a).dot(d) / l2, 0.0, 1.0) : 0.0;
  return a + t * d;
}

}  // namespace

std::vector<SourceEntity> edge_proximity_sources(const ZhuInputs& inputs, double cells) {
  std::vector<SourceEntity> out;
  for (const auto& edges : patch_boundaries(inputs)) {
    const std::ptrdiff_t n = std::ptrdiff_t(edges.size());
    std::vector<double> gap(edges.size(), kInf);
#pragma omp parallel for schedule(dynamic, 16) if (n >= 256)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      const BoundaryEdge& e = edges[size_t(i)];
      const Vec3 mid = (e.a + e.b) / 2;
      double best = kInf;
      for (std::ptrdiff_t j = 0; j < n; ++j) {
        if (j == i) continue;
        const BoundaryEdge& o = edges[size_t(j)];
        const Vec3 q = closest_on_segment(mid, o.a, o.b);
        const Vec3 d = q - mid;
        const double l = d.norm();
        if (!(l > 0) || !(l < best)) continue;
        if (d.dot(e.inward) >= kVisibleCos * l && -d.dot(o.inward) >= kVisibleCos * l) best = l;
      }
      gap[size_t(i)] = best;
    }
    for (size_t i = 0; i < edges.size(); ++i)
      if (std::isfinite(gap[i]))
        out.push_back(SourceEntity::segment(edges[i].a, edges[i].b, gap[i] / cells));
  }
  return out;
}

}  // namespace octometric::sizing
