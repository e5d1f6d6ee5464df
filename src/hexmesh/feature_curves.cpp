#include "hexmesh/feature_curves.hpp"

#include <algorithm>
#include <limits>

namespace octometric::hexmesh {
namespace {

// Feature edges around each vertex (CSR over edge ids).
struct EdgeStar {
  std::vector<Index> start, edge;
};

EdgeStar edge_star(Index vertices, const Edges& edges) {
  EdgeStar s{std::vector<Index>(size_t(vertices) + 1, 0), {}};
  for (Index e = 0; e < Index(edges.rows()); ++e)
    for (int k = 0; k < 2; ++k) ++s.start[size_t(edges(e, k)) + 1];
  for (size_t v = 0; v < size_t(vertices); ++v) s.start[v + 1] += s.start[v];
  s.edge.resize(size_t(s.start.back()));
  std::vector<Index> next(s.start.begin(), s.start.end() - 1);
  for (Index e = 0; e < Index(edges.rows()); ++e)
    for (int k = 0; k < 2; ++k) s.edge[size_t(next[size_t(edges(e, k))]++)] = e;
  return s;
}

// Walks from vertex v along edge e until a corner or back at the start; marks the edges.
std::vector<Index> walk(const Edges& edges, const EdgeStar& star,
                        const std::vector<Index>& corner_id, Index v, Index e,
                        std::vector<char>& used) {
  std::vector<Index> chain{v};
  const Index start = v;
  for (;;) {
    used[size_t(e)] = 1;
    v = edges(e, 0) == v ? edges(e, 1) : edges(e, 0);
    chain.push_back(v);
    if (corner_id[size_t(v)] >= 0 || v == start) return chain;
    Index next = -1;
    for (Index k = star.start[size_t(v)]; k < star.start[size_t(v) + 1]; ++k)
      if (!used[size_t(star.edge[size_t(k)])]) next = star.edge[size_t(k)];
    if (next < 0) return chain;
    e = next;
  }
}

// The patches of the (up to two) triangles that share the edge a–b, lower first.
void side_patches(const surface::TriangleMesh& mesh, const std::vector<Index>& start,
                  const std::vector<Index>& tris, const surface::Patches& patches, Index a, Index b,
                  Index out[2]) {
  Index found[2] = {-1, -1};
  int n = 0;
  for (Index k = start[size_t(a)]; k < start[size_t(a) + 1] && n < 2; ++k) {
    const Index f = tris[size_t(k)];
    if (mesh.F(f, 0) == b || mesh.F(f, 1) == b || mesh.F(f, 2) == b)
      found[n++] = patches.tri2patch[size_t(f)];
  }
  if (n == 2 && found[1] < found[0]) std::swap(found[0], found[1]);
  out[0] = found[0];
  out[1] = found[1];
}

// Vertex → triangles (CSR).
void vertex_triangles(const surface::TriangleMesh& mesh, std::vector<Index>& start,
                      std::vector<Index>& tris) {
  start.assign(size_t(mesh.num_vertices()) + 1, 0);
  for (Index f = 0; f < mesh.num_triangles(); ++f)
    for (int k = 0; k < 3; ++k) ++start[size_t(mesh.F(f, k)) + 1];
  for (size_t v = 0; v < size_t(mesh.num_vertices()); ++v) start[v + 1] += start[v];
  tris.resize(size_t(start.back()));
  std::vector<Index> next(start.begin(), start.end() - 1);
  for (Index f = 0; f < mesh.num_triangles(); ++f)
    for (int k = 0; k < 3; ++k) tris[size_t(next[size_t(mesh.F(f, k))]++)] = f;
}

}  // namespace

double FeatureCurve::length() const {
  double s = 0;
  for (size_t i = 1; i < points.size(); ++i) s += (points[i] - points[i - 1]).norm();
  return s;
}

Vec3 FeatureCurve::closest_point(const Vec3& p) const {
  Vec3 best = points.front();
  double best_d = std::numeric_limits<double>::infinity();
  for (size_t i = 1; i < points.size(); ++i) {
    const Vec3 a = points[i - 1], d = points[i] - a;
    const double dd = d.squaredNorm();
    const double t = dd > 0 ? std::clamp((p - a).dot(d) / dd, 0.0, 1.0) : 0.0;
    const Vec3 q = a + t * d;
    const double dist = (q - p).squaredNorm();
    if (dist < best_d) {
      best_d = dist;
      best = q;
    }
  }
  return best;
}

Vec3 FeatureCurve::point_at(double s) const {
  s = std::max(s, 0.0);
  for (size_t i = 1; i < points.size(); ++i) {
    const double l = (points[i] - points[i - 1]).norm();
    if (s <= l && l > 0) return points[i - 1] + (s / l) * (points[i] - points[i - 1]);
    s -= l;
  }
  return points.back();
}

FeatureSet feature_set(const surface::TriangleMesh& mesh, const surface::FeatureEdges& features,
                       const surface::Patches* patches) {
  FeatureSet set;
  std::vector<Index> tri_start, tris;
  if (patches) vertex_triangles(mesh, tri_start, tris);
  const EdgeStar star = edge_star(mesh.num_vertices(), features.edges);
  std::vector<Index> corner_id(size_t(mesh.num_vertices()), -1);
  for (Index v = 0; v < mesh.num_vertices(); ++v) {
    const Index degree = star.start[size_t(v) + 1] - star.start[size_t(v)];
    if (degree > 0 && degree != 2) {
      corner_id[size_t(v)] = Index(set.corners.size());
      set.corners.push_back(mesh.vertex(v));
    }
  }
  std::vector<char> used(size_t(features.edges.rows()), 0);
  for (Index e = 0; e < Index(features.edges.rows()); ++e) {
    if (used[size_t(e)]) continue;
    // Start from a corner end when the chain has one: walk back to it first.
    Index v = features.edges(e, 0);
    std::vector<Index> chain = walk(features.edges, star, corner_id, v, e, used);
    if (chain.back() != chain.front() && corner_id[size_t(v)] < 0) {
      // v is inside the chain: continue from v the other way, then join the two halves.
      std::vector<Index> back{v};
      for (Index k = star.start[size_t(v)]; k < star.start[size_t(v) + 1]; ++k)
        if (!used[size_t(star.edge[size_t(k)])]) {
          back = walk(features.edges, star, corner_id, v, star.edge[size_t(k)], used);
          break;
        }
      std::reverse(back.begin(), back.end());
      back.insert(back.end(), chain.begin() + 1, chain.end());
      chain = std::move(back);
    }
    FeatureCurve c;
    for (Index u : chain) c.points.push_back(mesh.vertex(u));
    if (patches) side_patches(mesh, tri_start, tris, *patches, chain[0], chain[1], c.patches);
    c.first_corner = corner_id[size_t(chain.front())];
    c.last_corner = corner_id[size_t(chain.back())];
    set.curves.push_back(std::move(c));
  }
  return set;
}

}  // namespace octometric::hexmesh
