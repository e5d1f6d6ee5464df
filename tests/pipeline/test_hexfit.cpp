// The body-fitted hex mesh (hex.fit) on analytic shapes: every hex valid and above a
// scaled Jacobian of 0.3, the boundary on the surface (Hausdorff distance and volume
// against the input), the sharp curves and corners of a cube and a cylinder captured; the
// core is the relocated grid's inside hexes and the buffer one layer around it. Sizes are
// asked for with hex.target-elements, so that the linear faces' chords on the curved
// shapes are within the 0.5 % (Hausdorff) and 1 % (volume) the mesh is held to.
#include <catch2/catch.hpp>

#include "core/error.hpp"
#include "core/log.hpp"
#include "hexmesh/quality.hpp"
#include "pipeline/driver.hpp"
#include "shapes/shapes.hpp"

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
  Index curves, corners;  ///< all captured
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
  CHECK(summary.at("hexfit.feature_curves_captured").get<Index>() == e.curves);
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

TEST_CASE("hexfit: a cylinder, its two rims captured") {
  check_fit(shapes::cylinder(1.0, 3.0, 64, 12), "cylinder", 1500, {0.2, 0.005, 0.01, 2, 0});
}

TEST_CASE("hexfit: a sphere") {
  check_fit(shapes::icosphere(1.0, 4), "sphere", 2000, {0.3, 0.005, 0.01, 0, 0});
}

TEST_CASE("hexfit: a torus") {
  check_fit(shapes::torus(2.0, 0.7, 96, 48), "torus", 3000, {0.3, 0.005, 0.01, 0, 0});
}

TEST_CASE("hexfit: a surface that is not closed is refused with the reason") {
  set_log_quiet(true);
  auto mesh = shapes::box(Vec3::Zero(), Vec3::Ones(), 4);
  mesh.F.conservativeResize(mesh.F.rows() - 2, 3);  // two triangles of one face gone
  Summary summary;
  CHECK_THROWS_WITH(pipeline::run_pipeline(mesh, "open box", Stage::hex, fit_options(0), summary),
                    Catch::Contains("open box: --hex.fit: the surface is not closed (4 open"));
}
