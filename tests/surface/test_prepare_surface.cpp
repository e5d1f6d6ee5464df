#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <ctime>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core/angles.hpp"
#include "core/error.hpp"
#include "shapes/shapes.hpp"
#include "surface/clean.hpp"
#include "surface/prepare_surface.hpp"
#include "surface/weld.hpp"

using namespace octometric;
using surface::TriangleMesh;

namespace {

// STL-like soup, triangles shuffled and some flipped.
TriangleMesh messy_soup(const TriangleMesh& m, unsigned seed, double flip_fraction) {
  std::vector<Index> perm(static_cast<size_t>(m.num_triangles()));
  for (size_t i = 0; i < perm.size(); ++i) perm[i] = Index(i);
  std::mt19937 rng(seed);
  std::shuffle(perm.begin(), perm.end(), rng);
  std::bernoulli_distribution flip(flip_fraction);
  TriangleMesh s;
  s.V.resize(3 * m.F.rows(), 3);
  s.F.resize(m.F.rows(), 3);
  for (Index f = 0; f < m.num_triangles(); ++f) {
    const bool flipped = flip(rng);
    for (int c = 0; c < 3; ++c) {
      const int src = flipped && c > 0 ? 3 - c : c;
      s.V.row(3 * f + c) = m.V.row(m.F(perm[f], src));
      s.F(f, c) = 3 * f + c;
    }
  }
  return s;
}

std::string message_of(const TriangleMesh& m, const surface::Options& o = {}) {
  try {
    surface::prepare_surface(m, o, "part.stl");
  } catch (const BadInput& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("prepare_surface: a messy box soup becomes the box", "[prepare]") {
  const int n = 3;
  const TriangleMesh box = shapes::box(Vec3(-1, -1, -1), Vec3(2, 1, 1), n);
  const TriangleMesh in = messy_soup(box, 9, 0.4);
  const surface::PreparedSurface s = surface::prepare_surface(in, {}, "box.stl");
  CHECK(s.input_vertices == in.num_vertices());
  CHECK(s.input_triangles == in.num_triangles());
  CHECK(s.merged_vertices == in.num_vertices() - box.num_vertices());
  CHECK(s.removed_degenerate == 0);
  CHECK(s.removed_duplicate == 0);
  CHECK(s.flipped_triangles > 0);
  CHECK(s.mesh.num_vertices() == box.num_vertices());
  CHECK(s.mesh.num_triangles() == box.num_triangles());
  CHECK(s.topology.components == 1);
  CHECK(s.topology.open_edges == 0);
  CHECK(s.topology.inconsistent_edges == 0);
  CHECK(s.topology.component[0].genus == 0);
  CHECK(s.topology.component[0].signed_volume == Approx(3 * 2 * 2));
  CHECK(s.features.edges.rows() == 12 * n);
  CHECK(surface::count_feature_curves(s.mesh, s.features) == 12);
  CHECK(s.patches.count == 6);
  CHECK(s.patches.tri2patch.size() == size_t(s.mesh.num_triangles()));
}

TEST_CASE("prepare_surface: degenerate and duplicate triangles are counted", "[prepare]") {
  TriangleMesh m = shapes::icosphere(1, 2);
  const Index nF = m.num_triangles();
  m.F.conservativeResize(nF + 3, 3);
  m.F.row(nF) << m.F(0, 0), m.F(0, 2), m.F(0, 1);  // reversed duplicate
  m.F.row(nF + 1) << 1, 1, 2;                      // collapsed
  m.V.conservativeResize(m.V.rows() + 1, 3);
  m.V.row(m.V.rows() - 1) = m.V.row(5) + Eigen::RowVector3d(1e-9, 0, 0);  // welds onto 5
  m.F.row(nF + 2) << 5, m.V.rows() - 1, 7;  // collapsed after the weld
  const surface::PreparedSurface s = surface::prepare_surface(m, {}, "sphere.off");
  CHECK(s.merged_vertices == 1);
  CHECK(s.removed_degenerate == 2);
  CHECK(s.removed_duplicate == 1);
  CHECK(s.flipped_triangles == 0);
  CHECK(s.mesh.num_triangles() == nF);
  CHECK(s.topology.nonmanifold_edges == 0);
  CHECK(s.topology.component[0].genus == 0);
  CHECK(s.features.edges.rows() == 0);
  CHECK(s.patches.count == 1);
}

TEST_CASE("prepare_surface: orientation is left alone when not asked for", "[prepare]") {
  TriangleMesh m = shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1), 2);
  for (Index f = 0; f < m.num_triangles(); ++f) std::swap(m.F(f, 1), m.F(f, 2));
  surface::Options o;
  o.orient = false;
  const surface::PreparedSurface keep = surface::prepare_surface(m, o, "in.obj");
  CHECK(keep.flipped_triangles == 0);
  CHECK(keep.topology.component[0].signed_volume == Approx(-1));
  const surface::PreparedSurface turned = surface::prepare_surface(m, {}, "in.obj");
  CHECK(turned.flipped_triangles == m.num_triangles());
  CHECK(turned.topology.component[0].signed_volume == Approx(1));
}

TEST_CASE("prepare_surface: bad input and bad options", "[prepare]") {
  SECTION("no triangles in the file") {
    TriangleMesh m;
    m.V.resize(3, 3);
    m.V.setZero();
    CHECK(message_of(m) == "part.stl: no triangles in the file");
  }
  SECTION("nothing left after cleanup") {
    TriangleMesh m;
    m.V.resize(4, 3);
    m.V << 0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0;
    m.F.resize(3, 3);
    m.F << 0, 1, 2,  // collinear
        0, 0, 3,     // collapsed
        1, 0, 0;     // collapsed
    CHECK(message_of(m) ==
          "part.stl: no triangles left after removing 3 degenerate and 0 duplicate triangles");
  }
  SECTION("non-finite coordinates name the vertex") {
    TriangleMesh m = shapes::icosphere(1, 1);
    m.V(7, 1) = std::numeric_limits<double>::quiet_NaN();
    const std::string msg = message_of(m);
    CHECK(msg.rfind("part.stl: vertex 7 ", 0) == 0);
    CHECK(msg.find("non-finite") != std::string::npos);
    m.V(7, 1) = std::numeric_limits<double>::infinity();
    CHECK(message_of(m).rfind("part.stl: vertex 7 ", 0) == 0);
  }
  SECTION("an unreferenced non-finite vertex is harmless") {
    TriangleMesh m = shapes::icosphere(1, 1);
    m.V.conservativeResize(m.V.rows() + 1, 3);
    m.V.row(m.V.rows() - 1).setConstant(std::numeric_limits<double>::quiet_NaN());
    const surface::PreparedSurface s = surface::prepare_surface(m, {}, "x.off");
    CHECK(s.mesh.num_vertices() == m.num_vertices() - 1);
    CHECK(s.topology.unreferenced_vertices == 0);
  }
  SECTION("out-of-range index") {
    TriangleMesh m = shapes::icosphere(1, 1);
    m.F(3, 2) = m.num_vertices();
    CHECK(message_of(m).rfind("part.stl: triangle 3 refers to vertex", 0) == 0);
  }
  SECTION("options are validated") {
    surface::Options o;
    o.feature_angle = to_radians(200);
    CHECK_THROWS_AS(surface::prepare_surface(shapes::icosphere(1, 1), o, "a.stl"), BadOption);
  }
}

// Timing on a 1M-triangle soup; hidden, run with: test_surface "[.perf]" -s
TEST_CASE("prepare_surface: 1M-triangle torus soup timing", "[.perf]") {
  const TriangleMesh torus = shapes::torus(3, 1, 1000, 500);
  const TriangleMesh in = messy_soup(torus, 1, 0.0);
  // Process CPU time: the code is single-threaded and the figure stays meaningful on a
  // loaded machine, where wall time is not.
  auto now = [] { return double(std::clock()) / CLOCKS_PER_SEC; };
  const double diag = bounding_box(in.V).diagonal();
  const double t0 = now();
  surface::WeldResult w = surface::weld_vertices(in, 1e-7 * diag);
  const double t1 = now();
  surface::remove_degenerate_triangles(w.mesh, 1e-20 * diag * diag);
  const double t2 = now();
  const surface::TopologyReport topo = surface::analyze_topology(w.mesh);
  const double t3 = now();
  const surface::FeatureEdges fe = surface::find_feature_edges(w.mesh, to_radians(40));
  const surface::Patches p = surface::segment_patches(w.mesh, fe);
  const double t4 = now();
  const surface::PreparedSurface all = surface::prepare_surface(in, {}, "torus");
  const double t5 = now();
  WARN("triangles " << in.num_triangles() << ", CPU s: weld " << t1 - t0 << ", clean " << t2 - t1
                    << ", topology " << t3 - t2 << ", features+patches " << t4 - t3 << " (sum "
                    << t4 - t0 << "); prepare_surface " << t5 - t4);
  CHECK(w.mesh.num_vertices() == torus.num_vertices());
  CHECK(topo.component[0].genus == 1);
  CHECK(fe.edges.rows() == 0);
  CHECK(p.count == 1);
  CHECK(all.topology.component[0].genus == 1);
}
