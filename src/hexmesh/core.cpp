#include "hexmesh/core.hpp"

#include <algorithm>
#include <cmath>
#include <span>

#include "core/assert.hpp"
#include "core/disjoint_sets.hpp"
#include "hexmesh/quality.hpp"
#include "hexmesh/vertex_hexes.hpp"
#include "spatial/segment_triangle.hpp"

namespace octometric::hexmesh {
namespace {

// Two hexes of a conformal mesh share a face exactly when they share 4 vertices.
bool share_face(const HexMesh& mesh, Index a, Index b) {
  int common = 0;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) common += mesh.H(a, i) == mesh.H(b, j);
  return common >= 4;
}

bool has_vertex(const HexMesh& mesh, Index h, Index v) {
  for (int c = 0; c < 8; ++c)
    if (mesh.H(h, c) == v) return true;
  return false;
}

// The classes of "shares a face" among `hexes` (all around one vertex or one edge, so a
// shared face contains it).
int face_classes(const HexMesh& mesh, std::span<const Index> hexes) {
  std::vector<Index> parent = singleton_sets(Index(hexes.size()));
  int classes = int(hexes.size());
  for (size_t i = 0; i < hexes.size(); ++i)
    for (size_t j = i + 1; j < hexes.size(); ++j)
      if (share_face(mesh, hexes[i], hexes[j]) && unite_sets(parent, Index(i), Index(j))) --classes;
  return classes;
}

struct Split {
  std::vector<Index> in, out;
};

Split split(std::span<const Index> hexes, const std::vector<std::uint8_t>& in_core) {
  Split s;
  for (Index h : hexes) (in_core[size_t(h)] ? s.in : s.out).push_back(h);
  return s;
}

bool on_box(const HexMesh& mesh, Index v) {
  return !mesh.on_box.empty() && mesh.on_box[size_t(v)] != 0;
}

// The hexes around the first non-manifold edge at v (in the order of the core hexes'
// corners), else around v if v itself is not manifold, else none. Edges first: two hexes
// diagonally across an edge are repaired on the edge's ring, not on the whole vertex.
std::vector<Index> defect_at(const HexMesh& mesh, const VertexHexes& vh,
                             const std::vector<std::uint8_t>& in_core, Index v, bool& is_edge) {
  const auto around = vh.around(v);
  const Split s = split(around, in_core);
  is_edge = false;
  if (s.in.empty() || s.out.empty()) return {};
  for (Index h : s.in)
    for (const auto& e : kHexEdge) {
      const Index a = mesh.H(h, e[0]), b = mesh.H(h, e[1]);
      if (a != v && b != v) continue;
      const Index w = a == v ? b : a;
      if (on_box(mesh, v) && on_box(mesh, w)) continue;
      std::vector<Index> ring;
      for (Index g : around)
        if (has_vertex(mesh, g, w)) ring.push_back(g);
      if (face_classes(mesh, split(ring, in_core).in) > 1) {
        is_edge = true;
        return ring;
      }
    }
  if (face_classes(mesh, s.in) > 1 || (!on_box(mesh, v) && face_classes(mesh, s.out) > 1))
    return {around.begin(), around.end()};
  return {};
}

// Adds or removes the hexes of one defect, whichever changes the volume less (adding
// on a tie, and always when `add_only`).
void repair_defect(const HexMesh& mesh, const std::vector<Index>& hexes, bool add_only,
                   std::vector<std::uint8_t>& in_core, CoreReport& report) {
  double add = 0, remove = 0;
  for (Index h : hexes)
    (in_core[size_t(h)] ? remove : add) += std::abs(centre_jacobian(mesh, h).determinant());
  const bool adding = add_only || add <= remove;
  for (Index h : hexes) {
    if (bool(in_core[size_t(h)]) == adding) continue;
    in_core[size_t(h)] = adding ? 1 : 0;
    ++(adding ? report.added : report.removed);
  }
}

bool crosses_surface(const spatial::TriangleBVH& surface, const Vec3& p, const Vec3& q) {
  Box3 box;
  box.extend(p);
  box.extend(q);
  const surface::TriangleMesh& m = surface.mesh();
  for (Index t : surface.triangles_with_bounds_overlapping(box))
    if (spatial::segment_crosses_triangle(p, q, m.corner(t, 0), m.corner(t, 1), m.corner(t, 2)))
      return true;
  return false;
}

Vec3 centroid(const HexMesh& mesh, Index h) {
  Vec3 c = Vec3::Zero();
  for (int k = 0; k < 8; ++k) c += mesh.V.row(mesh.H(h, k)).transpose();
  return c / 8;
}

Index across(const HexFaces& faces, Index h, int f) {
  const Index q = faces.hex2face(h, f);
  return faces.face2hex(q, 0) == h ? faces.face2hex(q, 1) : faces.face2hex(q, 0);
}

// Whether hex h (outside the core) is a notch: see fill_notches.
bool is_notch(const HexMesh& mesh, const HexFaces& faces, const spatial::TriangleBVH& surface,
              const std::vector<std::uint8_t>& in_core, Index h) {
  constexpr int kOpposite[3][2] = {{0, 1}, {2, 4}, {3, 5}};  // kHexFace's opposite pairs
  for (const auto& pair : kOpposite) {
    const Index a = across(faces, h, pair[0]), b = across(faces, h, pair[1]);
    if (a < 0 || b < 0 || !in_core[size_t(a)] || !in_core[size_t(b)]) continue;
    if (!crosses_surface(surface, centroid(mesh, a), centroid(mesh, b))) return true;
  }
  return false;
}

}  // namespace

Index fill_notches(const HexMesh& mesh, const spatial::TriangleBVH& surface,
                   std::vector<std::uint8_t>& in_core) {
  OM_ASSERT(Index(in_core.size()) == mesh.hexes(), "core flags are not #H");
  const HexFaces faces = build_faces(mesh);
  Index added = 0;
  for (;;) {
    std::vector<char> fill(in_core.size(), 0);
#pragma omp parallel for schedule(dynamic, 256)
    for (std::ptrdiff_t h = 0; h < std::ptrdiff_t(mesh.hexes()); ++h)
      fill[size_t(h)] = !in_core[size_t(h)] && is_notch(mesh, faces, surface, in_core, Index(h));
    const Index found = Index(std::count(fill.begin(), fill.end(), char(1)));
    if (found == 0) return added;
    for (size_t h = 0; h < fill.size(); ++h)
      if (fill[h]) in_core[h] = 1;
    added += found;
  }
}

std::vector<Index> nonmanifold_core_vertices(const HexMesh& mesh,
                                             const std::vector<std::uint8_t>& in_core) {
  OM_ASSERT(Index(in_core.size()) == mesh.hexes(), "core flags are not #H");
  const VertexHexes vh = vertex_hexes(mesh);
  std::vector<Index> out;
  bool is_edge = false;
  for (Index v = 0; v < mesh.vertices(); ++v)
    if (!defect_at(mesh, vh, in_core, v, is_edge).empty()) out.push_back(v);
  return out;
}

CoreReport repair_core(const HexMesh& mesh, std::vector<std::uint8_t>& in_core,
                       int add_only_after) {
  OM_ASSERT(Index(in_core.size()) == mesh.hexes(), "core flags are not #H");
  CoreReport report;
  report.given = Index(std::count(in_core.begin(), in_core.end(), std::uint8_t(1)));
  const VertexHexes vh = vertex_hexes(mesh);
  for (bool found = true; found;) {
    found = false;
    const bool add_only = report.rounds >= add_only_after;
    report.add_only = report.add_only || add_only;
    for (Index v = 0; v < mesh.vertices(); ++v) {
      bool is_edge = false;
      const std::vector<Index> hexes = defect_at(mesh, vh, in_core, v, is_edge);
      if (hexes.empty()) continue;
      found = true;
      ++(is_edge ? report.edge_defects : report.vertex_defects);
      repair_defect(mesh, hexes, add_only, in_core, report);
    }
    ++report.rounds;
  }
  report.hexes = Index(std::count(in_core.begin(), in_core.end(), std::uint8_t(1)));
  return report;
}

}  // namespace octometric::hexmesh
