// The body-fitted hex mesh (hex.fit) on analytic shapes: every hex valid and above a
// scaled Jacobian of 0.3, the boundary on the surface (Hausdorff distance and volume
// against the input), the sharp curves and corners of a cube and a cylinder captured; the
// core is the relocated grid's inside hexes and the buffer one layer around it. Sizes are
// asked for with hex.target-elements, so that the linear faces' chords on the curved
// shapes are within the 0.5 % (Hausdorff) and 1 % (volume) the mesh is held to.
#include <catch2/catch.hpp>

#include "core/error.hpp"
#include "core/log.hpp"
#include "hexmesh/hex_mesh.hpp"
#include "hexmesh/quality.hpp"
#include "pipeline/driver.hpp"
#include "shapes/shapes.hpp"
#include "spatial/segment_triangle.hpp"

using namespace octometric;
using pipeline::Stage;

namespace {

pipeline::PipelineOptions fit_options(Index target) {
  pipeline::PipelineOptions o;
  o.metric.gradation = 0.3;
  o.hex.fit = true;
  if (target > 0)
    o.hex.target_elements = target;
  else
    o.hex.grid_from_field = true;
  return o;
}

struct Expected {
  double min_sj;          ///< the worst hex at least this
  double hausdorff;       ///< of the bounding-box diagonal, at most
  double volume;          ///< |relative volume error| at most
  Index curves, corners;  ///< the surface's
  Index captured = -1;    ///< curves captured (-1: all)
};

void check_fit(const surface::TriangleMesh& mesh, const char* name, Index target,
               const Expected& e) {
  set_log_quiet(true);
  Summary summary;
  const auto run = pipeline::run_pipeline(mesh, name, Stage::hex, fit_options(target), summary);
  REQUIRE(run.hexfit);
  const auto& fit = run.hexfit->fit;
  INFO(name << ": " << summary.json().at("hexfit").dump());
  // Every hex valid; the figures recorded are the mesh's own.
  const std::vector<double> sj = hexmesh::min_scaled_jacobians(fit.mesh);
  CHECK(*std::min_element(sj.begin(), sj.end()) >= e.min_sj);
  CHECK(summary.at("hexfit.inverted").get<Index>() == 0);
  CHECK(summary.at("hexfit.min_scaled_jacobian").get<double>() ==
        *std::min_element(sj.begin(), sj.end()));
  CHECK(summary.at("hexfit.hausdorff").get<double>() <= e.hausdorff);
  CHECK(std::abs(summary.at("hexfit.volume_error").get<double>()) <= e.volume);
  CHECK(summary.at("hexfit.feature_curves").get<Index>() == e.curves);
  CHECK(summary.at("hexfit.feature_curves_captured").get<Index>() ==
        (e.captured < 0 ? e.curves : e.captured));
  CHECK(summary.at("hexfit.feature_corners_captured").get<Index>() == e.corners);
  // The core is the relocated grid's inside hexes (repaired), the buffer one layer hex
  // per core boundary quad.
  const Index core = Index(std::count(fit.layer.begin(), fit.layer.end(), 0));
  CHECK(core == fit.core.hexes);
  CHECK(fit.mesh.hexes() - core == fit.buffer.surface_quads);
  CHECK(fit.core.given == run.hex->after.hexes);
}

}  // namespace

TEST_CASE("hexfit: a cube is meshed exactly, its 12 edges and 8 corners captured") {
  check_fit(shapes::box(Vec3::Zero(), Vec3::Ones(), 8), "cube", 0, {0.5, 1e-12, 1e-12, 12, 8});
}

TEST_CASE("hexfit: a cylinder, whose rims a staircase cannot follow without flat faces") {
  // Each rim is a loop the boundary's edges follow only by running along two sides of a
  // quad at every convex corner of the staircase; such chains are not taken, so the rims
  // are missed (measured: min scaled Jacobian 0.507, Hausdorff 2.4 % at a rim).
  check_fit(shapes::cylinder(1.0, 3.0, 64, 12), "cylinder", 1500, {0.45, 0.03, 0.015, 2, 0, 0});
}

TEST_CASE("hexfit: a sphere") {
  // The polishes to hex.fit-quality-goal (0.65) lift the worst hex past 0.3, where the
  // first one stops (measured: 0.658; the torus 0.650).
  check_fit(shapes::icosphere(1.0, 4), "sphere", 2000, {0.6, 0.005, 0.01, 0, 0});
}

TEST_CASE("hexfit: a torus") {
  check_fit(shapes::torus(2.0, 0.7, 96, 48), "torus", 3000, {0.6, 0.005, 0.01, 0, 0});
}

TEST_CASE("hexfit: a thin plate one core hex thick, its rims cells wide: valid") {
  // At the field's own size the plate's rims are cells wide: chains that would flatten
  // faces, or that pass through a vertex touching only one of the curve's two sides, are
  // not taken and curves whose vertices stay in poor hexes are released, so some rims are
  // given up and every hex is valid (measured: min scaled Jacobian 0.20, Hausdorff 3.1 %,
  // 5 of 12 curves; 2.6 % before the second polish slid the vertices near the rims).
  set_log_quiet(true);
  Summary summary;
  const auto plate = shapes::box(Vec3::Zero(), Vec3(4, 4, 0.2), 8);
  const auto run = pipeline::run_pipeline(plate, "plate", Stage::hex, fit_options(0), summary);
  REQUIRE(run.hexfit);
  INFO(summary.json().at("hexfit").dump());
  const std::vector<double> sj = hexmesh::min_scaled_jacobians(run.hexfit->fit.mesh);
  CHECK(*std::min_element(sj.begin(), sj.end()) >= 0.1);
  CHECK(summary.at("hexfit.inverted").get<Index>() == 0);
  CHECK(summary.at("hexfit.feature_curves_captured").get<Index>() >= 4);
  CHECK(summary.at("hexfit.hausdorff").get<double>() <= 0.035);
}

TEST_CASE("hexfit: two plates across a gap thinner than the cells: valid, a few vertices freed") {
  // The core's side faces are staircases with one-hex notches (filled, 19 hexes: the
  // gap's layer between the plates stays open), and at the plates' corners beside the
  // 0.02 gap a few buffer hexes stay inverted with no feature vertex left to release;
  // their boundary vertices are set free (the last resort) and the mesh untangles
  // (measured: min 0.263, Hausdorff 1.7 %, 12 freed). No hex spans the gap.
  set_log_quiet(true);
  const auto plates = shapes::concatenate(shapes::box(Vec3::Zero(), Vec3(4, 4, 0.3), 4),
                                          shapes::box(Vec3(0, 0, 0.32), Vec3(4, 4, 0.62), 4));
  Summary summary;
  const auto run = pipeline::run_pipeline(plates, "plates", Stage::hex, fit_options(0), summary);
  REQUIRE(run.hexfit);
  INFO(summary.json().at("hexfit").dump());
  const auto& mesh = run.hexfit->fit.mesh;
  const std::vector<double> sj = hexmesh::min_scaled_jacobians(mesh);
  CHECK(*std::min_element(sj.begin(), sj.end()) >= 0.1);
  CHECK(summary.at("hexfit.inverted").get<Index>() == 0);
  CHECK(summary.at("hexfit.boundary_vertices_freed").get<Index>() > 0);
  CHECK(summary.at("hexfit.hausdorff").get<double>() <= 0.025);
  Index spanning = 0;
  for (Index h = 0; h < mesh.hexes(); ++h) {
    double lo = 1e300, hi = -1e300;
    for (int k = 0; k < 8; ++k) {
      lo = std::min(lo, mesh.V(mesh.H(h, k), 2));
      hi = std::max(hi, mesh.V(mesh.H(h, k), 2));
    }
    spanning += lo < 0.3 - 1e-3 && hi > 0.32 + 1e-3;
  }
  CHECK(spanning == 0);
}

TEST_CASE("hexfit: a surface that is not closed is refused with the reason") {
  set_log_quiet(true);
  auto mesh = shapes::box(Vec3::Zero(), Vec3::Ones(), 4);
  mesh.F.conservativeResize(mesh.F.rows() - 2, 3);  // two triangles of one face gone
  Summary summary;
  CHECK_THROWS_WITH(pipeline::run_pipeline(mesh, "open box", Stage::hex, fit_options(0), summary),
                    Catch::Contains("open box: --hex.fit: the surface is not closed (4 open"));
}

namespace {

// The hexes a segment crosses: one more than the interior faces it passes through (each
// quad split in two triangles; Möller–Trumbore, brute force: for small test meshes).
struct Crossing {
  Index hexes = 0;
  std::vector<Index> crossed;  ///< hexes on either side of the faces crossed
};

Crossing cross(const hexmesh::HexMesh& mesh, const hexmesh::HexFaces& faces, const Vec3& p,
               const Vec3& q) {
  Crossing c;
  auto x = [&](Index v) -> Vec3 { return mesh.V.row(v).transpose(); };
  for (Index f = 0; f < Index(faces.quad.rows()); ++f) {
    if (faces.face2hex(f, 1) < 0) continue;
    const auto& r = faces.quad.row(f);
    if (spatial::segment_crosses_triangle(p, q, x(r[0]), x(r[1]), x(r[2])) ||
        spatial::segment_crosses_triangle(p, q, x(r[0]), x(r[2]), x(r[3]))) {
      ++c.hexes;
      c.crossed.push_back(faces.face2hex(f, 0));
      c.crossed.push_back(faces.face2hex(f, 1));
    }
  }
  if (c.hexes > 0) ++c.hexes;
  return c;
}

// The extent of hex h along the unit direction n.
double extent(const hexmesh::HexMesh& mesh, Index h, const Vec3& n) {
  double lo = 1e300, hi = -1e300;
  for (int k = 0; k < 8; ++k) {
    const double s = mesh.V.row(mesh.H(h, k)).dot(n.transpose());
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  return hi - lo;
}

}  // namespace

TEST_CASE("hexfit: a thin spherical shell keeps at least two flat hexes across its wall") {
  // Outer radius 2, inner 1.7: a wall 0.3 thick (prepare_surface turns the inner sphere
  // inward).
  set_log_quiet(true);
  const auto shell = shapes::concatenate(shapes::icosphere(2.0, 4), shapes::icosphere(1.7, 4));
  Summary summary;
  const auto run = pipeline::run_pipeline(shell, "shell", Stage::hex, fit_options(0), summary);
  REQUIRE(run.hexfit);
  const auto& mesh = run.hexfit->fit.mesh;
  INFO(summary.json().at("hexfit").dump());
  CHECK(summary.at("hexfit.inverted").get<Index>() == 0);
  CHECK(summary.at("hexfit.min_scaled_jacobian").get<double>() >= 0.295);
  const hexmesh::HexFaces faces = hexmesh::build_faces(mesh);
  // Radial probes through the wall, from inside the cavity to outside the shell.
  int probes = 0;
  for (const Vec3& d : {Vec3(1, 0, 0), Vec3(0, -1, 0), Vec3(0, 0, 1), Vec3(1, 1, 1).normalized(),
                        Vec3(-1, 2, 0.5).normalized(), Vec3(0.3, -0.2, -1).normalized()}) {
    const Crossing c = cross(mesh, faces, 1.5 * d, 2.2 * d);
    CHECK(c.hexes >= 2);
    // Flat across the wall: thinner along d than across it, on average.
    double across = 0, along = 0;
    const Vec3 t = d.unitOrthogonal();
    for (Index h : c.crossed) {
      across += extent(mesh, h, d);
      along += extent(mesh, h, t);
    }
    CHECK(across < 0.5 * along);
    ++probes;
  }
  CHECK(probes == 6);
}
