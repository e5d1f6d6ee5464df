// Scaled Jacobian against analytic values (cube 1, shear 1/√(1+s²), a lifted corner
// 1/(1+h²) or −1, mirror −1, collapsed 0) and the mesh statistics: quality over a subset,
// metric edge lengths in a uniform field.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "hexmesh/mesh_stats.hpp"
#include "hexmesh/overlay_grid.hpp"
#include "hexmesh/quality.hpp"
#include "unit_box.hpp"

using namespace octometric;
using namespace octometric::hexmesh;

using octometric::testing::unit_box;

namespace {

// The unit cube as a one-hex mesh, its corners moved by `move(corner, position)`.
template <typename F>
HexMesh one_hex(F move) {
  HexMesh m = overlay_grid(unit_box(), 1);
  for (Index v = 0; v < 8; ++v) m.V.row(v) = move(v, Vec3(m.V.row(v))).transpose();
  return m;
}

metric::MetricField uniform_field(const metric::Metric& M) {
  const auto frame = octree::Frame::around(unit_box(), 0.25);
  return metric::MetricField(frame, octree::LinearOctree(), {M}, 10.0);
}

}  // namespace

TEST_CASE("hexmesh: scaled Jacobian — cube 1, rigid motions and scaling keep it 1") {
  CHECK(min_scaled_jacobian(one_hex([](Index, const Vec3& p) { return p; }), 0) == 1.0);
  const Mat3 R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const HexMesh m =
      one_hex([&](Index, const Vec3& p) { return Vec3(3.5 * (R * p) + Vec3(4, -2, 1)); });
  CHECK(min_scaled_jacobian(m, 0) == Approx(1).margin(1e-14));
}

TEST_CASE("hexmesh: scaled Jacobian — shear 1/√(1+s²), lifted corner 1/(1+h²) then −1") {
  for (const double s : {0.25, 1.0, 3.0}) {
    // x' = x + s z: every corner has two orthogonal unit edges and one tilted by atan(s).
    const HexMesh m =
        one_hex([&](Index, const Vec3& p) { return Vec3(p.x() + s * p.z(), p.y(), p.z()); });
    CHECK(min_scaled_jacobian(m, 0) == Approx(1 / std::sqrt(1 + s * s)).epsilon(1e-14));
  }
  for (const double h : {0.5, 0.9, 2.0, 3.0}) {
    // Corner 0 lifted to (0, 0, h): its edges (1, 0, −h), (0, 1, −h), (0, 0, 1 − h) have
    // determinant 1 − h, so SJ₀ = sign(1 − h) / (1 + h²); corners 1 and 3 give
    // 1/√(1 + h²), the others 1 — until h > 1 puts corner 0 above corner 4, whose frame
    // then turns left-handed: SJ₄ = −1.
    const HexMesh m = one_hex([&](Index v, const Vec3& p) { return v == 0 ? Vec3(0, 0, h) : p; });
    const double expect = h < 1 ? 1 / (1 + h * h) : -1;
    INFO("h = " << h);
    CHECK(min_scaled_jacobian(m, 0) == Approx(expect).epsilon(1e-14));
  }
}

TEST_CASE("hexmesh: scaled Jacobian — mirrored hex −1, collapsed edge 0") {
  CHECK(min_scaled_jacobian(
            one_hex([](Index, const Vec3& p) { return Vec3(p.x(), p.y(), -p.z()); }), 0) ==
        Approx(-1));
  CHECK(min_scaled_jacobian(
            one_hex([](Index v, const Vec3& p) { return v == 4 ? Vec3(0, 0, 0) : p; }), 0) == 0.0);
}

TEST_CASE("hexmesh: mesh stats — quality over a subset, inverted hexes counted") {
  HexMesh m = overlay_grid(unit_box(), 4);
  MeshStats all = mesh_stats(m);
  CHECK(all.hexes == 64);
  CHECK(all.min_scaled_jacobian == Approx(1));
  CHECK(all.mean_scaled_jacobian == Approx(1));
  CHECK(all.inverted == 0);
  CHECK(all.edges == 0);  // no field, no metric figures
  // Push the interior vertex (1,1,1) through its neighbour (2,1,1): the hexes between fold.
  const Index v = 1 + 5 * (1 + 5 * 1);
  m.V(v, 0) = 0.6;  // beyond x = 0.5
  const std::vector<double> sj = min_scaled_jacobians(m);
  std::vector<std::uint8_t> bad(64, 0), good(64, 0);
  Index folded = 0;
  for (Index h = 0; h < 64; ++h) {
    const bool inverted = sj[size_t(h)] <= 0;
    (inverted ? bad : good)[size_t(h)] = 1;
    folded += inverted;
  }
  CHECK(folded == 4);  // the four hexes on its +x side, which it crossed
  CHECK(mesh_stats(m).inverted == 4);
  CHECK(mesh_stats(m, bad).inverted == 4);
  const MeshStats ok = mesh_stats(m, good);
  CHECK(ok.hexes == 60);
  CHECK(ok.inverted == 0);
  CHECK(ok.min_scaled_jacobian > 0);
  CHECK(ok.mean_scaled_jacobian < 1);
}

TEST_CASE("hexmesh: mesh stats — metric lengths in a uniform field") {
  const Index n = 5;
  const HexMesh m = overlay_grid(unit_box(), n);
  const double h = 1.0 / n;
  for (auto how : {metric::Interpolation::cell, metric::Interpolation::log_euclidean}) {
    const auto exact = uniform_field(metric::Metric::identity_scaled(h));
    MeshStats s = mesh_stats(m, {}, &exact, how);
    CHECK(s.edges == 3 * n * (n + 1) * (n + 1));
    CHECK(s.mean_metric_length == Approx(1).epsilon(1e-12));
    CHECK(s.min_metric_length == Approx(1).epsilon(1e-12));
    CHECK(s.max_metric_length == Approx(1).epsilon(1e-12));
    CHECK(s.fraction_in_range == 1.0);
    const auto fine = uniform_field(metric::Metric::identity_scaled(h / 2));
    s = mesh_stats(m, {}, &fine, how, 3);
    CHECK(s.mean_metric_length == Approx(2).epsilon(1e-12));
    CHECK(s.fraction_long == 1.0);
    CHECK(s.fraction_in_range == 0.0);
  }
  // Size h along x, 2h along y and z: the x edges (a third) in range, the others short.
  const auto aniso = uniform_field(metric::Metric::from_sizes(Mat3::Identity(), h, 2 * h, 2 * h));
  std::vector<std::uint8_t> first(size_t(m.hexes()), 0);
  first[0] = 1;
  const MeshStats s = mesh_stats(m, first, &aniso, metric::Interpolation::cell);
  CHECK(s.hexes == 1);
  CHECK(s.edges == 12);
  CHECK(s.fraction_in_range == Approx(4.0 / 12));
  CHECK(s.fraction_short == Approx(8.0 / 12));
  CHECK(s.mean_metric_length == Approx((4 * 1 + 8 * 0.5) / 12.0));
}
