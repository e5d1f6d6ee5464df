// The metric stage on shapes with known answers (doc/design.md, "Truths the tests check"),
// its invariants (SPD everywhere, nᵀMn = h_τ⁻², the gradation bound on every face
// pair, no swelling in log-Euclidean diffusion, thread independence) and the field
// file round trip.
#include <omp.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <random>

#include "../skeleton/skeleton_test_support.hpp"
#include "core/error.hpp"
#include "metric/build_metric.hpp"
#include "metric/field.hpp"
#include "pipeline/driver.hpp"
#include "shapes/shapes.hpp"
#include "temp_dir.hpp"

using namespace octometric;
using metric::Metric;

namespace {

struct MetricRun {
  std::unique_ptr<testing::SkeletonRun> run;
  std::vector<Metric> metrics;
  metric::MetricReport report;
};

MetricRun run_metric(const surface::TriangleMesh& mesh, const pipeline::PipelineOptions& options) {
  MetricRun r;
  r.run = testing::run_skeleton(mesh, options);
  const metric::SurfaceGeometry g{*r.run->bvh, r.run->surface.split.mesh, r.run->surface.curvature};
  r.metrics =
      metric::build_metric(r.run->tree(), g, r.run->skel().thickness, options.metric, r.report);
  return r;
}

// Smallest eigenvalue of G^{-1/2} M G^{-1/2}: ≥ 1 when M asks for sizes no larger than
// G in every direction (M ⊇ G).
double containment(const Metric& m, const Metric& g) {
  const Eigen::GeneralizedSelfAdjointEigenSolver<Mat3> e(m.matrix(), g.matrix());
  return e.eigenvalues().minCoeff();
}

}  // namespace

TEST_CASE("metric: slab — size t/3 across, h_max along, both diffusions, SPD") {
  const double t = 1.0;
  for (auto d : {metric::Diffusion::euclidean, metric::Diffusion::log_euclidean}) {
    INFO(metric::to_string(d));
    pipeline::PipelineOptions options;
    options.octree.h_min = t / 16;
    options.metric.diffusion = d;
    const auto r = run_metric(shapes::box(Vec3(0, 0, 0), Vec3(20 * t, 20 * t, t), 20), options);
    const auto& tree = r.run->tree();
    CHECK(r.report.spd_violations == 0);
    double worst_normal = 0, worst_tangent = 0;
    Index checked = 0;
    for (Index i = 0; i < tree.tree.size(); ++i) {
      REQUIRE(r.metrics[size_t(i)].is_spd());
      if (tree.cell_class[size_t(i)] == octree::CellClass::exterior) continue;
      const Vec3 c = tree.frame.cell_centre(tree.tree.leaf(i));
      if (c.x() < 2 * t || c.x() > 18 * t || c.y() < 2 * t || c.y() > 18 * t) continue;
      const Metric& m = r.metrics[size_t(i)];
      worst_normal = std::max(worst_normal, std::abs(m.size_along(Vec3::UnitZ()) / (t / 3) - 1));
      for (const Vec3& v : {Vec3(Vec3::UnitX()), Vec3(Vec3::UnitY())})
        worst_tangent = std::max(worst_tangent, std::abs(m.size_along(v) / tree.h_max - 1));
      ++checked;
    }
    WARN(metric::to_string(d) << ": worst normal size error " << worst_normal << ", tangential "
                              << worst_tangent << " over " << checked);
    CHECK(checked > 1000);
    CHECK(worst_normal <= 0.10);
    // Boundary cells are exact; interior cells feel the rim's metric (size t/3 along x or
    // y) through the sheet, decaying like exp(−πd/t): at d = 2t a 0.2% share, which
    // term-by-term diffusion weighs by the rim's large eigenvalue (9 / t² against
    // h_max⁻²). Measured: 0.28% log-Euclidean, 6.0% Euclidean.
    CHECK(worst_tangent <= (d == metric::Diffusion::log_euclidean ? 0.01 : 0.08));
  }
}

TEST_CASE("metric: cylinder — θr around, ≥ 5× along the axis, smallest size across it") {
  const double radius = 1.0;
  pipeline::PipelineOptions options;
  const auto r = run_metric(shapes::cylinder(radius, 20 * radius, 96, 200), options);
  const auto& tree = r.run->tree();
  const metric::SurfaceGeometry g{*r.run->bvh, r.run->surface.split.mesh, r.run->surface.curvature};
  const double target = options.metric.curvature_angle * radius;
  double worst = 0, min_ratio = 1e9, worst_axis = 0;
  Index checked = 0;
  for (Index i = 0; i < tree.tree.size(); ++i) {
    if (tree.cell_class[size_t(i)] != octree::CellClass::boundary) continue;
    const Vec3 c = tree.frame.cell_centre(tree.tree.leaf(i));
    if (c.z() < 2 || c.z() > 18) continue;  // the side wall, away from the caps
    const auto f = metric::surface_frame(g, c);
    const Vec3 around = Vec3::UnitZ().cross(f.n).normalized();
    const Metric& m = r.metrics[size_t(i)];
    worst = std::max(worst, std::abs(m.size_along(around) / target - 1));
    min_ratio = std::min(min_ratio, m.size_along(Vec3::UnitZ()) / m.size_along(around));
    const auto e = m.eigen();
    worst_axis = std::max(worst_axis, std::abs(e.vectors.col(2).dot(Vec3::UnitZ())));
    ++checked;
  }
  WARN("cylinder: worst circumferential error " << worst << ", min axial/around " << min_ratio
                                                << ", max |v_min·axis| " << worst_axis << " over "
                                                << checked);
  CHECK(checked > 100);
  CHECK(worst <= 0.10);
  CHECK(min_ratio >= 5);
  CHECK(worst_axis < 0.1);
}

TEST_CASE("metric: nᵀ M n = h_τ⁻² at boundary cells before diffusion") {
  pipeline::PipelineOptions options;
  auto run = testing::run_skeleton(shapes::torus(3, 1, 96, 48), options);
  const auto& tree = run->tree();
  const metric::SurfaceGeometry g{*run->bvh, run->surface.split.mesh, run->surface.curvature};
  Index checked = 0;
  for (Index i = 0; i < tree.tree.size(); ++i) {
    if (tree.cell_class[size_t(i)] != octree::CellClass::boundary) continue;
    const auto f = metric::surface_frame(g, tree.frame.cell_centre(tree.tree.leaf(i)));
    const double tau = run->skel().thickness[size_t(i)];
    const Metric m = metric::boundary_metric(f, tau, options.metric, tree.h_min, tree.h_max);
    const double h_tau = std::clamp(tau / options.metric.cells_across, tree.h_min, tree.h_max);
    REQUIRE(m.quadratic(f.n) == Approx(1 / (h_tau * h_tau)).epsilon(1e-9));
    REQUIRE(std::abs(f.n.dot(f.t1)) < 1e-12);
    ++checked;
  }
  CHECK(checked > 1000);
}

TEST_CASE("metric: gradation bounds growth on every face pair, rate 0 changes nothing") {
  pipeline::PipelineOptions options;
  const auto base = run_metric(shapes::torus(3, 1, 96, 48), options);
  const auto& tree = base.run->tree();
  auto graded = base.metrics;
  CHECK(metric::apply_gradation(tree, graded, 0.0) == 0);
  REQUIRE(graded == base.metrics);
  const double rate = 0.3;
  metric::GradationReport report;
  const Index changed = metric::apply_gradation(tree, graded, rate, &report);
  CHECK(changed > 100);
  WARN("leaves " << tree.tree.size() << " pops " << report.pops << " tests " << report.tests
                 << " updates " << report.updates);
  // Each sorted size (largest, middle, smallest): h_k(j) ≤ h_k(i) + r·l on every ordered
  // face pair; the axes are kept.
  double worst = 0;  // largest h_k(j) / (h_k(i) + r·l)
  Index pairs = 0, binding = 0;
  std::vector<Index> around;
  for (Index i = 0; i < tree.tree.size(); ++i) {
    REQUIRE(graded[size_t(i)].is_spd());
    tree.tree.neighbours(i, octree::Connectivity::face, around);
    const Vec3 ci = tree.frame.cell_centre(tree.tree.leaf(i));
    const Vec3 hi = graded[size_t(i)].sizes();
    for (const Index j : around) {
      const double l = (tree.frame.cell_centre(tree.tree.leaf(j)) - ci).norm();
      const Vec3 hj = graded[size_t(j)].sizes();
      for (int k = 0; k < 3; ++k) {
        const double ratio = hj[k] / (hi[k] + rate * l);
        worst = std::max(worst, ratio);
        binding += ratio > 1 - 1e-9;
      }
      ++pairs;
    }
    // Gradation only refines: M_i ⊇ its ungraded metric, with the same axes.
    REQUIRE(containment(graded[size_t(i)], base.metrics[size_t(i)]) >= 1 - 1e-9);
    if (!(graded[size_t(i)] == base.metrics[size_t(i)])) {
      const auto a = graded[size_t(i)].eigen(), b = base.metrics[size_t(i)].eigen();
      for (int k = 0; k < 3; ++k)
        if (a.values[k] != b.values[k] && b.values[(k + 1) % 3] != b.values[k] &&
            b.values[(k + 2) % 3] != b.values[k])
          REQUIRE(std::abs(a.vectors.col(k).dot(b.vectors.col(k))) > 1 - 1e-9);
    }
  }
  WARN("gradation: " << changed << " leaves changed; " << pairs << " pairs, " << binding
                     << " binding sizes; worst ratio " << worst);
  CHECK(binding > 100);
  CHECK(worst <= 1 + 1e-12);
}

TEST_CASE("metric: log-Euclidean diffusion shows no swelling between two Dirichlet layers") {
  // A 16×4×4 grid of unit cells; the x = 0 and x = 15 layers fixed to metrics of the same
  // determinant, stretched along y and along z: between them det M is constant for
  // log-Euclidean diffusion and swells above it for the term-by-term one.
  octree::Octree t;
  t.frame.origin = Vec3::Zero();
  t.frame.root_size = 16;
  for (int l = 0; l < 4; ++l) t.tree.refine(std::vector<char>(size_t(t.tree.size()), 1));
  t.cell_class.assign(size_t(t.tree.size()), octree::CellClass::exterior);
  std::vector<char> fixed(size_t(t.tree.size()), 0);
  const Metric a = Metric::from_sizes(Mat3::Identity(), 1, 8, 0.5);
  const Metric b = Metric::from_sizes(Mat3::Identity(), 1, 0.5, 8);
  std::vector<Metric> m(size_t(t.tree.size()), Metric::identity_scaled(1));
  for (Index i = 0; i < t.tree.size(); ++i) {
    const Vec3 c = t.frame.cell_centre(t.tree.leaf(i));
    if (c.y() > 4 || c.z() > 4) continue;
    t.cell_class[size_t(i)] = octree::CellClass::interior;
    if (c.x() < 1 || c.x() > 15) {
      fixed[size_t(i)] = 1;
      m[size_t(i)] = c.x() < 1 ? a : b;
    }
  }
  const auto graph = skeleton::build_cell_graph(t);
  for (auto d : {metric::Diffusion::log_euclidean, metric::Diffusion::euclidean}) {
    auto field = m;
    skeleton::SolveReport worst;
    CHECK(metric::diffuse_metrics(t, graph, field, fixed, d, 1e-10, 0.01, 100, worst) == 0);
    std::vector<double> det;
    for (int x = 0; x < 16; ++x) {
      std::uint32_t ix, iy, iz;
      REQUIRE(t.frame.to_index(Vec3(x + 0.5, 1.5, 1.5), ix, iy, iz));
      det.push_back(field[size_t(t.tree.find_leaf(ix, iy, iz))].determinant());
    }
    const double end = a.determinant();
    const double peak = *std::max_element(det.begin(), det.end());
    INFO(metric::to_string(d) << ": det at the ends " << end << ", largest " << peak);
    if (d == metric::Diffusion::log_euclidean) {
      for (const double v : det) CHECK(v == Approx(end).epsilon(1e-6));
    } else {
      CHECK(peak > 2 * end);  // the swelling the log-Euclidean scheme avoids
    }
  }
}

TEST_CASE("metric: identical with 1 and 2 threads") {
  pipeline::PipelineOptions options;
  options.metric.gradation = 0.5;
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto one = run_metric(shapes::torus(3, 1, 64, 32), options);
  omp_set_num_threads(2);
  const auto two = run_metric(shapes::torus(3, 1, 64, 32), options);
  omp_set_num_threads(before);
  REQUIRE(one.metrics == two.metrics);
}

TEST_CASE("metric field: save, load, and every query answers bit for bit") {
  pipeline::PipelineOptions options;
  const auto r = run_metric(shapes::torus(3, 1, 64, 32), options);
  const auto& tree = r.run->tree();
  const metric::MetricField field(tree.frame, tree.tree, r.metrics, r.report.h_inf);
  testing::TempDir dir("field");
  const auto path = dir / "field.omf";
  field.save(path);
  const auto loaded = metric::MetricField::load(path);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-5, 5);
  std::vector<Vec3> points;
  for (int k = 0; k < 5000; ++k) points.emplace_back(u(rng), u(rng), u(rng) / 2);
  points.emplace_back(100, 0, 0);  // outside the root
  for (auto how : {metric::Interpolation::cell, metric::Interpolation::log_euclidean}) {
    std::vector<Metric> a(points.size()), b(points.size());
    field.metrics_at(points, a, how);
    loaded.metrics_at(points, b, how);
    REQUIRE(a == b);
    for (const auto& m : a) REQUIRE(m.is_spd());
    CHECK(a.back() == Metric::identity_scaled(r.report.h_inf));
  }
  // The log-Euclidean query is continuous: at a leaf's corner it equals the corner mean
  // from either side (two points a hair apart across a face answer nearly alike).
  // Corrupted and truncated files are refused.
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  auto write = [&](const std::string& b) {
    std::ofstream out(dir / "bad.omf", std::ios::binary);
    out.write(b.data(), std::streamsize(b.size()));
  };
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x10;
  write(flipped);
  CHECK_THROWS_AS(metric::MetricField::load(dir / "bad.omf"), BadInput);
  write(bytes.substr(0, bytes.size() - 9));
  CHECK_THROWS_AS(metric::MetricField::load(dir / "bad.omf"), BadInput);
  write("OMFIELD");
  CHECK_THROWS_AS(metric::MetricField::load(dir / "bad.omf"), BadInput);
  CHECK_THROWS_AS(metric::MetricField::load(dir / "missing.omf"), BadInput);
}

TEST_CASE("metric field: log-Euclidean queries are continuous across leaf faces") {
  pipeline::PipelineOptions options;
  const auto r = run_metric(shapes::torus(3, 1, 64, 32), options);
  const auto& tree = r.run->tree();
  const metric::MetricField field(tree.frame, tree.tree, r.metrics, r.report.h_inf);
  // Either side of the centre of each shared face (the smaller leaf's face), 1e-9 of the
  // smaller leaf's size away: log M differs by O(1e-9) of its scale on same-size faces
  // and on faces between a leaf and a larger one (hanging corners get the coarse face's
  // interpolation, so the two sides agree).
  double worst_same = 0, worst_coarse = 0;
  Index same = 0, coarse = 0;
  std::vector<Index> around;
  for (Index i = 0; i < tree.tree.size(); i += 7) {
    const auto& oi = tree.tree.leaf(i);
    tree.tree.neighbours(i, octree::Connectivity::face, around);
    for (const Index j : around) {
      const auto& oj = tree.tree.leaf(j);
      if (oj.level < oi.level) continue;  // seen from the smaller (or equal) side only
      const Vec3 ci = tree.frame.cell_centre(oi), cj = tree.frame.cell_centre(oj);
      Vec3 n = Vec3::Zero();
      int axis = 0;
      (cj - ci).cwiseAbs().maxCoeff(&axis);
      n[axis] = cj[axis] > ci[axis] ? 1 : -1;
      const double half = 0.5 * tree.frame.cell_size(oj.level);
      const Vec3 p = cj - half * n;  // centre of j's face on i
      const double eps = 1e-9 * 2 * half;
      const Mat3 a = field.metric_at(p - eps * n, metric::Interpolation::log_euclidean).log();
      const Mat3 b = field.metric_at(p + eps * n, metric::Interpolation::log_euclidean).log();
      const double jump = (a - b).norm() / std::max(1.0, a.norm());
      if (oi.level == oj.level) {
        worst_same = std::max(worst_same, jump);
        ++same;
      } else {
        worst_coarse = std::max(worst_coarse, jump);
        ++coarse;
      }
    }
  }
  WARN(same << " same-size faces, worst jump " << worst_same << "; " << coarse
            << " faces on a larger leaf, worst jump " << worst_coarse);
  CHECK(same > 1000);
  CHECK(coarse > 100);
  CHECK(worst_same < 1e-6);
  CHECK(worst_coarse < 1e-6);
}
