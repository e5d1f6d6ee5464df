// build_faces on Cartesian grids against the counting formulas (3N²(N+1) quads, 6N² on
// the boundary, two hexes on each interior quad, owner-outward orientation), and
// check_conformity: a grid passes, and each kind of defect is counted.
#include <algorithm>
#include <catch2/catch.hpp>

#include "hexmesh/conformity.hpp"
#include "hexmesh/hex_mesh.hpp"
#include "hexmesh/overlay_grid.hpp"

using namespace octometric;
using namespace octometric::hexmesh;

namespace {

// nx × ny × nz unit-spaced hexes from the origin; vertex (i, j, k) at
// i + (nx+1)(j + (ny+1)k), hex (i, j, k) at i + nx(j + ny·k).
HexMesh cartesian_grid(Index nx, Index ny, Index nz) {
  Box3 box;
  box.min = Vec3::Zero();
  box.max = Vec3(double(nx), double(ny), double(nz));
  return overlay_grid(box, nx, ny, nz);
}

Vec3 hex_centroid(const HexMesh& m, Index h) {
  Vec3 c = Vec3::Zero();
  for (int k = 0; k < 8; ++k) c += m.V.row(m.H(h, k)).transpose();
  return c / 8;
}

}  // namespace

TEST_CASE("faces: an N³ grid has 3N²(N+1) quads, 6N² boundary, two hexes per interior quad") {
  for (Index n = 1; n <= 4; ++n) {
    INFO("N = " << n);
    const HexMesh m = cartesian_grid(n, n, n);
    const HexFaces f = build_faces(m);
    REQUIRE(f.quad.rows() == 3 * n * n * (n + 1));
    REQUIRE(f.face2hex.rows() == f.quad.rows());
    REQUIRE(f.hex2face.rows() == m.hexes());
    Index boundary = 0;
    std::vector<int> uses(size_t(f.quad.rows()), 0);
    for (Index h = 0; h < m.hexes(); ++h)
      for (int l = 0; l < 6; ++l) ++uses[size_t(f.hex2face(h, l))];
    for (Index q = 0; q < f.quad.rows(); ++q) {
      const Index h0 = f.face2hex(q, 0), h1 = f.face2hex(q, 1);
      REQUIRE(h0 >= 0);
      REQUIRE(h0 != h1);
      REQUIRE(uses[size_t(q)] == (h1 < 0 ? 1 : 2));
      if (h1 < 0) ++boundary;
      // Listed from its smallest id, counter-clockwise seen from outside face2hex(q, 0).
      REQUIRE(f.quad(q, 0) == f.quad.row(q).minCoeff());
      Vec3 x[4];
      for (int k = 0; k < 4; ++k) x[k] = m.V.row(f.quad(q, k)).transpose();
      const Vec3 normal = (x[2] - x[0]).cross(x[3] - x[1]);
      const Vec3 out = 0.25 * (x[0] + x[1] + x[2] + x[3]) - hex_centroid(m, h0);
      REQUIRE(normal.dot(out) > 0);
      // The local faces referring to q hold its vertices.
      for (Index h : {h0, h1}) {
        if (h < 0) continue;
        int found = 0;
        for (int l = 0; l < 6; ++l) {
          if (f.hex2face(h, l) != q) continue;
          ++found;
          std::array<Index, 4> a, b;
          for (int k = 0; k < 4; ++k) {
            a[size_t(k)] = m.H(h, kHexFace[l][k]);
            b[size_t(k)] = f.quad(q, k);
          }
          std::sort(a.begin(), a.end());
          std::sort(b.begin(), b.end());
          REQUIRE(a == b);
        }
        REQUIRE(found == 1);
      }
    }
    CHECK(boundary == 6 * n * n);
  }
}

TEST_CASE("faces: quads sorted by their sorted vertex ids, the same on every call") {
  const HexMesh m = cartesian_grid(3, 2, 4);
  const HexFaces a = build_faces(m), b = build_faces(m);
  REQUIRE(a.quad == b.quad);
  REQUIRE(a.face2hex == b.face2hex);
  REQUIRE(a.hex2face == b.hex2face);
  std::array<Index, 4> previous{-1, -1, -1, -1};
  for (Index q = 0; q < a.quad.rows(); ++q) {
    std::array<Index, 4> key;
    for (int k = 0; k < 4; ++k) key[size_t(k)] = a.quad(q, k);
    std::sort(key.begin(), key.end());
    REQUIRE(previous < key);
    previous = key;
  }
  CHECK(a.quad.rows() == 3 * 2 * 5 + 4 * 2 * 4 + 4 * 3 * 3);  // x-, y-, z-normal quads
}

TEST_CASE("faces: a grid is conformal and valid, each defect is counted") {
  const HexMesh grid = cartesian_grid(3, 3, 3);
  const ConformityReport clean = check_conformity(grid);
  CHECK(clean.ok());
  CHECK(clean.quads == 108);
  CHECK(clean.boundary_quads == 54);
  CHECK(clean.min_scaled_jacobian == Approx(1));

  SECTION("a hex turned inside out") {
    HexMesh m = grid;
    const Index h = 13;  // the centre hex
    for (int k = 0; k < 4; ++k) std::swap(m.H(h, k), m.H(h, k + 4));
    const auto r = check_conformity(m);
    CHECK(r.misoriented_quads == 6);
    CHECK(r.inverted_hexes == 1);
    CHECK(!r.conformal());
  }
  SECTION("a duplicated hex") {
    HexMesh m = grid;
    m.H.conservativeResize(m.hexes() + 1, 8);
    m.H.row(m.hexes() - 1) = m.H.row(13);
    m.level.push_back(0);
    const auto r = check_conformity(m);
    CHECK(r.duplicate_hexes == 1);
    CHECK(r.overshared_quads == 6);
    CHECK(!r.ok());
  }
  SECTION("a degenerate hex") {
    HexMesh m = grid;
    m.H(13, 6) = m.H(13, 0);
    const auto r = check_conformity(m);
    CHECK(r.degenerate_hexes == 1);
    CHECK(!r.conformal());
  }
  SECTION("a hole inside: its quads are boundary off the box") {
    HexMesh m = grid;
    m.H.row(13) = m.H.row(m.hexes() - 1);
    m.H.conservativeResize(m.hexes() - 1, 8);
    m.level.pop_back();
    const auto r = check_conformity(m);
    CHECK(r.off_box_quads == 6);
    CHECK(r.boundary_quads == 60);
    CHECK(r.unused_vertices == 0);
    CHECK(!r.conformal());
  }
  SECTION("an unused vertex") {
    HexMesh m = grid;
    m.V.conservativeResize(m.vertices() + 1, 3);
    m.V.row(m.vertices() - 1) << 0.5, 0.5, 0.5;
    m.on_box.push_back(0);
    const auto r = check_conformity(m);
    CHECK(r.unused_vertices == 1);
    CHECK(!r.ok());
    CHECK(r.describe().find("1 unused vertices") != std::string::npos);
  }
  SECTION("a twisted face") {
    HexMesh m = cartesian_grid(2, 1, 1);
    // Hex 1 sees the shared quad {1, 4, 10, 7} as 1-10-4-7 after swapping two corners of it.
    std::swap(m.H(1, 3), m.H(1, 4));
    const auto r = check_conformity(m);
    CHECK(r.misoriented_quads + r.overshared_quads + r.off_box_quads > 0);
    CHECK(!r.ok());
  }
}
