// α-Lipschitz smoothing (Quadros §3, §9): on a real octree's lattice every solid face pair
// ends within the bound, no size rises above the input's largest, exterior leaves are not
// touched, an already-Lipschitz field comes back unchanged, the exact front gives the
// closed-form cone on a line, and the result does not depend on the thread count.
#include <omp.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "../skeleton/skeleton_test_support.hpp"
#include "random_points.hpp"
#include "shapes/shapes.hpp"
#include "sizing/lattice.hpp"
#include "sizing/lipschitz.hpp"

using namespace octometric;
using namespace octometric::sizing;

namespace {

Lattice line(int n) {
  Lattice l;
  for (int i = 0; i < n; ++i) {
    l.point.emplace_back(i, 0, 0);
    l.cell.push_back(1);
    l.solid.push_back(1);
    if (i > 0) l.pairs.emplace_back(Index(i - 1), Index(i));
  }
  return l;
}

struct TorusLattice {
  std::unique_ptr<testing::SkeletonRun> run;
  Lattice lattice;
};

const TorusLattice& torus_lattice() {
  static const TorusLattice t = [] {
    TorusLattice r;
    pipeline::PipelineOptions options;
    options.octree.h_max = 0.1;  // a lattice of some 10⁵ solid leaves
    r.run = testing::run_skeleton(shapes::torus(3, 1, 96, 48), options);
    r.lattice = make_lattice(r.run->tree());
    return r;
  }();
  return t;
}

// A rough field: random sizes in [h, 20 h] with one in fifty leaves at h / 4.
std::vector<double> rough_field(const Lattice& l, double h, std::uint64_t seed) {
  testing::Random random(seed);
  std::vector<double> s(l.point.size(), std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < s.size(); ++i) {
    const double u = random.uniform();
    if (l.solid[i]) s[i] = random.below(50) == 0 ? h / 4 : h * (1 + 19 * u);
  }
  return s;
}

// Largest |s_i − s_j| / (α |p_i − p_j|) over the solid face pairs, recomputed from scratch.
double worst_ratio(const Lattice& l, const std::vector<double>& s, double alpha, Index& pairs) {
  double worst = 0;
  pairs = 0;
  for (const auto& [i, j] : l.pairs) {
    if (!l.solid[size_t(i)] || !l.solid[size_t(j)]) continue;
    const double dist = (l.point[size_t(i)] - l.point[size_t(j)]).norm();
    worst = std::max(worst, std::abs(s[size_t(i)] - s[size_t(j)]) / (alpha * dist));
    ++pairs;
  }
  return worst;
}

double solid_max(const Lattice& l, const std::vector<double>& s) {
  double m = 0;
  for (size_t i = 0; i < s.size(); ++i)
    if (l.solid[i]) m = std::max(m, s[i]);
  return m;
}

}  // namespace

TEST_CASE("lipschitz: a rough field on a torus lattice ends within α on every solid pair") {
  const auto& t = torus_lattice();
  const Lattice& l = t.lattice;
  const double h = t.run->tree().h_min;
  for (const double alpha : {0.3, 1.0}) {
    INFO("alpha " << alpha);
    const auto input = rough_field(l, h, 11);
    auto s = input;
    const LipschitzReport r = make_lipschitz(l, s, alpha);
    Index pairs = 0;
    const double before = worst_ratio(l, input, alpha, pairs);
    const double after = worst_ratio(l, s, alpha, pairs);
    WARN("alpha " << alpha << ": " << pairs << " pairs, violations " << r.violations_before << " → "
                  << r.violations_after_filters << " after " << r.rounds << " rounds (" << r.sweeps
                  << " sweeps), exact step " << r.exact_step << " lowered " << r.exact_lowered
                  << ", drop mean " << r.mean_drop << " largest " << r.largest_drop
                  << "; worst ratio " << before << " → " << after << " in " << r.seconds << " s");
    CHECK(pairs > 100000);
    CHECK(r.pairs == pairs);
    CHECK(r.violations_before > 1000);
    CHECK(r.worst_ratio_before == Approx(before).epsilon(1e-12));
    CHECK(r.violations_after == 0);
    CHECK(after <= 1 + 1e-12);
    CHECK(solid_max(l, s) <= solid_max(l, input));
    CHECK(r.largest_drop > 0);
    CHECK(r.largest_drop < 1);
    // The median raises the isolated h/4 leaves to their neighbours' sizes (it removes
    // outliers both ways), so the mean relative change may be a rise.
    for (size_t i = 0; i < s.size(); ++i) {
      if (l.solid[i]) {
        REQUIRE(std::isfinite(s[i]));
        REQUIRE(s[i] > 0);
      } else {
        REQUIRE(s[i] == input[i]);  // exterior leaves untouched
      }
    }
  }
}

TEST_CASE("lipschitz: mild noise is smoothed by the filters alone") {
  const auto& t = torus_lattice();
  const Lattice& l = t.lattice;
  const double h = t.run->tree().h_min;
  testing::Random random(5);
  std::vector<double> s(l.point.size(), std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < s.size(); ++i)
    if (l.solid[i]) s[i] = 10 * h * (1 + 0.5 * random.uniform());
  const auto input = s;
  const LipschitzReport r = make_lipschitz(l, s, 0.3);
  WARN("mild noise: violations " << r.violations_before << ", rounds " << r.rounds
                                 << ", exact step " << r.exact_step);
  CHECK(r.violations_before > 100);
  CHECK(r.rounds >= 1);
  CHECK_FALSE(r.exact_step);
  Index pairs = 0;
  CHECK(worst_ratio(l, s, 0.3, pairs) <= 1 + 1e-12);
  CHECK(solid_max(l, s) <= solid_max(l, input));
}

TEST_CASE("lipschitz: an already α-Lipschitz field is returned unchanged") {
  const auto& t = torus_lattice();
  const Lattice& l = t.lattice;
  const double alpha = 0.3;
  std::vector<double> s(l.point.size(), std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < s.size(); ++i)  // (α/2)-Lipschitz in space: distance to a point
    if (l.solid[i]) s[i] = 0.05 + 0.5 * alpha * (l.point[i] - Vec3(3, 0, 0)).norm();
  const auto input = s;
  const LipschitzReport r = make_lipschitz(l, s, alpha);
  CHECK(r.violations_before == 0);
  CHECK(r.rounds == 0);
  CHECK(r.sweeps == 0);
  CHECK_FALSE(r.exact_step);
  REQUIRE(s == input);
}

TEST_CASE("lipschitz: the exact front is the min-plus cone, filters lower a spike") {
  const Lattice l = line(5);
  const double alpha = 0.5;
  auto s = std::vector<double>{10, 10, 1, 10, 10};
  FilterSchedule exact_only;
  exact_only.max_rounds = 0;
  const LipschitzReport r = make_lipschitz(l, s, alpha, exact_only);
  CHECK(r.exact_step);
  CHECK(r.exact_lowered == 4);
  CHECK(r.violations_before == 2);
  REQUIRE(s == std::vector<double>{2, 1.5, 1, 1.5, 2});

  // A single large spike is an outlier for the median filter: gone after round 1.
  s = {1, 1, 5, 1, 1};
  const LipschitzReport m = make_lipschitz(l, s, alpha);
  CHECK(m.rounds == 1);
  CHECK_FALSE(m.exact_step);
  REQUIRE(s == std::vector<double>{1, 1, 1, 1, 1});

  // A single small size is an outlier too: the median raises it (the paper's filter) …
  s = {5, 5, 1, 5, 5};
  make_lipschitz(l, s, alpha);
  CHECK(s == std::vector<double>{5, 5, 5, 5, 5});
  // … unless it is off: the mean sweeps and the front only lower sizes.
  FilterSchedule no_median;
  no_median.median_passes = 0;
  s = {5, 5, 1, 5, 5};
  const LipschitzReport n = make_lipschitz(l, s, alpha, no_median);
  CHECK(s[2] == 1);
  for (const double v : s) CHECK(v <= 5);
  Index pairs = 0;
  CHECK(worst_ratio(l, s, alpha, pairs) <= 1 + 1e-12);
  CHECK(n.violations_after == 0);
}

TEST_CASE("lipschitz: identical with 1 and 2 threads") {
  const auto& t = torus_lattice();
  const Lattice& l = t.lattice;
  const auto input = rough_field(l, t.run->tree().h_min, 3);
  const int before = omp_get_max_threads();
  auto one = input, two = input;
  omp_set_num_threads(1);
  const auto r1 = make_lipschitz(l, one, 0.3);
  omp_set_num_threads(2);
  const auto r2 = make_lipschitz(l, two, 0.3);
  omp_set_num_threads(before);
  CHECK(r1.rounds == r2.rounds);
  CHECK(r1.violations_after_filters == r2.violations_after_filters);
  REQUIRE(one == two);
}
