#include "hexmesh/dice.hpp"

#include <algorithm>
#include <cstdint>

namespace octometric::hexmesh {
namespace {

// Corner c of the unit cube in VTK order, as 0/1 coordinates.
constexpr int kCornerOffset[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                     {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};

// Local face (kHexFace order) of the lattice points with coordinate `axis` at side 0 or 2.
int face_at(int axis, int side) {
  static constexpr int kFace[3][2] = {{5, 3}, {2, 4}, {0, 1}};  // -x +x, -y +y, -z +z
  return kFace[axis][side / 2];
}

// Local corner at lattice point (i, j, k) ∈ {0, 2}³.
int corner_at(int i, int j, int k) {
  for (int c = 0; c < 8; ++c)
    if (2 * kCornerOffset[c][0] == i && 2 * kCornerOffset[c][1] == j &&
        2 * kCornerOffset[c][2] == k)
      return c;
  return -1;
}

// Local edge joining corners a and b.
int edge_between(int a, int b) {
  for (int e = 0; e < 12; ++e)
    if ((kHexEdge[e][0] == a && kHexEdge[e][1] == b) ||
        (kHexEdge[e][0] == b && kHexEdge[e][1] == a))
      return e;
  return -1;
}

// What each point of a hex's 3×3×3 lattice is: a corner, an edge, a face or the centre,
// with its local number.
struct LatticePoint {
  enum Kind { corner, edge, face, centre } kind;
  int local;
};

LatticePoint lattice_point(int i, int j, int k) {
  const int p[3] = {i, j, k};
  int odd = 0, odd_axis = -1, even_axis = -1;
  for (int a = 0; a < 3; ++a) {
    if (p[a] == 1) {
      ++odd;
      odd_axis = a;
    } else {
      even_axis = a;
    }
  }
  if (odd == 0) return {LatticePoint::corner, corner_at(i, j, k)};
  if (odd == 3) return {LatticePoint::centre, 0};
  if (odd == 2) return {LatticePoint::face, face_at(even_axis, p[even_axis])};
  int lo[3] = {i, j, k}, hi[3] = {i, j, k};
  lo[odd_axis] = 0;
  hi[odd_axis] = 2;
  return {LatticePoint::edge,
          edge_between(corner_at(lo[0], lo[1], lo[2]), corner_at(hi[0], hi[1], hi[2]))};
}

// Each hex's 12 edges as (low id << 32 | high id) keys, and the unique ones sorted: the
// build_edges order.
struct EdgeKeys {
  std::vector<std::uint64_t> of_hex;  ///< #H × 12
  std::vector<std::uint64_t> sorted;  ///< #E
};

EdgeKeys edge_keys(const HexMesh& mesh) {
  const Index nh = mesh.hexes();
  EdgeKeys k;
  k.of_hex.resize(size_t(nh) * 12);
  const auto key = [](Index a, Index b) {
    if (a > b) std::swap(a, b);
    return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
  };
  for (Index h = 0; h < nh; ++h)
    for (int e = 0; e < 12; ++e)
      k.of_hex[size_t(h) * 12 + size_t(e)] =
          key(mesh.H(h, kHexEdge[e][0]), mesh.H(h, kHexEdge[e][1]));
  k.sorted = k.of_hex;
  std::sort(k.sorted.begin(), k.sorted.end());
  k.sorted.erase(std::unique(k.sorted.begin(), k.sorted.end()), k.sorted.end());
  return k;
}

// The diced mesh's vertices: the old ones, then the edge midpoints, the face centres and
// the hex centres; each new one on the box faces that all its parents are on.
void diced_vertices(const HexMesh& mesh, const std::vector<std::uint64_t>& edges,
                    const HexFaces& faces, HexMesh& out) {
  const Index nv = mesh.vertices(), nh = mesh.hexes();
  const Index ne = Index(edges.size()), nq = Index(faces.quad.rows());
  out.V.resize(nv + ne + nq + nh, 3);
  out.on_box.resize(size_t(out.V.rows()));
  out.V.topRows(nv) = mesh.V;
  std::copy(mesh.on_box.begin(), mesh.on_box.end(), out.on_box.begin());
  for (Index e = 0; e < ne; ++e) {
    const Index a = Index(edges[size_t(e)] >> 32), b = Index(edges[size_t(e)] & 0xffffffffu);
    out.V.row(nv + e) = 0.5 * (mesh.V.row(a) + mesh.V.row(b));
    out.on_box[size_t(nv + e)] = mesh.on_box[size_t(a)] & mesh.on_box[size_t(b)];
  }
  for (Index q = 0; q < nq; ++q) {
    std::uint8_t bits = 0x3f;
    Eigen::RowVector3d sum = Eigen::RowVector3d::Zero();
    for (int k = 0; k < 4; ++k) {
      sum += mesh.V.row(faces.quad(q, k));
      bits &= mesh.on_box[size_t(faces.quad(q, k))];
    }
    out.V.row(nv + ne + q) = 0.25 * sum;
    out.on_box[size_t(nv + ne + q)] = bits;
  }
  for (Index h = 0; h < nh; ++h) {
    std::uint8_t bits = 0x3f;
    Eigen::RowVector3d sum = Eigen::RowVector3d::Zero();
    for (int c = 0; c < 8; ++c) {
      sum += mesh.V.row(mesh.H(h, c));
      bits &= mesh.on_box[size_t(mesh.H(h, c))];
    }
    out.V.row(nv + ne + nq + h) = 0.125 * sum;
    out.on_box[size_t(nv + ne + nq + h)] = bits;
  }
}

// The 8 children of each hex (hex h's child c, at corner c, is row 8 h + c), over the
// vertices of diced_vertices, one level finer.
void diced_hexes(const HexMesh& mesh, const EdgeKeys& keys, const HexFaces& faces, HexMesh& out) {
  const Index nv = mesh.vertices(), nh = mesh.hexes();
  const Index ne = Index(keys.sorted.size()), nq = Index(faces.quad.rows());
  LatticePoint lattice[3][3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) lattice[i][j][k] = lattice_point(i, j, k);
  const std::vector<std::uint64_t>& edges = keys.sorted;
  out.H.resize(8 * nh, 8);
  out.level.resize(size_t(8 * nh));
#pragma omp parallel for schedule(static) if (nh >= 16384)
  for (std::ptrdiff_t hh = 0; hh < std::ptrdiff_t(nh); ++hh) {
    const Index h = Index(hh);
    const auto id = [&](const LatticePoint& p) -> Index {
      switch (p.kind) {
        case LatticePoint::corner:
          return mesh.H(h, p.local);
        case LatticePoint::edge: {
          const std::uint64_t k = keys.of_hex[size_t(h) * 12 + size_t(p.local)];
          return nv + Index(std::lower_bound(edges.begin(), edges.end(), k) - edges.begin());
        }
        case LatticePoint::face:
          return nv + ne + faces.hex2face(h, p.local);
        case LatticePoint::centre:
          break;
      }
      return nv + ne + nq + h;
    };
    for (int c = 0; c < 8; ++c) {
      const Index row = 8 * h + c;
      for (int k = 0; k < 8; ++k)
        out.H(row, k) = id(lattice[kCornerOffset[c][0] + kCornerOffset[k][0]]
                                  [kCornerOffset[c][1] + kCornerOffset[k][1]]
                                  [kCornerOffset[c][2] + kCornerOffset[k][2]]);
      out.level[size_t(row)] = mesh.level[size_t(h)] + 1;
    }
  }
}

}  // namespace

void dice(HexMesh& mesh) {
  const EdgeKeys keys = edge_keys(mesh);
  const HexFaces faces = build_faces(mesh);
  HexMesh out;
  out.box = mesh.box;
  diced_vertices(mesh, keys.sorted, faces, out);
  diced_hexes(mesh, keys, faces, out);
  mesh = std::move(out);
}

}  // namespace octometric::hexmesh
