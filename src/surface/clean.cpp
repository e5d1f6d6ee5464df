#include "surface/clean.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "core/assert.hpp"
#include "core/compact_vertices.hpp"

namespace octometric::surface {
namespace {

// Zero area in floating point: the computed area is at the rounding level of the
// triangle's own size, whatever the absolute tolerance.
constexpr double kRoundingArea = 8 * std::numeric_limits<double>::epsilon();

bool degenerate(const TriangleMesh& mesh, Index f, double area_tolerance) {
  const Index a = mesh.F(f, 0), b = mesh.F(f, 1), c = mesh.F(f, 2);
  if (a == b || b == c || a == c) return true;
  const Vec3 pa = mesh.vertex(a), pb = mesh.vertex(b), pc = mesh.vertex(c);
  const Vec3 ab = pb - pa, bc = pc - pb, ca = pa - pc;
  const double area = 0.5 * ab.cross(-ca).norm();
  const double longest2 = std::max({ab.squaredNorm(), bc.squaredNorm(), ca.squaredNorm()});
  // Written so that NaN areas count as degenerate.
  return !(area > 0) || area < area_tolerance || !(area > kRoundingArea * longest2);
}

// Clears keep[f] for the triangles that repeat the vertex set of an earlier kept one;
// returns how many. Triangles bucketed by their lowest vertex (counting sort, triangle
// order kept), then compared on the two others inside each bucket.
Index drop_duplicate_triangles(const TriangleMesh& mesh, std::vector<std::uint8_t>& keep) {
  const Index nF = mesh.num_triangles();
  const Index nV = mesh.num_vertices();
  Index removed = 0;
  std::vector<Index> start(static_cast<size_t>(nV) + 1, 0);
  std::vector<std::uint64_t> rest(static_cast<size_t>(nF));  // (mid << 32) | high
  for (Index f = 0; f < nF; ++f) {
    if (!keep[f]) continue;
    Index t[3] = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
    for (Index v : t) OM_ASSERT(v >= 0 && v < nV, "triangle index out of range");
    std::sort(t, t + 3);
    rest[f] = (static_cast<std::uint64_t>(t[1]) << 32) | static_cast<std::uint64_t>(t[2]);
    ++start[t[0] + 1];
  }
  for (Index v = 0; v < nV; ++v) start[v + 1] += start[v];
  std::vector<Index> bucket(static_cast<size_t>(start[nV]));
  {
    std::vector<Index> pos(start.begin(), start.end() - 1);
    for (Index f = 0; f < nF; ++f)
      if (keep[f]) {
        const Index lo = std::min({mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)});
        bucket[pos[lo]++] = f;
      }
  }
  std::vector<std::pair<std::uint64_t, Index>> sorted;
  for (Index v = 0; v < nV; ++v) {
    const Index b = start[v], e = start[v + 1];
    if (e - b <= 16) {
      for (Index i = b + 1; i < e; ++i)
        for (Index j = b; j < i; ++j)
          if (keep[bucket[j]] && rest[bucket[j]] == rest[bucket[i]]) {
            keep[bucket[i]] = 0;
            ++removed;
            break;
          }
    } else {
      sorted.clear();
      for (Index i = b; i < e; ++i) sorted.emplace_back(rest[bucket[i]], bucket[i]);
      std::sort(sorted.begin(), sorted.end());
      for (size_t i = 1; i < sorted.size(); ++i)
        if (sorted[i].first == sorted[i - 1].first) {
          keep[sorted[i].second] = 0;
          ++removed;
        }
    }
  }
  return removed;
}

}  // namespace

CleanReport remove_degenerate_triangles(TriangleMesh& mesh, double area_tolerance) {
  const Index nF = mesh.num_triangles();
  const Index nV = mesh.num_vertices();
  CleanReport rep;
  std::vector<std::uint8_t> keep(static_cast<size_t>(nF), 1);
  for (Index f = 0; f < nF; ++f)
    if (degenerate(mesh, f, area_tolerance)) {
      keep[f] = 0;
      ++rep.removed_degenerate;
    }
  rep.removed_duplicate = drop_duplicate_triangles(mesh, keep);

  // Compact triangles (order kept) and vertices (order kept, unreferenced dropped).
  rep.tri_old2new.assign(static_cast<size_t>(nF), -1);
  std::vector<Index> kept_triangles;
  for (Index f = 0; f < nF; ++f)
    if (keep[f]) {
      rep.tri_old2new[f] = Index(kept_triangles.size());
      kept_triangles.push_back(f);
    }
  const Index n_tri = Index(kept_triangles.size());
  const VertexCompaction vertices = compact_vertices(
      nV, n_tri, 3, [&](Index t, int c) { return mesh.F(kept_triangles[size_t(t)], c); });
  const std::vector<Index>& v_old2new = vertices.old2new;
  rep.removed_unreferenced_vertices = nV - vertices.kept;

  TriangleMesh out;
  out.V.resize(vertices.kept, 3);
  for (Index v = 0; v < nV; ++v)
    if (v_old2new[v] >= 0) out.V.row(v_old2new[v]) = mesh.V.row(v);
  out.F.resize(n_tri, 3);
  for (Index t = 0; t < n_tri; ++t)
    for (int c = 0; c < 3; ++c) out.F(t, c) = v_old2new[mesh.F(kept_triangles[size_t(t)], c)];
  mesh = std::move(out);
  return rep;
}

}  // namespace octometric::surface
