#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "shapes/shapes.hpp"
#include "surface/topology.hpp"
#include "surface/weld.hpp"

using namespace octometric;
using surface::TriangleMesh;

namespace {

constexpr double pi = std::numbers::pi;

TriangleMesh translated(TriangleMesh m, const Vec3& d) {
  m.V.rowwise() += d.transpose();
  return m;
}

TriangleMesh without_triangle(const TriangleMesh& m, Index drop) {
  TriangleMesh out = m;
  out.F.resize(m.F.rows() - 1, 3);
  for (Index f = 0, g = 0; f < m.num_triangles(); ++f)
    if (f != drop) out.F.row(g++) = m.F.row(f);
  return out;
}

// Faces of a tetrahedron, each turned to face away from the centroid.
TriangleMesh tetrahedron(const std::array<Vec3, 4>& p) {
  TriangleMesh m;
  m.V.resize(4, 3);
  for (int i = 0; i < 4; ++i) m.V.row(i) = p[i];
  const Vec3 centroid = (p[0] + p[1] + p[2] + p[3]) / 4;
  const int faces[4][3] = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  m.F.resize(4, 3);
  for (int f = 0; f < 4; ++f) {
    const int a = faces[f][0], b = faces[f][1], c = faces[f][2];
    const bool out = (p[b] - p[a]).cross(p[c] - p[a]).dot(p[a] - centroid) > 0;
    m.F.row(f) << a, out ? b : c, out ? c : b;
  }
  return m;
}

TriangleMesh flipped(TriangleMesh m, const std::vector<Index>& which) {
  for (Index f : which) std::swap(m.F(f, 1), m.F(f, 2));
  return m;
}

std::vector<Index> random_subset(Index n, double fraction, unsigned seed) {
  std::mt19937 rng(seed);
  std::bernoulli_distribution pick(fraction);
  std::vector<Index> out;
  for (Index f = 0; f < n; ++f)
    if (pick(rng)) out.push_back(f);
  return out;
}

// Möbius strip of n quads: one boundary loop of 2n edges, not orientable.
TriangleMesh moebius(int n) {
  TriangleMesh m;
  m.V.resize(2 * n, 3);
  for (int i = 0; i < n; ++i) {
    const double t = 2 * pi * i / n;
    const Vec3 centre(3 * std::cos(t), 3 * std::sin(t), 0);
    const Vec3 across =
        std::cos(t / 2) * Vec3(std::cos(t), std::sin(t), 0) + std::sin(t / 2) * Vec3(0, 0, 1);
    m.V.row(2 * i) = centre + across;
    m.V.row(2 * i + 1) = centre - across;
  }
  m.F.resize(2 * n, 3);
  for (int i = 0; i < n; ++i) {
    const Index t = 2 * i, b = 2 * i + 1;
    const Index nt = i + 1 < n ? 2 * (i + 1) : 1, nb = i + 1 < n ? 2 * (i + 1) + 1 : 0;
    m.F.row(2 * i) << t, b, nb;
    m.F.row(2 * i + 1) << t, nb, nt;
  }
  return m;
}

void check_clean_closed(const surface::TopologyReport& t) {
  CHECK(t.open_edges == 0);
  CHECK(t.nonmanifold_edges == 0);
  CHECK(t.nonmanifold_vertices == 0);
  CHECK(t.inconsistent_edges == 0);
  CHECK(t.unreferenced_vertices == 0);
}

}  // namespace

TEST_CASE("topology: mesh edges of a box", "[topology]") {
  const TriangleMesh box = shapes::box(Vec3(0, 0, 0), Vec3(1, 2, 3), 3);
  const surface::MeshEdges me = surface::mesh_edges(box);
  REQUIRE(me.num_edges() * 2 == box.num_triangles() * 3);
  CHECK(me.offsets.back() == 3 * box.num_triangles());
  for (Index e = 0; e < me.num_edges(); ++e) {
    CHECK(me.valence(e) == 2);
    CHECK(me.edges(e, 0) < me.edges(e, 1));
    if (e > 0) {
      const bool sorted =
          me.edges(e - 1, 0) < me.edges(e, 0) ||
          (me.edges(e - 1, 0) == me.edges(e, 0) && me.edges(e - 1, 1) < me.edges(e, 1));
      CHECK(sorted);
    }
    for (Index i = me.offsets[e]; i < me.offsets[e + 1]; ++i) {
      const Index h = me.halfedges[i];
      CHECK(me.halfedge2edge[h] == e);
      const Index a = box.F(h / 3, h % 3), b = box.F(h / 3, (h % 3 + 1) % 3);
      CHECK(std::min(a, b) == me.edges(e, 0));
      CHECK(std::max(a, b) == me.edges(e, 1));
    }
  }
}

TEST_CASE("topology: sphere, torus and two tori", "[topology]") {
  SECTION("icosphere: one closed genus-0 component of positive volume") {
    const TriangleMesh s = shapes::icosphere(2, 3, Vec3(1, 2, 3));
    const surface::TopologyReport t = surface::analyze_topology(s);
    check_clean_closed(t);
    REQUIRE(t.components == 1);
    const surface::ComponentReport& c = t.component[0];
    CHECK(c.closed);
    CHECK(c.orientable);
    CHECK(c.genus == 0);
    CHECK(c.triangles == s.num_triangles());
    CHECK(c.vertices == s.num_vertices());
    CHECK(c.signed_volume == Approx(4.0 / 3.0 * pi * 8).epsilon(0.02));
  }
  SECTION("torus: genus 1") {
    const TriangleMesh tor = shapes::torus(3, 1, 48, 24);
    const surface::TopologyReport t = surface::analyze_topology(tor);
    check_clean_closed(t);
    REQUIRE(t.components == 1);
    CHECK(t.component[0].genus == 1);
    CHECK(t.component[0].signed_volume == Approx(2 * pi * pi * 3).epsilon(0.02));
  }
  SECTION("two tori: two components, each genus 1") {
    const TriangleMesh a = shapes::torus(3, 1, 32, 16);
    const TriangleMesh two = shapes::concatenate(a, translated(a, Vec3(0, 0, 5)));
    const surface::TopologyReport t = surface::analyze_topology(two);
    check_clean_closed(t);
    REQUIRE(t.components == 2);
    for (const auto& c : t.component) {
      CHECK(c.genus == 1);
      CHECK(c.closed);
      CHECK(c.triangles == a.num_triangles());
      CHECK(c.vertices == a.num_vertices());
    }
    for (Index f = 0; f < two.num_triangles(); ++f)
      CHECK(t.tri2component[f] == (f < a.num_triangles() ? 0 : 1));
  }
  SECTION("a box, a cylinder and a wedge are genus 0") {
    for (const TriangleMesh& m : {shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1), 4),
                                  shapes::cylinder(1, 3, 32, 5), shapes::wedge(30, 2, 1, 3)}) {
      const surface::TopologyReport t = surface::analyze_topology(m);
      check_clean_closed(t);
      REQUIRE(t.components == 1);
      CHECK(t.component[0].genus == 0);
      CHECK(t.component[0].signed_volume > 0);
    }
  }
}

TEST_CASE("topology: defects", "[topology]") {
  SECTION("one triangle removed: 3 open edges, not closed") {
    const TriangleMesh m = without_triangle(shapes::icosphere(1, 2), 17);
    const surface::TopologyReport t = surface::analyze_topology(m);
    CHECK(t.open_edges == 3);
    CHECK(t.nonmanifold_edges == 0);
    CHECK(t.nonmanifold_vertices == 0);
    CHECK(t.inconsistent_edges == 0);
    REQUIRE(t.components == 1);
    CHECK(t.component[0].open_edges == 3);
    CHECK_FALSE(t.component[0].closed);
    CHECK(t.component[0].orientable);
    CHECK(t.component[0].genus == -1);
  }
  SECTION("three triangles sharing an edge: one non-manifold edge") {
    TriangleMesh m;
    m.V.resize(5, 3);
    m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1;
    m.F.resize(3, 3);
    m.F << 0, 1, 2, 1, 0, 3, 0, 1, 4;
    const surface::TopologyReport t = surface::analyze_topology(m);
    CHECK(t.nonmanifold_edges == 1);
    CHECK(t.open_edges == 6);
    CHECK(t.components == 1);
    CHECK(t.nonmanifold_vertices == 2);  // both ends of the fin edge
    CHECK_FALSE(t.component[0].closed);
    CHECK(t.component[0].genus == -1);
  }
  SECTION("two tetrahedra sharing only a vertex: one non-manifold vertex") {
    const TriangleMesh a =
        tetrahedron({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)});
    const TriangleMesh b =
        tetrahedron({Vec3(0, 0, 0), Vec3(-1, 0, 0), Vec3(0, -1, 0), Vec3(0, 0, -1)});
    const TriangleMesh m = surface::weld_vertices(shapes::concatenate(a, b), 0.0).mesh;
    REQUIRE(m.num_vertices() == 7);
    const surface::TopologyReport t = surface::analyze_topology(m);
    CHECK(t.nonmanifold_vertices == 1);
    CHECK(t.nonmanifold_edges == 0);
    CHECK(t.open_edges == 0);
    CHECK(t.inconsistent_edges == 0);
    REQUIRE(t.components == 2);
    for (const auto& c : t.component) {
      CHECK(c.closed);
      CHECK(c.genus == 0);
      CHECK(c.vertices == 4);
      CHECK(c.signed_volume == Approx(1.0 / 6.0));
    }
  }
  SECTION("unreferenced vertices are counted") {
    TriangleMesh m = shapes::icosphere(1, 1);
    m.V.conservativeResize(m.V.rows() + 2, 3);
    m.V.bottomRows(2).setZero();
    const surface::TopologyReport t = surface::analyze_topology(m);
    CHECK(t.unreferenced_vertices == 2);
    CHECK(t.nonmanifold_vertices == 0);
    CHECK(t.component[0].genus == 0);
  }
  SECTION("Moebius strip: not orientable") {
    const TriangleMesh m = moebius(24);
    const surface::TopologyReport t = surface::analyze_topology(m);
    REQUIRE(t.components == 1);
    CHECK(t.open_edges == 48);
    CHECK_FALSE(t.component[0].orientable);
    CHECK(t.inconsistent_edges == 1);
    TriangleMesh o = m;
    surface::orient_consistently(o);
    CHECK(surface::analyze_topology(o).inconsistent_edges == 1);  // as good as it gets
  }
  SECTION("a sphere pinched (two antipodal vertices made one): genus of the unpinched") {
    TriangleMesh m = shapes::icosphere(1, 1);
    for (Index f = 0; f < m.num_triangles(); ++f)
      for (int c = 0; c < 3; ++c)
        if (m.F(f, c) == 3) m.F(f, c) = 0;  // icosahedron vertices 0 and 3 are antipodal
    const surface::TopologyReport t = surface::analyze_topology(m);
    CHECK(t.nonmanifold_vertices == 1);
    CHECK(t.nonmanifold_edges == 0);
    CHECK(t.unreferenced_vertices == 1);
    REQUIRE(t.components == 1);
    CHECK(t.component[0].closed);
    CHECK(t.component[0].genus == 0);
    CHECK(t.component[0].vertices == m.num_vertices() - 1);
  }
  SECTION("non-manifold edges do not propagate orientation") {
    TriangleMesh m;
    m.V.resize(5, 3);
    m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1;
    m.F.resize(3, 3);
    m.F << 0, 1, 2, 0, 1, 3, 1, 0, 4;
    const TriangleMesh before = m;
    CHECK(surface::orient_consistently(m) == 0);
    CHECK(m.F == before.F);
    CHECK(surface::analyze_topology(m).inconsistent_edges == 0);  // nm edges are not counted
  }
  SECTION("empty mesh") {
    const surface::TopologyReport t = surface::analyze_topology(TriangleMesh{});
    CHECK(t.components == 0);
    CHECK(t.component.empty());
  }
}

TEST_CASE("topology: orientation", "[topology][orient]") {
  const TriangleMesh box = shapes::box(Vec3(0, 0, 0), Vec3(1, 2, 3), 4);
  SECTION("randomly flipped triangles are flipped back") {
    const std::vector<Index> which = random_subset(box.num_triangles(), 0.3, 11);
    REQUIRE(which.size() > 10);
    TriangleMesh m = flipped(box, which);
    CHECK(surface::analyze_topology(m).inconsistent_edges > 0);
    CHECK(surface::orient_consistently(m) == Index(which.size()));
    const surface::TopologyReport t = surface::analyze_topology(m);
    check_clean_closed(t);
    CHECK(t.component[0].signed_volume == Approx(6.0));
    CHECK(m.F == box.F);
  }
  SECTION("a box turned inside out is turned back") {
    std::vector<Index> all;
    for (Index f = 0; f < box.num_triangles(); ++f) all.push_back(f);
    TriangleMesh m = flipped(box, all);
    CHECK(surface::analyze_topology(m).inconsistent_edges == 0);
    CHECK(surface::analyze_topology(m).component[0].signed_volume == Approx(-6.0));
    CHECK(surface::orient_consistently(m) == box.num_triangles());
    CHECK(surface::analyze_topology(m).component[0].signed_volume == Approx(6.0));
    CHECK(m.F == box.F);
  }
  SECTION("an oriented mesh is left alone") {
    TriangleMesh m = box;
    CHECK(surface::orient_consistently(m) == 0);
    CHECK(m.F == box.F);
  }
  SECTION("nested shells: a cavity wall faces inward, a ball inside it outward") {
    // Hollow ball (outer r = 3, cavity r = 2) with a ball of r = 1 in the cavity, all
    // three given outward: the cavity wall must be turned inward, nothing else.
    const TriangleMesh cavity = shapes::icosphere(2, 2);
    TriangleMesh m = shapes::concatenate(shapes::concatenate(shapes::icosphere(3, 2), cavity),
                                         shapes::icosphere(1, 2));
    CHECK(surface::orient_consistently(m) == cavity.num_triangles());
    const surface::TopologyReport t = surface::analyze_topology(m);
    REQUIRE(t.components == 3);
    CHECK(t.component[0].signed_volume > 0);
    CHECK(t.component[1].signed_volume < 0);
    CHECK(t.component[2].signed_volume > 0);
    CHECK(surface::orient_consistently(m) == 0);
  }
  SECTION("overlapping parts are not nested: both stay outward") {
    // An assembly: a ball poking out of a larger one.
    TriangleMesh m =
        shapes::concatenate(shapes::icosphere(2, 2), shapes::icosphere(0.5, 2, Vec3(1.9, 0, 0)));
    CHECK(surface::orient_consistently(m) == 0);
    const surface::TopologyReport t = surface::analyze_topology(m);
    CHECK(t.component[0].signed_volume > 0);
    CHECK(t.component[1].signed_volume > 0);
  }
  SECTION("an open surface keeps its majority orientation") {
    // The box without its triangles on the x = 1 face.
    TriangleMesh open = box;
    Index n = 0;
    for (Index f = 0; f < box.num_triangles(); ++f) {
      bool on_face = true;
      for (int c = 0; c < 3; ++c) on_face = on_face && box.corner(f, c).x() == 1.0;
      if (!on_face) open.F.row(n++) = box.F.row(f);
    }
    open.F.conservativeResize(n, 3);
    REQUIRE(surface::analyze_topology(open).open_edges == 16);
    // Flip a minority including the lowest triangle: the majority wins, not triangle 0.
    std::vector<Index> which = random_subset(n, 0.2, 5);
    if (which.empty() || which[0] != 0) which.insert(which.begin(), 0);
    TriangleMesh m = flipped(open, which);
    CHECK(surface::orient_consistently(m) == Index(which.size()));
    CHECK(m.F == open.F);
    CHECK(surface::analyze_topology(m).inconsistent_edges == 0);
  }
  SECTION("deterministic: the same input gives the same output") {
    const std::vector<Index> which = random_subset(box.num_triangles(), 0.5, 3);
    TriangleMesh a = flipped(box, which), b = flipped(box, which);
    CHECK(surface::orient_consistently(a) == surface::orient_consistently(b));
    CHECK(a.F == b.F);
  }
}
