#include "surface/topology.hpp"

#include "core/solid_angle.hpp"

#include <algorithm>
#include <cstdint>
#include <utility>

#include "core/assert.hpp"

// Everything below walks triangles in index order and joins classes with union-find
// (roots = lowest index, so results are deterministic and components come out ordered
// by lowest triangle). A breadth-first search would chase one dependent cache miss after
// another on meshes whose triangle order has no locality (shuffled STL soups); here the
// random accesses are independent and overlap.

namespace octometric::surface {
namespace {

// Sorts a small range in place; buckets of half-edges around one vertex hold a handful.
void sort_bucket(std::uint64_t* first, std::uint64_t* last) {
  if (last - first > 24) {
    std::sort(first, last);
    return;
  }
  for (std::uint64_t* i = first + 1; i < last; ++i) {
    const std::uint64_t key = *i;
    std::uint64_t* j = i;
    for (; j > first && *(j - 1) > key; --j) *j = *(j - 1);
    *j = key;
  }
}

// Union-find whose root is the lowest index of its class.
class UnionFind {
 public:
  explicit UnionFind(Index n) : parent_(static_cast<size_t>(n)) {
    for (Index i = 0; i < n; ++i) parent_[i] = i;
  }
  Index find(Index x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  void unite(Index a, Index b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b) std::swap(a, b);
    parent_[a] = b;
  }

 private:
  std::vector<Index> parent_;
};

// Union-find with a parity per element relative to its root (lowest index): the
// relative orientation of triangles joined across manifold edges. unite() returns false
// when the required parity contradicts the one already implied (not orientable).
class ParityUnionFind {
 public:
  explicit ParityUnionFind(Index n)
      : parent_(static_cast<size_t>(n)), parity_(static_cast<size_t>(n), 0) {
    for (Index i = 0; i < n; ++i) parent_[i] = i;
  }
  // Root of x and the parity of x relative to it; compresses the path.
  std::pair<Index, std::uint8_t> find(Index x) {
    Index r = x;
    std::uint8_t p = 0;
    while (parent_[r] != r) {
      p ^= parity_[r];
      r = parent_[r];
    }
    std::uint8_t py = p;  // parity of y relative to r
    for (Index y = x; y != r;) {
      const Index next = parent_[y];
      const auto pn = static_cast<std::uint8_t>(py ^ parity_[y]);
      parent_[y] = r;
      parity_[y] = py;
      y = next;
      py = pn;
    }
    return {r, p};
  }
  // Requires parity(a) ^ parity(b) == rel.
  bool unite(Index a, Index b, std::uint8_t rel) {
    const auto [ra, pa] = find(a);
    const auto [rb, pb] = find(b);
    if (ra == rb) return (pa ^ pb) == rel;
    const auto q = static_cast<std::uint8_t>(pa ^ pb ^ rel);
    if (ra < rb) {
      parent_[rb] = ra;
      parity_[rb] = q;
    } else {
      parent_[ra] = rb;
      parity_[ra] = q;
    }
    return true;
  }

 private:
  std::vector<Index> parent_;
  std::vector<std::uint8_t> parity_;
};

// True when the two half-edges of a manifold edge run in the same direction (an
// inconsistency, or a flip needed): same-direction half-edges start at the same vertex.
bool same_direction(const TriangleMesh& mesh, Index h, Index m) {
  return mesh.F(h / 3, h % 3) == mesh.F(m / 3, m % 3);
}

// 6 × signed volume contribution of triangle f relative to origin o.
double det6(const TriangleMesh& mesh, Index f, const Vec3& o) {
  const Vec3 a = mesh.corner(f, 0) - o, b = mesh.corner(f, 1) - o, c = mesh.corner(f, 2) - o;
  return a.dot(b.cross(c));
}

// Orientation regions: triangles joined across manifold edges, with the flips (parity)
// that make each region consistent relative to its lowest triangle.
struct OrientationRegions {
  std::vector<Index> tri2region;         // #F, regions numbered by lowest triangle
  std::vector<std::uint8_t> flip;        // #F, relative to the region's lowest triangle
  std::vector<std::uint8_t> orientable;  // #regions: no parity conflict
  std::vector<std::uint8_t> closed;      // #regions: every edge used exactly twice
  Index count = 0;
};

OrientationRegions orientation_regions(const TriangleMesh& mesh, const MeshEdges& me) {
  const Index nF = mesh.num_triangles();
  ParityUnionFind uf(nF);
  std::vector<std::uint8_t> tri_open(static_cast<size_t>(nF), 0);
  std::vector<Index> conflicts;
  for (Index h = 0; h < 3 * nF; ++h) {
    const Index m = me.mate[h];
    if (m < 0) {
      tri_open[h / 3] = 1;
    } else if (h < m && !uf.unite(h / 3, m / 3, same_direction(mesh, h, m))) {
      conflicts.push_back(h / 3);
    }
  }
  OrientationRegions r;
  r.tri2region.resize(static_cast<size_t>(nF));
  r.flip.resize(static_cast<size_t>(nF));
  for (Index f = 0; f < nF; ++f) {
    const auto [root, parity] = uf.find(f);
    if (root == f) {  // the lowest triangle of its region comes first
      r.tri2region[f] = r.count++;
      r.orientable.push_back(1);
      r.closed.push_back(1);
    }
    const Index reg = r.tri2region[root];
    r.tri2region[f] = reg;
    r.flip[f] = parity;
    if (tri_open[f]) r.closed[reg] = 0;
  }
  for (Index f : conflicts) r.orientable[r.tri2region[f]] = 0;
  return r;
}

}  // namespace

MeshEdges mesh_edges(const TriangleMesh& mesh) {
  const Index nF = mesh.num_triangles();
  const Index nV = mesh.num_vertices();
  OM_ASSERT(std::int64_t(nF) * 3 < std::int64_t(1) << 31, "mesh too large for 32-bit half-edges");
  const Index nH = 3 * nF;
  // Bucket half-edges by their lower vertex (counting sort), then sort each bucket by
  // (upper vertex, half-edge): the packed keys come out in lexicographic edge order.
  std::vector<Index> start(static_cast<size_t>(nV) + 1, 0);
  for (Index f = 0; f < nF; ++f)
    for (int c = 0; c < 3; ++c) {
      const Index a = mesh.F(f, c), b = mesh.F(f, (c + 1) % 3);
      OM_ASSERT(a >= 0 && a < nV && b >= 0 && b < nV, "triangle index out of range");
      ++start[std::min(a, b) + 1];
    }
  for (Index v = 0; v < nV; ++v) start[v + 1] += start[v];
  std::vector<std::uint64_t> key(static_cast<size_t>(nH));
  {
    std::vector<Index> pos(start.begin(), start.end() - 1);
    for (Index f = 0; f < nF; ++f)
      for (int c = 0; c < 3; ++c) {
        const Index a = mesh.F(f, c), b = mesh.F(f, (c + 1) % 3);
        const auto hi = static_cast<std::uint64_t>(std::max(a, b));
        key[pos[std::min(a, b)]++] = (hi << 32) | static_cast<std::uint64_t>(3 * f + c);
      }
  }
  MeshEdges me;
  me.halfedges.resize(static_cast<size_t>(nH));
  me.halfedge2edge.resize(static_cast<size_t>(nH));
  me.mate.resize(static_cast<size_t>(nH));
  me.offsets.reserve(static_cast<size_t>(nH) / 2 + 2);
  std::vector<Index> lo_of_edge, hi_of_edge;
  lo_of_edge.reserve(static_cast<size_t>(nH) / 2 + 1);
  hi_of_edge.reserve(static_cast<size_t>(nH) / 2 + 1);
  for (Index v = 0; v < nV; ++v) {
    sort_bucket(key.data() + start[v], key.data() + start[v + 1]);
    for (Index i = start[v]; i < start[v + 1];) {
      const std::uint64_t hi = key[i] >> 32;
      Index j = i + 1;
      while (j < start[v + 1] && key[j] >> 32 == hi) ++j;
      const auto e = static_cast<Index>(me.offsets.size());
      me.offsets.push_back(i);
      lo_of_edge.push_back(v);
      hi_of_edge.push_back(static_cast<Index>(hi));
      for (Index k = i; k < j; ++k) {
        const auto h = static_cast<Index>(key[k] & 0xffffffffu);
        me.halfedges[k] = h;
        me.halfedge2edge[h] = e;
        me.mate[h] = -1;
      }
      if (j - i == 2) {
        me.mate[me.halfedges[i]] = me.halfedges[i + 1];
        me.mate[me.halfedges[i + 1]] = me.halfedges[i];
      }
      i = j;
    }
  }
  me.offsets.push_back(nH);
  const auto nE = static_cast<Index>(lo_of_edge.size());
  me.edges.resize(nE, 2);
  for (Index e = 0; e < nE; ++e) {
    me.edges(e, 0) = lo_of_edge[e];
    me.edges(e, 1) = hi_of_edge[e];
  }
  return me;
}

namespace {

// Joins the triangles across every edge (`tri`: the components) and the corners at both
// ends of each manifold edge (`corner`: the corner classes left are the fans around each
// vertex); counts the manifold edges whose two triangles disagree.
void join_across_edges(const TriangleMesh& mesh, const MeshEdges& me, UnionFind& tri,
                       UnionFind& corner, TopologyReport& rep) {
  const Index nF = mesh.num_triangles();
  for (Index h = 0; h < 3 * nF; ++h) {
    const Index m = me.mate[h];
    if (m < h) continue;  // no mate, or seen from the other side
    const Index f = h / 3, g = m / 3;
    const bool same = same_direction(mesh, h, m);
    if (same) ++rep.inconsistent_edges;
    tri.unite(f, g);
    const Index a0 = h, b0 = 3 * f + (h % 3 + 1) % 3;
    const Index a1 = m, b1 = 3 * g + (m % 3 + 1) % 3;
    corner.unite(a0, same ? a1 : b1);
    corner.unite(b0, same ? b1 : a1);
  }
  // Non-manifold edges join components too (but neither fans nor orientation).
  for (Index e = 0; e < me.num_edges(); ++e)
    if (me.valence(e) > 2)
      for (Index i = me.offsets[e] + 1; i < me.offsets[e + 1]; ++i)
        tri.unite(me.halfedges[me.offsets[e]] / 3, me.halfedges[i] / 3);
}

// Numbers the components by lowest triangle (the root comes first in index order):
// rep.tri2component, rep.components, one empty rep.component each; returns each
// component's lowest triangle.
std::vector<Index> number_components(Index nF, UnionFind& tri, TopologyReport& rep) {
  rep.tri2component.resize(static_cast<size_t>(nF));
  std::vector<Index> root_triangle;
  for (Index f = 0; f < nF; ++f) {
    const Index r = tri.find(f);
    if (r == f) {
      rep.tri2component[f] = static_cast<Index>(root_triangle.size());
      root_triangle.push_back(f);
    }
    rep.tri2component[f] = rep.tri2component[r];
  }
  rep.components = static_cast<Index>(root_triangle.size());
  rep.component.assign(static_cast<size_t>(rep.components), ComponentReport{});
  return root_triangle;
}

// Per-component counts the Euler characteristic and the closure need.
struct ComponentCounts {
  std::vector<Index> edges, nonmanifold_edges, fans;
  std::vector<double> vol6;  ///< 6 × signed volume
};

// Per component: triangles, edges, open and non-manifold edges (each counted once, also
// into the mesh's totals) and 6 × the signed volume relative to its lowest triangle's
// first corner.
void count_triangles_and_edges(const TriangleMesh& mesh, const MeshEdges& me,
                               const std::vector<Index>& root_triangle, TopologyReport& rep,
                               ComponentCounts& counts) {
  const Index nF = mesh.num_triangles();
  const auto nC = static_cast<size_t>(rep.components);
  counts.edges.assign(nC, 0);
  counts.nonmanifold_edges.assign(nC, 0);
  counts.vol6.assign(nC, 0.0);
  std::vector<Vec3> origin(nC);
  for (size_t c = 0; c < nC; ++c) origin[c] = mesh.corner(root_triangle[c], 0);
  for (Index f = 0; f < nF; ++f) {
    const Index comp = rep.tri2component[f];
    ComponentReport& cr = rep.component[comp];
    ++cr.triangles;
    counts.vol6[comp] += det6(mesh, f, origin[comp]);
    for (int c = 0; c < 3; ++c) {
      const Index h = 3 * f + c;
      const Index m = me.mate[h];
      if (m >= 0) {
        if (h < m) ++counts.edges[comp];
        continue;
      }
      const Index e = me.halfedge2edge[h];
      if (me.valence(e) == 1) {
        ++counts.edges[comp];
        ++cr.open_edges;
        ++rep.open_edges;
      } else if (me.halfedges[me.offsets[e]] == h) {  // non-manifold, counted once
        ++counts.edges[comp];
        ++counts.nonmanifold_edges[comp];
        ++rep.nonmanifold_edges;
      }
    }
  }
}

// Fans per vertex and per component; vertices per component (a vertex shared by
// components, necessarily non-manifold, counts in each); unreferenced and non-manifold
// vertices.
void count_fans_and_vertices(const TriangleMesh& mesh, UnionFind& corner, TopologyReport& rep,
                             ComponentCounts& counts) {
  const Index nF = mesh.num_triangles();
  const Index nV = mesh.num_vertices();
  std::vector<Index> fans(static_cast<size_t>(nV), 0);
  counts.fans.assign(static_cast<size_t>(rep.components), 0);
  for (Index i = 0; i < 3 * nF; ++i)
    if (corner.find(i) == i) {
      ++fans[mesh.F(i / 3, i % 3)];
      ++counts.fans[rep.tri2component[i / 3]];
    }
  std::vector<std::pair<Index, Index>> shared;  // (vertex, component) at non-manifold vertices
  for (Index i = 0; i < 3 * nF; ++i)
    if (corner.find(i) == i) {
      const Index v = mesh.F(i / 3, i % 3), comp = rep.tri2component[i / 3];
      if (fans[v] == 1)
        ++rep.component[comp].vertices;
      else
        shared.emplace_back(v, comp);
    }
  std::sort(shared.begin(), shared.end());
  shared.erase(std::unique(shared.begin(), shared.end()), shared.end());
  for (const auto& [v, comp] : shared) ++rep.component[comp].vertices;
  for (Index v = 0; v < nV; ++v) {
    if (fans[v] == 0) ++rep.unreferenced_vertices;
    if (fans[v] > 1) ++rep.nonmanifold_vertices;
  }
}

// Orientability: a parity conflict in any orientation region of the component.
void mark_non_orientable(const TriangleMesh& mesh, const MeshEdges& me, TopologyReport& rep) {
  const Index nF = mesh.num_triangles();
  const OrientationRegions regions = orientation_regions(mesh, me);
  std::vector<std::uint8_t> region_seen(static_cast<size_t>(regions.count), 0);
  for (Index f = 0; f < nF; ++f) {
    const Index reg = regions.tri2region[f];
    if (region_seen[reg]) continue;
    region_seen[reg] = 1;
    if (!regions.orientable[reg]) rep.component[rep.tri2component[f]].orientable = false;
  }
}

// Per component: the signed volume, whether it is closed and, for a closed orientable
// one, its genus from the Euler characteristic χ = V − E + F (fans counting as vertices).
void finish_components(const ComponentCounts& counts, TopologyReport& rep) {
  for (Index comp = 0; comp < rep.components; ++comp) {
    ComponentReport& cr = rep.component[comp];
    cr.signed_volume = counts.vol6[comp] / 6.0;
    cr.closed = cr.open_edges == 0 && counts.nonmanifold_edges[comp] == 0;
    if (cr.closed && cr.orientable) {
      const Index chi = counts.fans[comp] - counts.edges[comp] + cr.triangles;
      if (chi <= 2 && (2 - chi) % 2 == 0) cr.genus = (2 - chi) / 2;
    }
  }
}

}  // namespace

TopologyReport analyze_topology(const TriangleMesh& mesh) {
  const Index nF = mesh.num_triangles();
  const MeshEdges me = mesh_edges(mesh);
  TopologyReport rep;
  UnionFind tri(nF), corner(3 * nF);
  join_across_edges(mesh, me, tri, corner, rep);
  const std::vector<Index> root_triangle = number_components(nF, tri, rep);
  ComponentCounts counts;
  count_triangles_and_edges(mesh, me, root_triangle, rep, counts);
  count_fans_and_vertices(mesh, corner, rep, counts);
  mark_non_orientable(mesh, me, rep);
  finish_components(counts, rep);
  return rep;
}

namespace {

// For each closed orientable region: how many other closed orientable regions enclose
// it. Region r is nested in s when every one of up to kSamples of its vertices (spread
// over its triangles) lies inside s by the exact winding number of s (|w| > 1/2, whatever
// s's orientation): a part that crosses s (an overlapping assembly part) is not nested.
// Candidates whose bounding box does not contain r's are skipped, so well-separated parts
// cost nothing.
std::vector<int> nesting_depth(const TriangleMesh& mesh, const OrientationRegions& regions) {
  constexpr size_t kSamples = 32;
  const auto nR = static_cast<size_t>(regions.count);
  std::vector<int> depth(nR, 0);
  std::vector<Index> shells;
  for (size_t r = 0; r < nR; ++r)
    if (regions.closed[r] && regions.orientable[r]) shells.push_back(Index(r));
  if (shells.size() < 2) return depth;
  std::vector<std::vector<Index>> tris(nR);
  std::vector<Box3> box(nR);
  for (Index f = 0; f < mesh.num_triangles(); ++f) {
    const auto r = size_t(regions.tri2region[f]);
    if (!(regions.closed[r] && regions.orientable[r])) continue;
    tris[r].push_back(f);
    for (int c = 0; c < 3; ++c) box[r].extend(mesh.corner(f, c));
  }
  auto inside = [&](const Vec3& p, Index s) {
    double omega = 0;
    for (Index f : tris[size_t(s)]) {  // with the region's consistent orientation
      const double o =
          triangle_solid_angle(p, mesh.corner(f, 0), mesh.corner(f, 1), mesh.corner(f, 2));
      omega += regions.flip[f] ? -o : o;
    }
    return std::abs(omega) > 2 * std::numbers::pi;
  };
  for (Index r : shells) {
    const auto& own = tris[size_t(r)];
    const Box3& rb = box[size_t(r)];
    for (Index s : shells) {
      const Box3& b = box[size_t(s)];
      if (s == r || (rb.min.array() < b.min.array()).any() ||
          (rb.max.array() > b.max.array()).any())
        continue;
      const size_t samples = std::min(kSamples, own.size());
      bool nested = true;
      for (size_t k = 0; k < samples && nested; ++k)
        nested = inside(mesh.corner(own[k * own.size() / samples], 0), s);
      depth[size_t(r)] += nested;
    }
  }
  return depth;
}

}  // namespace

Index orient_consistently(TriangleMesh& mesh) {
  const MeshEdges me = mesh_edges(mesh);
  const OrientationRegions regions = orientation_regions(mesh, me);
  const Index nF = mesh.num_triangles();
  const auto nR = static_cast<size_t>(regions.count);
  // Per region: volume with the flips applied (closed regions), flips and size (others).
  std::vector<double> vol6(nR, 0.0);
  std::vector<Vec3> origin(nR);
  std::vector<Index> size(nR, 0), flips(nR, 0);
  std::vector<std::uint8_t> started(nR, 0);
  for (Index f = 0; f < nF; ++f) {
    const Index reg = regions.tri2region[f];
    if (!started[reg]) {
      started[reg] = 1;
      origin[reg] = mesh.corner(f, 0);
    }
    ++size[reg];
    flips[reg] += regions.flip[f];
    if (regions.closed[reg] && regions.orientable[reg]) {
      const double d = det6(mesh, f, origin[reg]);
      vol6[reg] += regions.flip[f] ? -d : d;
    }
  }
  // A closed shell nested in an odd number of other closed shells bounds a cavity: it
  // faces inward (negative volume); at even depth it faces outward.
  const std::vector<int> depth = nesting_depth(mesh, regions);
  std::vector<std::uint8_t> invert(nR, 0);
  for (size_t r = 0; r < nR; ++r)
    invert[r] = regions.closed[r] && regions.orientable[r]
                    ? (vol6[r] < 0) != (depth[r] % 2 == 1)
                    : 2 * std::int64_t(flips[r]) > std::int64_t(size[r]);
  Index flipped = 0;
  for (Index f = 0; f < nF; ++f)
    if (regions.flip[f] != invert[regions.tri2region[f]]) {
      std::swap(mesh.F(f, 1), mesh.F(f, 2));
      ++flipped;
    }
  return flipped;
}

}  // namespace octometric::surface
