// Quadros's interpolation (Eqs. 12–13) on hand-made lattices whose answers are computed by
// hand: the weighted value between sources, the local sizing function, scope, per-type
// weights, overall_scale and the bounds, the fill of uncovered points, and independence
// from the order of the sources.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "core/error.hpp"
#include "sizing/interpolate_sources.hpp"
#include "sizing/quadros_options.hpp"

using namespace octometric;
using namespace octometric::sizing;

namespace {

// Points along x at the given abscissae, all solid, consecutive points face neighbours.
Lattice line(const std::vector<double>& x) {
  Lattice l;
  for (size_t i = 0; i < x.size(); ++i) {
    l.point.emplace_back(x[i], 0, 0);
    l.cell.push_back(1);
    l.solid.push_back(1);
    if (i > 0) l.pairs.emplace_back(Index(i - 1), Index(i));
  }
  return l;
}

SourcePoint source(const Vec3& c, double size, double scope, SourceType t) {
  SourcePoint p;
  p.centre = c;
  p.size = size;
  p.scope = scope;
  p.type = t;
  return p;
}

QuadrosOptions flat_options() {
  QuadrosOptions o;
  o.end_factor = 0;  // f(d) = s: the sources' sizes enter Eq. 12 as they are
  return o;
}

const SizeBounds kWide{1e-3, 1e3};

double at(const Lattice& l, const std::vector<SourcePoint>& s, const QuadrosOptions& o,
          SizeBounds b = kWide, Index point = 0) {
  InterpolationReport report;
  return interpolate_sources(l, s, o, b, report)[size_t(point)];
}

}  // namespace

TEST_CASE("quadros: Eq. 12 by hand — inverse square distance and size weights") {
  // Point at x = 1; A at x = 0 (d = 1, s = 1), B at x = 3 (d = 2, s = 3).
  // W_dist = (1, 1/4) / (5/4) = (0.8, 0.2); W_size = (1, 1/9) / (10/9) = (0.9, 0.1);
  // s = 1 (0.8 + 0.9) / 2 + 3 (0.2 + 0.1) / 2 = 0.85 + 0.45 = 1.3.
  const Lattice l = line({1});
  std::vector<SourcePoint> s = {source({0, 0, 0}, 1, 10, SourceType::skeleton),
                                source({3, 0, 0}, 3, 10, SourceType::skeleton)};
  CHECK(at(l, s, flat_options()) == Approx(1.3).epsilon(1e-14));

  // The direct formula agrees.
  const std::vector<double> f = {1, 3}, d = {1, 2};
  CHECK(eq12_size(f, d) == Approx(1.3).epsilon(1e-14));
  // A source at distance 0 takes the whole distance weight: (1 + 0.9)/2 + 3 · 0.1/2.
  const std::vector<double> d0 = {0, 2};
  CHECK(eq12_size(f, d0) == Approx(0.95 + 0.15).epsilon(1e-14));

  // The linear local sizing function: f(d) = s (1 − e d / scope), e = 0.1, scope 10:
  // f_A = 0.99, f_B = 3 · 0.98 = 2.94.
  QuadrosOptions o = flat_options();
  o.end_factor = 0.1;
  const double fa = 0.99, fb = 2.94;
  const double wa = 1 / (fa * fa), wb = 1 / (fb * fb);
  const double expected = fa * (0.8 + wa / (wa + wb)) / 2 + fb * (0.2 + wb / (wa + wb)) / 2;
  CHECK(at(l, s, o) == Approx(expected).epsilon(1e-14));
  CHECK(expected < 1.3);

  // A third source C at x = 6 (d = 5) with scope 4 does not reach the point; with scope 6
  // it does: W_dist ∝ (1, 1/4, 1/25), W_size ∝ (1, 1/9, 1/4) with f_C = 2.
  s.push_back(source({6, 0, 0}, 2, 4, SourceType::skeleton));
  CHECK(at(l, s, flat_options()) == Approx(1.3).epsilon(1e-14));
  s.back().scope = 6;
  const double sd = 1 + 0.25 + 0.04, sf = 1 + 1.0 / 9 + 0.25;
  const double with_c =
      (1 * (1 / sd + 1 / sf) + 3 * (0.25 / sd + (1.0 / 9) / sf) + 2 * (0.04 / sd + 0.25 / sf)) / 2;
  CHECK(at(l, s, flat_options()) == Approx(with_c).epsilon(1e-14));
  CHECK(with_c != Approx(1.3));
}

TEST_CASE("quadros: Eq. 13 — per-type weights, overall_scale, d_min and d_max") {
  // Skeleton type at the point: 1.3 (the case above); curvature type: one source of
  // size 2 at distance 1, so s_curvature = 2.
  const Lattice l = line({1});
  const std::vector<SourcePoint> s = {source({0, 0, 0}, 1, 10, SourceType::skeleton),
                                      source({3, 0, 0}, 3, 10, SourceType::skeleton),
                                      source({1, 1, 0}, 2, 10, SourceType::curvature)};
  QuadrosOptions o = flat_options();
  CHECK(at(l, s, o) == Approx(1.3).epsilon(1e-14));  // min(1.3, 2)
  o.skeleton_weight = 2;
  CHECK(at(l, s, o) == Approx(2.0).epsilon(1e-14));  // min(2.6, 2)
  o.curvature_weight = 0.25;
  CHECK(at(l, s, o) == Approx(0.5).epsilon(1e-14));  // min(2.6, 0.5)
  o.curvature_weight = 1;
  o.overall_scale = 0.5;
  CHECK(at(l, s, o) == Approx(1.0).epsilon(1e-14));               // min(2.6, 2) · 0.5
  CHECK(at(l, s, o, {1e-3, 0.9}) == Approx(0.9).epsilon(1e-14));  // d_max
  CHECK(at(l, s, o, {1.5, 10}) == Approx(1.5).epsilon(1e-14));    // d_min
  // Only the curve type's weight changes nothing when there are no curve sources.
  o.curve_weight = 1e-3;
  CHECK(at(l, s, o) == Approx(1.0).epsilon(1e-14));
}

TEST_CASE("quadros: uncovered points take their neighbours' mean, isolated ones d_max") {
  // 0 · 1 · 2 · 3 · 4 along x, gap between 3 and 4 (no pair): sources cover 0 (size 1) and
  // 2 (size 3) only, each with a scope of 0.5.
  Lattice l = line({0, 1, 2, 3, 10});
  l.pairs.pop_back();
  l.solid.push_back(0);  // an exterior leaf at x = 20
  l.point.emplace_back(20, 0, 0);
  l.cell.push_back(1);
  const std::vector<SourcePoint> s = {source({0, 0, 0}, 1, 0.5, SourceType::curve),
                                      source({2, 0, 0}, 3, 0.5, SourceType::curve)};
  InterpolationReport report;
  const auto size = interpolate_sources(l, s, flat_options(), {0.1, 7}, report);
  CHECK(size[0] == 1);
  CHECK(size[1] == Approx(2).epsilon(1e-15));  // (1 + 3) / 2, the first front
  CHECK(size[2] == 3);
  CHECK(size[3] == 3);  // the first front too: its one sized neighbour
  CHECK(size[4] == 7);  // no covered point in its component: d_max
  CHECK(std::isinf(size[5]));
  CHECK(report.points == 5);
  CHECK(report.summed[size_t(SourceType::curve)] == 2);
  CHECK(report.summed[size_t(SourceType::skeleton)] == 0);
  CHECK(report.links[size_t(SourceType::curve)] == 2);
  CHECK(report.links[size_t(SourceType::skeleton)] == 0);
  CHECK(report.filled == 2);
  CHECK(report.defaulted == 1);
}

TEST_CASE("quadros: interpolation does not depend on the order of the sources") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 10);
  std::vector<double> x;
  for (int i = 0; i < 200; ++i) x.push_back(0.05 * i);
  const Lattice l = line(x);
  std::vector<SourcePoint> s;
  // Type t is fine (0.05 … 0.15) on its third of the line, coarse (1 … 2) elsewhere.
  for (int i = 0; i < 300; ++i) {
    const int t = i % kSourceTypes;
    const Vec3 c(u(rng), u(rng) / 10, 0);
    const bool fine = int(c.x() / (10.0 / 3)) == t;
    const double size = fine ? 0.05 + u(rng) / 100 : 1 + u(rng) / 10;
    s.push_back(source(c, size, 0.5 + u(rng) / 5, SourceType(t)));
  }
  InterpolationReport r1, r2;
  const auto a = interpolate_sources(l, s, QuadrosOptions{}, kWide, r1);
  std::shuffle(s.begin(), s.end(), rng);
  const auto b = interpolate_sources(l, s, QuadrosOptions{}, kWide, r2);
  CHECK(r1.links[0] + r1.links[1] + r1.links[2] > 1000);
  REQUIRE(a == b);

  // Brute force over every source, every type summed (no range tree, no skipped types):
  // the same field to rounding.
  QuadrosOptions o;
  o.curvature_weight = 0.9;
  o.curve_weight = 1.1;
  const auto fast = interpolate_sources(l, s, o, kWide, r2);
  Index winners[kSourceTypes] = {0, 0, 0}, uncovered = 0;
  for (size_t v = 0; v < l.point.size(); ++v) {
    double best = std::numeric_limits<double>::infinity();
    int winner = -1;
    for (int t = 0; t < kSourceTypes; ++t) {
      std::vector<double> f, d;
      for (const auto& src : s) {
        const double dist = (l.point[v] - src.centre).norm();
        if (src.type != SourceType(t) || dist > src.scope) continue;
        d.push_back(dist);
        f.push_back(local_size(src, dist, o.end_factor));
      }
      if (f.empty()) continue;
      const double st = eq12_size(f, d) * type_weight(o, SourceType(t));
      if (st < best) {
        best = st;
        winner = t;
      }
    }
    if (winner < 0) {
      ++uncovered;
      continue;
    }
    ++winners[winner];
    REQUIRE(fast[v] == Approx(std::clamp(best, kWide.d_min, kWide.d_max)).epsilon(1e-12));
  }
  CHECK(winners[0] > 10);
  CHECK(winners[1] > 10);
  CHECK(winners[2] > 10);
  CHECK(r2.summed[0] + r2.summed[1] + r2.summed[2] < 3 * Index(l.point.size() - uncovered));
}

TEST_CASE("quadros options: defaults validate, out-of-range values name their key") {
  QuadrosOptions o;
  CHECK_NOTHROW(o.validate());
  CHECK_FALSE(o.skeleton_sources);
  auto fails = [](auto change, const std::string& key) {
    QuadrosOptions bad;
    change(bad);
    try {
      bad.validate();
      FAIL("no BadOption for " << key);
    } catch (const BadOption& e) {
      CHECK_THAT(e.what(), Catch::Contains("sizing." + key));
    }
  };
  fails([](QuadrosOptions& b) { b.lipschitz = 0; }, "lipschitz");
  fails([](QuadrosOptions& b) { b.overall_scale = -1; }, "overall-scale");
  fails([](QuadrosOptions& b) { b.curvature_weight = std::nan(""); }, "curvature-weight");
  fails(
      [](QuadrosOptions& b) {
        b.d_min = 2;
        b.d_max = 1;
      },
      "d-min");
  fails([](QuadrosOptions& b) { b.end_factor = 1; }, "end-factor");
  fails([](QuadrosOptions& b) { b.curve_divisions = 0.5; }, "curve-divisions");
  fails([](QuadrosOptions& b) { b.mean_sweeps = 0; }, "mean-sweeps");
  fails([](QuadrosOptions& b) { b.skeleton_scope = 0; }, "skeleton-scope");
}
