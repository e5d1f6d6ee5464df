#include "surface/features.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <utility>
#include <vector>

#include "core/angles.hpp"
#include "core/assert.hpp"
#include "core/disjoint_sets.hpp"
#include "surface/topology.hpp"

namespace octometric::surface {
namespace {

std::uint64_t edge_key(Index a, Index b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint64_t>(b);
}

}  // namespace

FeatureEdges find_feature_edges(const TriangleMesh& mesh, double angle_threshold) {
  // The test below is in degrees, against the threshold as it was given (to_degrees gives
  // back a typed value exactly).
  const double angle_threshold_deg = to_degrees(angle_threshold);
  const MeshEdges me = mesh_edges(mesh);
  const Index nF = mesh.num_triangles();
  std::vector<Vec3> normal(static_cast<size_t>(nF));
  for (Index f = 0; f < nF; ++f) {
    const Vec3 a = mesh.corner(f, 0);
    normal[f] = (mesh.corner(f, 1) - a).cross(mesh.corner(f, 2) - a);
  }
  const double to_deg = 180.0 / std::numbers::pi;
  // angle > threshold  <=>  n0 · n1 < cos(threshold) |n0| |n1|; the angle itself (atan2,
  // accurate near 0 and 180 degrees) is only computed for the edges kept.
  const double cos_threshold = std::cos(angle_threshold_deg / to_deg);
  // Half-edges in triangle order (cache-friendly whatever the mesh order), then the
  // picked edges sorted by id, which is the lexicographic (v0, v1) order.
  std::vector<std::pair<Index, double>> picked;
  for (Index h = 0; h < 3 * nF; ++h) {
    const Index m = me.mate[h];
    if (m < 0) {
      const Index e = me.halfedge2edge[h];
      if (me.halfedges[me.offsets[e]] == h) picked.emplace_back(e, 180.0);  // open or non-manifold
      continue;
    }
    if (m < h) continue;
    const Vec3& n0 = normal[h / 3];
    // Inconsistent pairs are measured as if consistent (one normal reversed).
    const bool same_direction = mesh.F(h / 3, h % 3) == mesh.F(m / 3, m % 3);
    const Vec3 n1 = same_direction ? Vec3(-normal[m / 3]) : normal[m / 3];
    const double d = n0.dot(n1);
    if (!(d < cos_threshold * std::sqrt(n0.squaredNorm() * n1.squaredNorm()))) continue;
    const double a = std::atan2(n0.cross(n1).norm(), d) * to_deg;
    if (a > angle_threshold_deg) picked.emplace_back(me.halfedge2edge[h], a);
  }
  std::sort(picked.begin(), picked.end());
  FeatureEdges fe;
  fe.edges.resize(static_cast<Eigen::Index>(picked.size()), 2);
  fe.angle_deg.resize(picked.size());
  for (size_t i = 0; i < picked.size(); ++i) {
    fe.edges.row(Eigen::Index(i)) = me.edges.row(picked[i].first);
    fe.angle_deg[i] = picked[i].second;
  }
  return fe;
}

Index count_feature_curves(const TriangleMesh& mesh, const FeatureEdges& features) {
  const auto nE = static_cast<Index>(features.edges.rows());
  Index nV = mesh.num_vertices();
  if (nE > 0) nV = std::max(nV, features.edges.maxCoeff() + 1);
  std::vector<Index> degree(static_cast<size_t>(nV), 0);
  for (Index e = 0; e < nE; ++e) {
    ++degree[features.edges(e, 0)];
    ++degree[features.edges(e, 1)];
  }
  // Edges meeting at a vertex of degree 2 belong to the same curve.
  std::vector<Index> parent(static_cast<size_t>(nE)), first(static_cast<size_t>(nV), -1);
  for (Index e = 0; e < nE; ++e) parent[e] = e;
  Index curves = nE;
  for (Index e = 0; e < nE; ++e)
    for (int k = 0; k < 2; ++k) {
      const Index v = features.edges(e, k);
      if (degree[v] != 2) continue;
      if (first[v] < 0)
        first[v] = e;
      else if (unite_sets(parent, first[v], e))
        --curves;
    }
  return curves;
}

Patches segment_patches(const TriangleMesh& mesh, const FeatureEdges& features) {
  const MeshEdges me = mesh_edges(mesh);
  const Index nF = mesh.num_triangles();
  std::vector<std::uint64_t> fkeys(static_cast<size_t>(features.edges.rows()));
  for (size_t i = 0; i < fkeys.size(); ++i)
    fkeys[i] = edge_key(features.edges(Eigen::Index(i), 0), features.edges(Eigen::Index(i), 1));
  if (!std::is_sorted(fkeys.begin(), fkeys.end())) std::sort(fkeys.begin(), fkeys.end());
  // Mesh edges come sorted the same way: one merge pass marks the feature ones.
  std::vector<std::uint8_t> crossable(static_cast<size_t>(me.num_edges()), 0);
  size_t j = 0;
  for (Index e = 0; e < me.num_edges(); ++e) {
    const std::uint64_t k = edge_key(me.edges(e, 0), me.edges(e, 1));
    while (j < fkeys.size() && fkeys[j] < k) ++j;
    const bool feature = j < fkeys.size() && fkeys[j] == k;
    crossable[e] = !feature && me.valence(e) == 2;
  }
  // Union-find in triangle order, roots = lowest triangle: patches come out numbered
  // by their lowest triangle.
  std::vector<Index> parent(static_cast<size_t>(nF));
  for (Index f = 0; f < nF; ++f) parent[f] = f;
  for (Index h = 0; h < 3 * nF; ++h) {
    const Index m = me.mate[h];
    if (m > h && crossable[me.halfedge2edge[h]]) unite_sets(parent, h / 3, m / 3);
  }
  Patches p;
  p.tri2patch.resize(static_cast<size_t>(nF));
  for (Index f = 0; f < nF; ++f) {
    const Index r = find_root(parent, f);
    p.tri2patch[f] = r == f ? p.count++ : p.tri2patch[r];
  }
  return p;
}

PatchSplit split_patches(const TriangleMesh& mesh, const Patches& patches) {
  const Index nF = mesh.num_triangles();
  const Index nV = mesh.num_vertices();
  OM_ASSERT(static_cast<Index>(patches.tri2patch.size()) == nF, "tri2patch must have #F entries");
  // Patches around each vertex: counting sort of corners by vertex, then sort + unique
  // inside each (small) bucket.
  std::vector<Index> start(static_cast<size_t>(nV) + 1, 0);
  for (Index f = 0; f < nF; ++f)
    for (int c = 0; c < 3; ++c) ++start[mesh.F(f, c) + 1];
  for (Index v = 0; v < nV; ++v) start[v + 1] += start[v];
  std::vector<Index> patch_of(static_cast<size_t>(start[nV]));
  {
    std::vector<Index> pos(start.begin(), start.end() - 1);
    for (Index f = 0; f < nF; ++f)
      for (int c = 0; c < 3; ++c) patch_of[pos[mesh.F(f, c)]++] = patches.tri2patch[f];
  }
  // Compact in place: vertex v's distinct patches go to [first[v], first[v + 1]), and
  // the split vertex of (v, patch) is its position there.
  std::vector<Index> first(static_cast<size_t>(nV) + 1, 0);
  Index n_split = 0;
  for (Index v = 0; v < nV; ++v) {
    auto b = patch_of.begin() + start[v], e = patch_of.begin() + start[v + 1];
    std::sort(b, e);
    e = std::unique(b, e);
    first[v] = n_split;
    for (auto it = b; it != e; ++it) patch_of[n_split++] = *it;
  }
  first[nV] = n_split;
  PatchSplit s;
  s.split2vertex.resize(static_cast<size_t>(n_split));
  s.mesh.V.resize(n_split, 3);
  for (Index v = 0; v < nV; ++v)
    for (Index i = first[v]; i < first[v + 1]; ++i) {
      s.split2vertex[i] = v;
      s.mesh.V.row(i) = mesh.V.row(v);
    }
  s.mesh.F.resize(nF, 3);
  for (Index f = 0; f < nF; ++f)
    for (int c = 0; c < 3; ++c) {
      const Index v = mesh.F(f, c);
      const auto b = patch_of.begin() + first[v], e = patch_of.begin() + first[v + 1];
      s.mesh.F(f, c) =
          first[v] + static_cast<Index>(std::lower_bound(b, e, patches.tri2patch[f]) - b);
    }
  return s;
}

}  // namespace octometric::surface
