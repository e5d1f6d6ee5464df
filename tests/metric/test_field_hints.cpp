// MetricField::metrics_at with per-point leaf hints (the relocation's lookups): the same
// metrics as without hints, bit for bit, for both interpolations, as points move inside
// and across leaves and leave the root; each hint ends as the leaf holding its point;
// stale or invalid hints are searched again. A batch large enough to be looked up in
// Morton order gives each point's own metric_at, bit for bit, in the input's slots.
#include <catch2/catch.hpp>
#include <random>

#include "metric/field.hpp"
#include "unit_box.hpp"

using namespace octometric;
using metric::Metric;

namespace {

// A field on the uniform octree of level 3 over the unit cube (padded), each leaf's
// metric varying in size and direction with its centre.
metric::MetricField varying_field() {
  const auto frame = octree::Frame::around(testing::unit_box(), 0.05);
  std::vector<octree::Octant> leaves;
  std::vector<Metric> metrics;
  const int level = 3;
  for (std::uint64_t k = 0; k < (std::uint64_t(1) << (3 * level)); ++k) {
    leaves.push_back(octree::from_morton_key(k << (3 * (octree::kMaxLevel - level)), level));
    const Vec3 c = frame.cell_centre(leaves.back());
    const Mat3 R = Eigen::AngleAxisd(2 * c.y(), Vec3(1, 1, 0).normalized()).toRotationMatrix();
    metrics.push_back(Metric::from_sizes(R, 0.05 + 0.1 * c.x(), 0.1, 0.2 - 0.1 * c.z()));
  }
  return metric::MetricField(frame, octree::LinearOctree(std::move(leaves)), std::move(metrics),
                             5.0);
}

}  // namespace

TEST_CASE("field: hinted lookups give the unhinted metrics bit for bit") {
  const auto field = varying_field();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.1, 1.1), step(-0.04, 0.04);
  std::vector<Vec3> p(2000);
  for (auto& q : p) q = Vec3(u(rng), u(rng), u(rng));
  std::vector<Index> hint(p.size(), -1);
  hint[0] = 1 << 20;  // out of range: searched again
  std::vector<Metric> plain(p.size()), hinted(p.size());
  for (auto how : {metric::Interpolation::cell, metric::Interpolation::log_euclidean})
    for (int round = 0; round < 6; ++round) {
      field.metrics_at(p, plain, how);
      field.metrics_at(p, hinted, how, hint);
      for (size_t i = 0; i < p.size(); ++i) {
        INFO("point " << i << " round " << round);
        REQUIRE(hinted[i].m == plain[i].m);
      }
      for (auto& q : p) q += Vec3(step(rng), step(rng), step(rng));
    }
  // After a lookup at the final positions, the hints of points inside the root hold them.
  field.metrics_at(p, hinted, metric::Interpolation::cell, hint);
  const auto& frame = field.frame();
  for (size_t i = 0; i < p.size(); ++i) {
    std::uint32_t x, y, z;
    if (!frame.to_index(p[i], x, y, z)) continue;
    const auto& o = field.tree().leaf(hint[i]);
    CHECK((x >= o.x && x - o.x < o.length() && y >= o.y && y - o.y < o.length() && z >= o.z &&
           z - o.z < o.length()));
  }
}

TEST_CASE("field: a large batch (looked up in Morton order) gives each point's metric_at") {
  const auto field = varying_field();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.2, 1.2);  // some outside the root
  std::vector<Vec3> p(40000);
  for (auto& q : p) q = Vec3(u(rng), u(rng), u(rng));
  p[5] = p[6];  // a tie keeps both slots
  std::vector<Metric> batch(p.size());
  for (auto how : {metric::Interpolation::cell, metric::Interpolation::log_euclidean}) {
    field.metrics_at(p, batch, how);
    for (size_t i = 0; i < p.size(); ++i) {
      INFO("point " << i);
      REQUIRE(batch[i].m == field.metric_at(p[i], how).m);
    }
  }
}
