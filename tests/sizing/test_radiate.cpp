// Radiation (sizing/radiate.hpp): the closed forms against Zhu §4.2's growth loop run as
// written, and the branch-and-bound envelope against a brute-force loop — the same
// doubles, whatever the entity order or thread count.
#include <omp.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "core/error.hpp"
#include "sizing/radiate.hpp"

using namespace octometric;
using namespace octometric::sizing;

namespace {

// Zhu §4.2 verbatim: grow until R_n ≤ R ≤ R_n+1, then interpolate linearly.
double zhu_loop(double s, double g, double r) {
  double s_n = s, s_next = s, r_next = s, r_n = 0;
  while (!(r_n <= r && r <= r_next)) {
    s_n = s_next;
    r_n = r_next;
    s_next = s_n * g;
    r_next = r_n + s_next;
  }
  const double gamma = (r - r_n) / (r_next - r_n);
  return (1 - gamma) * s_n + gamma * s_next;
}

std::vector<SourceEntity> random_entities(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> x(-5, 5), size(0.01, 1.5), small(-0.7, 0.7);
  std::vector<SourceEntity> out;
  auto v = [&] { return Vec3(x(rng), x(rng), x(rng)); };
  for (int i = 0; i < n; ++i) {
    const Vec3 a = v();
    const Vec3 d1(small(rng), small(rng), small(rng)), d2(small(rng), small(rng), small(rng));
    switch (i % 4) {
      case 0:
        out.push_back(SourceEntity::point(a, size(rng)));
        break;
      case 1:
        out.push_back(SourceEntity::segment(a, a + d1, size(rng)));
        break;
      case 2:
        out.push_back(SourceEntity::triangle(a, a + d1, a + d2, size(rng)));
        break;
      default: {
        Box3 b;
        b.extend(a);
        b.extend(Vec3(a + d1));
        out.push_back(SourceEntity::box(b, size(rng)));
      }
    }
  }
  return out;
}

std::vector<Vec3> random_points(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> x(-7, 7);
  std::vector<Vec3> p(static_cast<size_t>(n));
  for (auto& q : p) q = Vec3(x(rng), x(rng), x(rng));
  return p;
}

}  // namespace

TEST_CASE("radiate: the zhu-loop closed form is the §4.2 loop, linear has slope g − 1") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> s(0.01, 2), g(1.01, 2), r(0, 30);
  double worst = 0;
  for (int i = 0; i < 20000; ++i) {
    const double si = s(rng), gi = g(rng), ri = r(rng);
    const Radiation law{gi, std::numeric_limits<double>::infinity(), GrowthLaw::zhu_loop};
    worst = std::max(worst, std::abs(grown_size(si, ri, law) / zhu_loop(si, gi, ri) - 1));
  }
  CHECK(worst < 1e-12);
  // The plateau of width s, then slope 1 − 1/g.
  const Radiation zhu{1.2, 1e9, GrowthLaw::zhu_loop};
  CHECK(grown_size(0.05, 0.04, zhu) == 0.05);
  CHECK(grown_size(0.05, 6.05, zhu) == Approx(0.05 + 6 / 6.0).epsilon(1e-14));
  const Radiation linear{1.2, 1e9, GrowthLaw::linear};
  CHECK(grown_size(0.05, 5, linear) == Approx(1.05).epsilon(1e-14));
  // g = 1: no growth under either law.
  CHECK(grown_size(0.3, 7, {1.0, 1e9, GrowthLaw::linear}) == 0.3);
  CHECK(grown_size(0.3, 7, {1.0, 1e9, GrowthLaw::zhu_loop}) == 0.3);
}

TEST_CASE("radiate: distances to entities") {
  const Vec3 q(1, 2, 3);
  CHECK(distance_to(SourceEntity::point(Vec3(1, 2, 0), 1), q) == 3);
  CHECK(distance_to(SourceEntity::segment(Vec3(0, 0, 0), Vec3(0, 0, 10), 1), q) ==
        Approx(std::sqrt(5.0)));
  CHECK(distance_to(SourceEntity::segment(Vec3(0, 0, 0), Vec3(0, 0, 1), 1), q) ==
        Approx(std::sqrt(1 + 4 + 4.0)));
  CHECK(distance_to(SourceEntity::triangle(Vec3(0, 0, 0), Vec3(5, 0, 0), Vec3(0, 5, 0), 1), q) ==
        Approx(3));
  Box3 b{Vec3(0, 0, 0), Vec3(2, 2, 2)};
  CHECK(distance_to(SourceEntity::box(b, 1), Vec3(1, 1, 1)) == 0);  // inside
  CHECK(distance_to(SourceEntity::box(b, 1), q) == Approx(1));
}

TEST_CASE("radiate: branch and bound equals brute force exactly, both laws") {
  std::mt19937 rng(11);
  for (const auto law : {GrowthLaw::linear, GrowthLaw::zhu_loop})
    for (const double limit : {0.4, 2.0, 1e9}) {
      INFO(to_string(law) << " limit " << limit);
      const auto entities = random_entities(rng, 600);
      const auto points = random_points(rng, 3000);
      const Radiation r{1.3, limit, law};
      const RadiationField field(entities, r);
      const auto fast = radiate(field, points);
      const auto slow = radiate_brute_force(entities, r, points);
      Index differ = 0, below_limit = 0;
      for (size_t i = 0; i < points.size(); ++i) {
        differ += fast[i] != slow[i];
        below_limit += fast[i] < limit;
      }
      CHECK(differ == 0);
      CHECK(below_limit > 100);  // the sources matter
    }
}

TEST_CASE("radiate: independent of thread count and entity order, mask and caps") {
  std::mt19937 rng(5);
  auto entities = random_entities(rng, 2000);
  const auto points = random_points(rng, 20000);
  const Radiation r{1.2, 1.0, GrowthLaw::linear};
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto one = radiate(RadiationField(entities, r), points);
  omp_set_num_threads(std::max(2, threads));
  const auto many = radiate(RadiationField(entities, r), points);
  std::shuffle(entities.begin(), entities.end(), rng);
  const auto shuffled = radiate(RadiationField(entities, r), points);
  omp_set_num_threads(threads);
  CHECK(one == many);
  CHECK(one == shuffled);
  // A mask leaves +infinity; sizes at or above the limit radiate nothing; no source: the limit.
  std::vector<char> mask(points.size(), 0);
  mask[3] = 1;
  const auto masked = radiate(RadiationField(entities, r), points, mask);
  CHECK(masked[3] == one[3]);
  CHECK(std::isinf(masked[4]));
  const RadiationField big({SourceEntity::point(Vec3::Zero(), 2.0)}, r);
  CHECK(big.entity_count() == 0);
  CHECK(big.size_at(Vec3::Zero()) == 1.0);
  const RadiationField none({}, r);
  CHECK(none.size_at(Vec3(1, 2, 3)) == 1.0);
  CHECK_THROWS_AS(RadiationField({}, Radiation{0.9, 1.0, GrowthLaw::linear}), BadOption);
  CHECK_THROWS_AS(parse_growth_law("geometric"), BadOption);
  CHECK(parse_growth_law("zhu-loop") == GrowthLaw::zhu_loop);
}
