#include <algorithm>
#include <catch2/catch.hpp>
#include <random>
#include <set>
#include <vector>

#include "core/angles.hpp"
#include "shapes/shapes.hpp"
#include "surface/features.hpp"
#include "surface/topology.hpp"

using namespace octometric;
using surface::TriangleMesh;

namespace {

std::vector<Index> patch_sizes(const surface::Patches& p) {
  std::vector<Index> n(static_cast<size_t>(p.count), 0);
  for (Index q : p.tri2patch) ++n[q];
  return n;
}

// Split vertices must be exactly the (vertex, patch) pairs of the corners.
void check_split(const TriangleMesh& m, const surface::Patches& p, const surface::PatchSplit& s) {
  REQUIRE(s.mesh.num_triangles() == m.num_triangles());
  REQUIRE(Index(s.split2vertex.size()) == s.mesh.num_vertices());
  std::set<std::pair<Index, Index>> pairs;
  for (Index f = 0; f < m.num_triangles(); ++f)
    for (int c = 0; c < 3; ++c) {
      const Index sv = s.mesh.F(f, c);
      CHECK(s.split2vertex[sv] == m.F(f, c));
      CHECK(s.mesh.V.row(sv) == m.V.row(m.F(f, c)));
      pairs.insert({m.F(f, c), p.tri2patch[f]});
    }
  CHECK(Index(pairs.size()) == s.mesh.num_vertices());
  CHECK(std::is_sorted(s.split2vertex.begin(), s.split2vertex.end()));
  // Every split vertex lies in one patch only.
  std::vector<Index> patch_of(static_cast<size_t>(s.mesh.num_vertices()), -1);
  for (Index f = 0; f < m.num_triangles(); ++f)
    for (int c = 0; c < 3; ++c) {
      Index& q = patch_of[s.mesh.F(f, c)];
      if (q < 0) q = p.tri2patch[f];
      CHECK(q == p.tri2patch[f]);
    }
}

}  // namespace

TEST_CASE("features: a box has 12 feature curves and 6 patches", "[features]") {
  for (int n : {1, 2, 5}) {
    const TriangleMesh box = shapes::box(Vec3(0, 0, 0), Vec3(1, 2, 3), n);
    const surface::FeatureEdges fe = surface::find_feature_edges(box, to_radians(40));
    CHECK(fe.edges.rows() == 12 * n);
    REQUIRE(fe.angle_deg.size() == size_t(fe.edges.rows()));
    for (double a : fe.angle_deg) CHECK(a == Approx(90));
    for (Index e = 0; e < fe.edges.rows(); ++e) {
      CHECK(fe.edges(e, 0) < fe.edges(e, 1));
      if (e > 0)
        CHECK(std::make_pair(fe.edges(e - 1, 0), fe.edges(e - 1, 1)) <
              std::make_pair(fe.edges(e, 0), fe.edges(e, 1)));
    }
    CHECK(surface::count_feature_curves(box, fe) == 12);
    const surface::Patches p = surface::segment_patches(box, fe);
    CHECK(p.count == 6);
    for (Index size : patch_sizes(p)) CHECK(size == 2 * n * n);
    CHECK(p.tri2patch[0] == 0);
    const surface::PatchSplit s = surface::split_patches(box, p);
    CHECK(s.mesh.num_vertices() == 6 * (n + 1) * (n + 1));
    check_split(box, p, s);
    // Above 90 degrees nothing is sharp.
    CHECK(surface::find_feature_edges(box, to_radians(100)).edges.rows() == 0);
  }
}

TEST_CASE("features: a smooth sphere has none", "[features]") {
  const TriangleMesh s = shapes::icosphere(1, 3);
  const surface::FeatureEdges fe = surface::find_feature_edges(s, to_radians(40));
  CHECK(fe.edges.rows() == 0);
  CHECK(surface::count_feature_curves(s, fe) == 0);
  const surface::Patches p = surface::segment_patches(s, fe);
  CHECK(p.count == 1);
  const surface::PatchSplit split = surface::split_patches(s, p);
  CHECK(split.mesh.V == s.V);
  CHECK(split.mesh.F == s.F);
  SECTION("orientation defects do not show up as creases") {
    TriangleMesh m = s;
    for (Index f = 0; f < m.num_triangles(); f += 3) std::swap(m.F(f, 1), m.F(f, 2));
    REQUIRE(surface::analyze_topology(m).inconsistent_edges > 0);
    CHECK(surface::find_feature_edges(m, to_radians(40)).edges.rows() == 0);
  }
}

TEST_CASE("features: cylinder rims are two closed curves, a wedge has 9", "[features]") {
  const TriangleMesh c = shapes::cylinder(1, 3, 32, 4);
  const surface::FeatureEdges fc = surface::find_feature_edges(c, to_radians(40));
  CHECK(fc.edges.rows() == 2 * 32);
  CHECK(surface::count_feature_curves(c, fc) == 2);
  CHECK(surface::segment_patches(c, fc).count == 3);

  const TriangleMesh w = shapes::wedge(30, 2, 1, 3);
  const surface::FeatureEdges fw = surface::find_feature_edges(w, to_radians(40));
  CHECK(fw.edges.rows() == 9 * 3);
  CHECK(surface::count_feature_curves(w, fw) == 9);
  const surface::Patches pw = surface::segment_patches(w, fw);
  CHECK(pw.count == 5);
  check_split(w, pw, surface::split_patches(w, pw));
}

TEST_CASE("features: open and non-manifold edges are always features", "[features]") {
  SECTION("a lone triangle: its boundary is one closed curve") {
    TriangleMesh m;
    m.V.resize(3, 3);
    m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
    m.F.resize(1, 3);
    m.F << 0, 1, 2;
    const surface::FeatureEdges fe = surface::find_feature_edges(m, to_radians(180));
    CHECK(fe.edges.rows() == 3);
    for (double a : fe.angle_deg) CHECK(a == 180);
    CHECK(surface::count_feature_curves(m, fe) == 1);
  }
  SECTION("a fin of three triangles") {
    TriangleMesh m;
    m.V.resize(5, 3);
    m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1;
    m.F.resize(3, 3);
    m.F << 0, 1, 2, 1, 0, 3, 0, 1, 4;
    const surface::FeatureEdges fe = surface::find_feature_edges(m, to_radians(180));
    CHECK(fe.edges.rows() == 7);
    const surface::Patches p = surface::segment_patches(m, fe);
    CHECK(p.count == 3);
    // Vertices 0 and 1 are in three patches each, 2, 3 and 4 in one.
    CHECK(surface::split_patches(m, p).mesh.num_vertices() == 3 + 3 + 3);
    // The fin edge meets three boundary curves at each end: corners of degree 4.
    CHECK(surface::count_feature_curves(m, fe) == 4);
  }
}

TEST_CASE("features: segment_patches accepts unsorted, reversed feature lists", "[features]") {
  const TriangleMesh box = shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1), 3);
  surface::FeatureEdges fe = surface::find_feature_edges(box, to_radians(40));
  const surface::Patches ref = surface::segment_patches(box, fe);
  std::vector<Index> perm(static_cast<size_t>(fe.edges.rows()));
  for (size_t i = 0; i < perm.size(); ++i) perm[i] = Index(i);
  std::mt19937 rng(1);
  std::shuffle(perm.begin(), perm.end(), rng);
  surface::FeatureEdges shuffled = fe;
  for (size_t i = 0; i < perm.size(); ++i) {
    shuffled.edges(Index(i), 0) = fe.edges(perm[i], i % 2);
    shuffled.edges(Index(i), 1) = fe.edges(perm[i], 1 - i % 2);
  }
  const surface::Patches p = surface::segment_patches(box, shuffled);
  CHECK(p.count == ref.count);
  CHECK(p.tri2patch == ref.tri2patch);
}
