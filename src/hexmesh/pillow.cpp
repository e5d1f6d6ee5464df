#include "hexmesh/pillow.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/assert.hpp"
#include "core/disjoint_sets.hpp"
#include "core/error.hpp"
#include "hexmesh/quality.hpp"
#include "hexmesh/vertex_hexes.hpp"

namespace octometric::hexmesh {
namespace {

// A quad of S's surface: local face `face` of S hex `hex` (the other side is outside S
// or the box).
struct SurfaceQuad {
  Index quad;
  Index hex;
  int face;
};

// The copies planned for one shrink set. A corner is (position of its hex in the list of
// S hexes) × 8 + corner; a fan is the set of corners joined through faces inside S, named
// by its lowest corner (the disjoint-sets root).
struct Plan {
  std::vector<Index> s_hexes;        // S's hexes, ascending
  std::vector<Index> s_index;        // #H: position in s_hexes, or -1
  std::vector<Index> fan;            // per corner: its root
  std::vector<Index> copy_of_fan;    // per corner id of a root: copy number, or -1
  std::vector<Index> copy_vertex;    // per copy: the vertex it copies
  std::vector<Vec3> copy_position;   // per copy
  std::vector<SurfaceQuad> surface;  // in quad order
};

int local_face(const HexFaces& faces, Index h, Index q) {
  for (int f = 0; f < 6; ++f)
    if (faces.hex2face(h, f) == q) return f;
  OM_ASSERT(false, "quad not among its hex's faces");
  return -1;
}

int local_corner(const HexMesh& mesh, Index h, Index v) {
  for (int c = 0; c < 8; ++c)
    if (mesh.H(h, c) == v) return c;
  OM_ASSERT(false, "vertex not among its hex's corners");
  return -1;
}

Vec3 point(const HexMesh& mesh, Index v) {
  return mesh.V.row(v).transpose();
}

Vec3 centroid(const HexMesh& mesh, Index h) {
  Vec3 c = Vec3::Zero();
  for (int k = 0; k < 8; ++k) c += point(mesh, mesh.H(h, k));
  return c / 8;
}

void sort_unique(std::vector<Index>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

Plan plan_copies(const HexMesh& mesh, const HexFaces& faces, const std::vector<char>& in_s,
                 double fraction) {
  Plan p;
  p.s_index.assign(size_t(mesh.hexes()), -1);
  for (Index h = 0; h < mesh.hexes(); ++h)
    if (in_s[size_t(h)]) {
      p.s_index[size_t(h)] = Index(p.s_hexes.size());
      p.s_hexes.push_back(h);
    }
  const Index corners = Index(p.s_hexes.size()) * 8;
  p.fan = singleton_sets(corners);

  // Fans: corners of S hexes joined across the faces inside S; the rest is surface.
  for (Index q = 0; q < Index(faces.quad.rows()); ++q) {
    const Index h0 = faces.face2hex(q, 0), h1 = faces.face2hex(q, 1);
    const bool s0 = in_s[size_t(h0)], s1 = h1 >= 0 && in_s[size_t(h1)];
    if (s0 && s1) {
      for (int k = 0; k < 4; ++k) {
        const Index v = faces.quad(q, k);
        unite_sets(p.fan, p.s_index[size_t(h0)] * 8 + local_corner(mesh, h0, v),
                   p.s_index[size_t(h1)] * 8 + local_corner(mesh, h1, v));
      }
    } else if (s0 || s1) {
      const Index h = s0 ? h0 : h1;
      p.surface.push_back({q, h, local_face(faces, h, q)});
    }
  }
  for (Index c = 0; c < corners; ++c) find_root(p.fan, c);

  // Per fan: does it touch the surface, and where its hexes' centroids are on average.
  std::vector<char> on_surface(size_t(corners), 0);
  for (const SurfaceQuad& sq : p.surface)
    for (int k = 0; k < 4; ++k)
      on_surface[size_t(p.fan[size_t(p.s_index[size_t(sq.hex)] * 8 + kHexFace[sq.face][k])])] = 1;
  std::vector<Vec3> toward(size_t(corners), Vec3::Zero());
  std::vector<int> fan_size(size_t(corners), 0);
  for (Index c = 0; c < corners; ++c) {
    const Index root = p.fan[size_t(c)];
    if (!on_surface[size_t(root)]) continue;
    const Index h = p.s_hexes[size_t(c / 8)];
    toward[size_t(root)] += centroid(mesh, h) - point(mesh, mesh.H(h, int(c % 8)));
    ++fan_size[size_t(root)];
  }
  p.copy_of_fan.assign(size_t(corners), -1);
  for (Index c = 0; c < corners; ++c) {
    if (p.fan[size_t(c)] != c || !on_surface[size_t(c)]) continue;
    const Index v = mesh.H(p.s_hexes[size_t(c / 8)], int(c % 8));
    p.copy_of_fan[size_t(c)] = Index(p.copy_vertex.size());
    p.copy_vertex.push_back(v);
    p.copy_position.push_back(point(mesh, v) + fraction * toward[size_t(c)] / fan_size[size_t(c)]);
  }
  return p;
}

// The pillowed mesh of a plan: S's hexes reconnected to the copies, then one layer hex per
// surface quad, the copy quad at its bottom (counter-clockwise seen from outside the S
// hex, which is the layer's side) and the original quad on top.
HexMesh apply_plan(const HexMesh& mesh, const Plan& plan) {
  const Index nv = mesh.vertices(), nh = mesh.hexes();
  const Index copies = Index(plan.copy_vertex.size()), layers = Index(plan.surface.size());
  const auto copy_at = [&](Index s, int corner) {
    const Index k = plan.copy_of_fan[size_t(plan.fan[size_t(s * 8 + corner)])];
    return k < 0 ? Index(-1) : nv + k;
  };
  HexMesh out;
  out.box = mesh.box;
  out.V.resize(nv + copies, 3);
  out.V.topRows(nv) = mesh.V;
  for (Index k = 0; k < copies; ++k) out.V.row(nv + k) = plan.copy_position[size_t(k)].transpose();
  out.on_box = mesh.on_box;
  out.on_box.resize(size_t(nv + copies), 0);
  out.H.resize(nh + layers, 8);
  out.H.topRows(nh) = mesh.H;
  out.level = mesh.level;
  out.level.resize(size_t(nh + layers));
  for (Index s = 0; s < Index(plan.s_hexes.size()); ++s)
    for (int c = 0; c < 8; ++c) {
      const Index copy = copy_at(s, c);
      if (copy >= 0) out.H(plan.s_hexes[size_t(s)], c) = copy;
    }
  for (Index i = 0; i < layers; ++i) {
    const SurfaceQuad& sq = plan.surface[size_t(i)];
    const Index row = nh + i;
    for (int k = 0; k < 4; ++k) {
      const int corner = kHexFace[sq.face][k];
      const Index copy = copy_at(plan.s_index[size_t(sq.hex)], corner);
      OM_ASSERT(copy >= 0, "surface corner without a copy");
      out.H(row, k) = copy;
      out.H(row, 4 + k) = mesh.H(sq.hex, corner);
    }
    out.level[size_t(row)] = mesh.level[size_t(sq.hex)];
  }
  return out;
}

// The three neighbours of each corner along the hex's edges, ordered so that the edge
// vectors are right-handed for a positively oriented hex (as in quality.cpp).
constexpr int kCornerNeighbours[8][3] = {{1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7},
                                         {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3}};

// Where the changed hexes (S's and the layers) came out inverted: the vertices whose
// copies make a corner's scaled Jacobian ≤ 0 (copies at the corner or its neighbours,
// and a layer's original corner above its own copy), as original vertex ids.
std::vector<Index> inverted_at(const HexMesh& mesh, const HexMesh& out, const Plan& plan) {
  std::vector<Index> changed = plan.s_hexes;
  for (Index h = mesh.hexes(); h < out.hexes(); ++h) changed.push_back(h);
  std::vector<char> inverted(changed.size(), 0);
#pragma omp parallel for schedule(static) if (changed.size() >= 4096)
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(changed.size()); ++i)
    inverted[size_t(i)] = !(min_scaled_jacobian(out, changed[size_t(i)]) > 0);
  const Index nv = mesh.vertices();
  std::vector<Index> vertices;
  for (size_t i = 0; i < changed.size(); ++i) {
    if (!inverted[i]) continue;
    const Index h = changed[i];
    for (int c = 0; c < 8; ++c) {
      const Vec3 x = point(out, out.H(h, c));
      Vec3 e[3];
      bool degenerate = false;
      for (int k = 0; k < 3; ++k) {
        e[k] = point(out, out.H(h, kCornerNeighbours[c][k])) - x;
        degenerate = degenerate || !(e[k].norm() > 0);
      }
      if (!degenerate && e[0].dot(e[1].cross(e[2])) > 0) continue;
      const Index ids[4] = {out.H(h, c), out.H(h, kCornerNeighbours[c][0]),
                            out.H(h, kCornerNeighbours[c][1]), out.H(h, kCornerNeighbours[c][2])};
      for (Index w : ids)
        if (w >= nv) vertices.push_back(plan.copy_vertex[size_t(w - nv)]);
      if (h >= mesh.hexes() && c >= 4) vertices.push_back(out.H(h, c));
    }
  }
  sort_unique(vertices);
  return vertices;
}

}  // namespace

PillowReport pillow(HexMesh& mesh, const std::vector<char>& shrink_set, double fraction,
                    const std::vector<char>* growable, bool repair) {
  if (!(fraction > 0 && fraction < 1)) {
    std::ostringstream s;
    s << "pillow fraction = " << fraction << ": must be in (0, 1)";
    throw BadOption(s.str());
  }
  OM_ASSERT(Index(shrink_set.size()) == mesh.hexes(), "shrink set size is not #H");
  OM_ASSERT(!growable || Index(growable->size()) == mesh.hexes(), "growable size is not #H");
  PillowReport report;
  std::vector<char>& in_s = report.shrink_set;
  in_s.assign(shrink_set.size(), 0);
  for (size_t h = 0; h < shrink_set.size(); ++h) in_s[h] = shrink_set[h] != 0;
  report.given = Index(std::count(in_s.begin(), in_s.end(), 1));
  if (report.given == 0) return report;

  const HexFaces faces = build_faces(mesh);
  VertexHexes around;
  // Hexes taken out of S by opening never come back: with closing only adding and
  // opening only removing for good, every pass changes S and the loop ends.
  std::vector<char> removed(in_s.size(), 0);
  for (;;) {
    const Plan plan = plan_copies(mesh, faces, in_s, fraction);
    HexMesh out = apply_plan(mesh, plan);
    const std::vector<Index> bad = inverted_at(mesh, out, plan);
    if (bad.empty() || !repair) {
      report.inverted_vertices = Index(bad.size());
      report.shrink_hexes = Index(plan.s_hexes.size());
      report.surface_quads = Index(plan.surface.size());
      report.new_vertices = Index(plan.copy_vertex.size());
      std::vector<Index> copied = plan.copy_vertex;
      std::sort(copied.begin(), copied.end());
      for (size_t i = 1; i < copied.size(); ++i)
        if (copied[i] == copied[i - 1] && (i == 1 || copied[i - 1] != copied[i - 2]))
          ++report.split_vertices;
      mesh = std::move(out);
      break;
    }
    if (around.start.empty()) around = vertex_hexes(mesh);
    // Decisions on the set as planned; the changes of one pass apply together (closing
    // adds hexes outside it, opening removes hexes of it: never the same hex).
    const std::vector<char> planned = in_s;
    for (Index v : bad) {
      const Index* first = around.hex.data() + around.start[size_t(v)];
      const Index* last = around.hex.data() + around.start[size_t(v) + 1];
      bool can_close = false;
      for (const Index* h = first; h != last; ++h)
        if (!planned[size_t(*h)]) {
          can_close = true;
          if (removed[size_t(*h)] || (growable && !(*growable)[size_t(*h)])) {
            can_close = false;
            break;
          }
        }
      for (const Index* h = first; h != last; ++h) {
        if (can_close && !planned[size_t(*h)] && !in_s[size_t(*h)]) {
          in_s[size_t(*h)] = 1;
          ++report.closed_hexes;
        } else if (!can_close && planned[size_t(*h)] && !removed[size_t(*h)]) {
          in_s[size_t(*h)] = 0;
          removed[size_t(*h)] = 1;
          ++report.opened_hexes;
        }
      }
    }
  }
  return report;
}

}  // namespace octometric::hexmesh
