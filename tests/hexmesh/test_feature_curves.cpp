// Feature curves and corners of a surface as polylines: a box has 8 corners and 12
// curves of its edge lengths, a cylinder two closed circles and no corner; the polyline
// queries (closest point, point at arc length) are exact on a square.
#include <catch2/catch.hpp>
#include <numbers>

#include "hexmesh/feature_curves.hpp"
#include "shapes/shapes.hpp"
#include "surface/features.hpp"

using namespace octometric;
using namespace octometric::hexmesh;

TEST_CASE("feature curves: a box has 8 corners and 12 curves between them") {
  const auto mesh = shapes::box(Vec3::Zero(), Vec3(1, 2, 3), 4);
  const auto features = surface::find_feature_edges(mesh, 40.0 * std::numbers::pi / 180);
  const FeatureSet set = feature_set(mesh, features);
  CHECK(set.corners.size() == 8);
  REQUIRE(set.curves.size() == 12);
  double total = 0;
  for (const FeatureCurve& c : set.curves) {
    CHECK_FALSE(c.closed());
    CHECK(c.first_corner >= 0);
    CHECK(c.last_corner >= 0);
    CHECK(c.first_corner != c.last_corner);
    // Each runs straight between its two corners.
    const Vec3 a = set.corners[size_t(c.first_corner)], b = set.corners[size_t(c.last_corner)];
    CHECK(c.points.front() == a);
    CHECK(c.points.back() == b);
    CHECK(c.length() == Approx((b - a).norm()).epsilon(1e-12));
    total += c.length();
  }
  CHECK(total == Approx(4 * (1 + 2 + 3)).epsilon(1e-12));
}

TEST_CASE("feature curves: a cylinder's two rims are closed loops without corners") {
  const auto mesh = shapes::cylinder(1.0, 3.0, 48, 6);
  const auto features = surface::find_feature_edges(mesh, 40.0 * std::numbers::pi / 180);
  const FeatureSet set = feature_set(mesh, features);
  CHECK(set.corners.empty());
  REQUIRE(set.curves.size() == 2);
  for (const FeatureCurve& c : set.curves) {
    CHECK(c.closed());
    CHECK(c.points.front() == c.points.back());
    CHECK(c.points.size() == 49);
    // The inscribed 48-gon's perimeter.
    CHECK(c.length() == Approx(2 * 48 * std::sin(std::numbers::pi / 48)).epsilon(1e-12));
  }
}

TEST_CASE("feature curves: closest point and point at arc length on a polyline") {
  FeatureCurve c;
  c.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(0, 0, 0)};
  CHECK(c.length() == Approx(4));
  CHECK((c.closest_point(Vec3(0.25, -3, 5)) - Vec3(0.25, 0, 0)).norm() < 1e-15);
  CHECK((c.closest_point(Vec3(2, 2, 0)) - Vec3(1, 1, 0)).norm() < 1e-15);
  CHECK((c.closest_point(Vec3(0.5, 0.6, 0)) - Vec3(0.5, 1, 0)).norm() < 1e-15);
  CHECK((c.point_at(1.5) - Vec3(1, 0.5, 0)).norm() < 1e-15);
  CHECK((c.point_at(-1) - Vec3(0, 0, 0)).norm() < 1e-15);
  CHECK((c.point_at(9) - Vec3(0, 0, 0)).norm() < 1e-15);
}
