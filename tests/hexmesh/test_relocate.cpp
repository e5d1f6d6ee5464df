// Spring relocation (Tchon Eq. 5–6), each with both solvers (picard, jacobi): a uniform
// metric leaves a uniform grid in place; a metric asking for small sizes near the plane
// x = 1/2 pulls the vertices there and equidistributes the metric edge lengths; box
// vertices stay exactly on their faces; results bit-identical with 1 and 2 threads;
// convergence and the iteration cap; the degenerate-edge guard; a sphere's metric from
// the whole pipeline. Then the two solvers' fixed points agree, and Picard needs a small
// fraction of Jacobi's iterations.
#include <omp.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>

#include "core/error.hpp"
#include "core/log.hpp"
#include "hexmesh/build_edges.hpp"
#include "hexmesh/interior.hpp"
#include "hexmesh/lattice.hpp"
#include "hexmesh/mesh_stats.hpp"
#include "hexmesh/overlay_grid.hpp"
#include "hexmesh/quality.hpp"
#include "hexmesh/relocate.hpp"
#include "pipeline/driver.hpp"
#include "shapes/shapes.hpp"
#include "unit_box.hpp"

using namespace octometric;
using namespace octometric::hexmesh;
using metric::Metric;

using octometric::testing::unit_box;

namespace {

// A field on the uniform octree of `level` over a padded unit cube, each leaf's metric
// `at(centre)`.
metric::MetricField field_of(int level, const std::function<Metric(const Vec3&)>& at) {
  const auto frame = octree::Frame::around(unit_box(), 0.05);
  std::vector<octree::Octant> leaves;
  std::vector<Metric> metrics;
  const std::uint64_t n = std::uint64_t(1) << (3 * level);
  for (std::uint64_t k = 0; k < n; ++k) {
    leaves.push_back(octree::from_morton_key(k << (3 * (octree::kMaxLevel - level)), level));
    metrics.push_back(at(frame.cell_centre(leaves.back())));
  }
  return metric::MetricField(frame, octree::LinearOctree(std::move(leaves)), std::move(metrics),
                             10.0);
}

// Sizes h_x(x) = c (1 + 6 |x − 1/2|) along x (4 times finer at the plane than at the
// faces), 1/n along y and z, with c = ln 4 / (3n) so that ∫₀¹ dx / h_x = n: an n-cell
// grid can have every edge of metric length 1.
double size_x(double x, Index n) {
  return std::log(4.0) / (3.0 * n) * (1 + 6 * std::abs(x - 0.5));
}
metric::MetricField graded_field(Index n) {
  return field_of(5, [n](const Vec3& c) {
    const double hx = size_x(std::clamp(c.x(), 0.0, 1.0), n);
    return Metric::from_sizes(Mat3::Identity(), hx, 1.0 / n, 1.0 / n);
  });
}

// Every box vertex still exactly on each of its faces.
bool on_their_faces(const HexMesh& m) {
  for (Index v = 0; v < m.vertices(); ++v)
    for (int a = 0; a < 3; ++a) {
      if ((m.on_box[size_t(v)] & (1u << (2 * a))) && m.V(v, a) != m.box.min[a]) return false;
      if ((m.on_box[size_t(v)] & (1u << (2 * a + 1))) && m.V(v, a) != m.box.max[a]) return false;
    }
  return true;
}

}  // namespace

TEST_CASE("hexmesh: relocate — a uniform metric leaves a uniform grid in place") {
  const Solver solver = GENERATE(Solver::picard, Solver::jacobi);
  INFO("solver " << to_string(solver));
  const Index n = 8;
  const Mat3 R = Eigen::AngleAxisd(0.6, Vec3(1, -2, 0.5).normalized()).toRotationMatrix();
  const Metric isotropic = Metric::identity_scaled(1.0 / n);
  const Metric anisotropic = Metric::from_sizes(R, 0.5 / n, 1.0 / n, 3.0 / n);
  for (const Metric& M : {isotropic, anisotropic})
    for (auto how : {metric::Interpolation::cell, metric::Interpolation::log_euclidean}) {
      const auto field = field_of(2, [&](const Vec3&) { return M; });
      HexMesh m = overlay_grid(unit_box(), n);
      const Points before = m.V;
      Options o;
      o.solver = solver;
      o.interpolation = how;
      const RelocationReport r = relocate(m, field, o);
      const double moved = (m.V - before).cwiseAbs().maxCoeff();
      INFO(to_string(how) << ": largest move " << moved << ", first relative move "
                          << r.history.front());
      CHECK(moved <= 1e-12);
      CHECK(r.converged);
      CHECK(r.iterations == 1);
      CHECK(r.history.front() <= 1e-12);
      CHECK(r.metric_queries == m.vertices());
      CHECK(r.degenerate_edges == 0);
      CHECK(r.frozen_updates == 0);
    }
}

TEST_CASE("hexmesh: relocate — a fine plane pulls vertices and equidistributes lengths") {
  const Solver solver = GENERATE(Solver::picard, Solver::jacobi);
  INFO("solver " << to_string(solver));
  const Index n = 10;
  const auto field = graded_field(n);
  HexMesh m = overlay_grid(unit_box(), n);
  const Points before = m.V;
  const MeshStats s0 = mesh_stats(m, {}, &field);
  Options o;
  o.solver = solver;
  o.max_iterations = 3000;
  const RelocationReport r = relocate(m, field, o);
  const MeshStats s1 = mesh_stats(m, {}, &field);
  WARN("graded plane, " << n << "^3: " << r.iterations << " iterations, converged " << r.converged
                        << ", last move " << r.max_relative_move
                        << "; in [1/sqrt2, sqrt2]: " << s0.fraction_in_range << " -> "
                        << s1.fraction_in_range << ", metric length " << s0.min_metric_length
                        << ".." << s0.max_metric_length << " -> " << s1.min_metric_length << ".."
                        << s1.max_metric_length << ", min SJ " << s1.min_scaled_jacobian << ", "
                        << r.seconds << " s");
  CHECK(r.converged);
  CHECK(r.iterations < o.max_iterations);
  CHECK(r.max_relative_move <= o.tolerance);
  CHECK(on_their_faces(m));
  CHECK(s1.inverted == 0);
  CHECK(s0.fraction_in_range <= 0.8);  // 60% of the x edges out of range
  CHECK(s1.fraction_in_range > 0.99);
  CHECK(s1.fraction_in_range > s0.fraction_in_range);
  CHECK(s1.max_metric_length < s0.max_metric_length);
  CHECK(s1.min_metric_length > s0.min_metric_length);
  // Vertices gathered at the plane: the two planes of vertices next to x = 1/2 closer.
  const Index mid = (n / 2) + (n + 1) * ((n / 2) + (n + 1) * (n / 2));  // (5, 5, 5)
  CHECK(m.V(mid, 0) == Approx(0.5).margin(1e-3));
  CHECK(m.V(mid + 1, 0) - m.V(mid, 0) < 0.8 / n);
  CHECK(m.V(mid + 1, 0) - m.V(mid, 0) > 0.3 / n);
  // The metric does not vary along y and z: the vertices keep those coordinates.
  CHECK((m.V.col(1) - before.col(1)).cwiseAbs().maxCoeff() <= 1e-3 / n);
  CHECK((m.V.col(2) - before.col(2)).cwiseAbs().maxCoeff() <= 1e-3 / n);
  // Equidistributed: every edge's length in the field within 5% of 1; along one grid line
  // the trapezoidal lengths of the exact h_x within 10% (the two edges at the kink of
  // h_x at x = 1/2 see the coarser interpolated field, 7% off the exact one).
  CHECK(s1.min_metric_length > 0.95);
  CHECK(s1.max_metric_length < 1.05);
  for (Index i = 0; i < n; ++i) {
    const double a = m.V(mid - 5 + i, 0), b = m.V(mid - 5 + i + 1, 0);
    const double l = 0.5 * (b - a) * (1 / size_x(a, n) + 1 / size_x(b, n));
    INFO("x edge " << i << ": [" << a << ", " << b << "], length " << l);
    CHECK(l == Approx(1).margin(0.1));
  }
}

TEST_CASE("hexmesh: relocate — 1 and 2 threads give bit-identical positions") {
  const Solver solver = GENERATE(Solver::picard, Solver::jacobi);
  INFO("solver " << to_string(solver));
  const Index n = 9;
  const auto field = field_of(4, [](const Vec3& c) {
    const double h = 0.04 + 0.15 * (c - Vec3(0.3, 0.6, 0.4)).norm();
    const Mat3 R = Eigen::AngleAxisd(c.x(), Vec3::UnitZ()).toRotationMatrix();
    return Metric::from_sizes(R, h, 1.5 * h, 0.8 * h);
  });
  const int threads = omp_get_max_threads();
  HexMesh one = overlay_grid(unit_box(), n), two = one;
  Options o;
  o.solver = solver;
  o.max_iterations = 40;
  o.length_intervals = 2;
  omp_set_num_threads(1);
  const RelocationReport r1 = relocate(one, field, o);
  omp_set_num_threads(2);
  const RelocationReport r2 = relocate(two, field, o);
  omp_set_num_threads(threads);
  CHECK(r1.iterations == r2.iterations);
  CHECK(r1.history == r2.history);
  CHECK(one.V == two.V);
  CHECK((one.V - overlay_grid(unit_box(), n).V).cwiseAbs().maxCoeff() > 1e-3);  // it did move
  CHECK(on_their_faces(one));
  CHECK(r1.metric_queries ==
        std::int64_t(r1.iterations) * (one.vertices() + build_edges(one).rows()));
}

TEST_CASE("hexmesh: relocate — the cap is respected, 0 iterations changes nothing") {
  const Solver solver = GENERATE(Solver::picard, Solver::jacobi);
  INFO("solver " << to_string(solver));
  const auto field = graded_field(10);
  HexMesh m = overlay_grid(unit_box(), 10);
  const Points before = m.V;
  Options o;
  o.solver = solver;
  o.max_iterations = 0;
  RelocationReport r = relocate(m, field, o);
  CHECK(r.iterations == 0);
  CHECK(m.V == before);
  o.max_iterations = 3;
  r = relocate(m, field, o);
  CHECK(r.iterations == 3);
  CHECK_FALSE(r.converged);
  CHECK(r.history.size() == 3);
  CHECK(r.vertex_updates == 3 * m.vertices());
  CHECK(r.history.back() > o.tolerance);
  CHECK(r.history.back() < r.history.front());  // the moves shrink
}

TEST_CASE("hexmesh: relocate — zero-length edges pull nothing, no NaN") {
  const Solver solver = GENERATE(Solver::picard, Solver::jacobi);
  INFO("solver " << to_string(solver));
  const auto field = graded_field(4);
  HexMesh m = overlay_grid(unit_box(), 4);
  const Index v = 1 + 5 * (1 + 5 * 1), w = v + 1;  // interior (1,1,1) onto (2,1,1)
  m.V.row(v) = m.V.row(w);
  Options o;
  o.solver = solver;
  o.max_iterations = 1;
  const RelocationReport r = relocate(m, field, o);
  CHECK(r.degenerate_edges == 1);
  CHECK(r.frozen_updates == 0);
  CHECK(m.V.allFinite());
  CHECK(on_their_faces(m));
}

TEST_CASE("hexmesh: relocate — a sphere's pipeline metric draws hexes into the solid") {
  const Solver solver = GENERATE(Solver::picard, Solver::jacobi);
  INFO("solver " << to_string(solver));
  set_log_quiet(true);
  const auto sphere = shapes::icosphere(1.0, 4);
  // Sizes about 0.15 inside (θ r on the surface, 2r / 13 across): a 12³ grid over the
  // padded box (spacing 0.2) is too coarse inside, far too fine outside (h_inf).
  pipeline::PipelineOptions po;
  po.metric.curvature_angle = 0.15;
  po.metric.cells_across = 13;
  Summary summary;
  const auto run = pipeline::run_pipeline(sphere, "test", pipeline::Stage::metric, po, summary);
  const auto& met = *run.metric;
  const Index n = 12;
  HexMesh m = overlay_grid(padded_box(bounding_box(sphere.V), n, 1), n);
  const spatial::TriangleBVH bvh(sphere);
  const auto in0 = interior_hexes(m, bvh);
  const MeshStats s0 = mesh_stats(m, in0.inside, &met.field);
  Options o;
  o.solver = solver;
  o.max_iterations = 300;
  const RelocationReport r = relocate(m, met.field, o);
  const auto in1 = interior_hexes(m, bvh);
  const MeshStats s1 = mesh_stats(m, in1.inside, &met.field);
  WARN("sphere " << n << "^3: inside " << in0.count << " -> " << in1.count << ", in range "
                 << s0.fraction_in_range << " -> " << s1.fraction_in_range << ", mean length "
                 << s0.mean_metric_length << " -> " << s1.mean_metric_length << ", min SJ "
                 << s1.min_scaled_jacobian << ", mean SJ " << s1.mean_scaled_jacobian << "; "
                 << r.iterations << " iterations, converged " << r.converged << ", " << r.seconds
                 << " s");
  CHECK(in1.count > in0.count);
  CHECK(s1.fraction_in_range > s0.fraction_in_range);
  CHECK(std::abs(s1.mean_metric_length - 1) < std::abs(s0.mean_metric_length - 1));
  CHECK(s1.inverted == 0);
  CHECK(s1.min_scaled_jacobian > 0.2);
  CHECK(on_their_faces(m));
}

// Both solvers run far below hex.tolerance on `field` from the same grid: the largest
// distance between their results, relative to the grid spacing 1/n, and the reports.
struct TwoSolvers {
  double largest_gap = 0;
  RelocationReport picard, jacobi;
  HexMesh mesh;  ///< Picard's result
};
TwoSolvers both_solvers(const metric::MetricField& field, Index n) {
  TwoSolvers t;
  HexMesh p = overlay_grid(unit_box(), n), j = p;
  Options o;
  o.tolerance = 1e-7;
  o.max_iterations = 200000;
  o.solver = Solver::picard;
  t.picard = relocate(p, field, o);
  o.solver = Solver::jacobi;
  t.jacobi = relocate(j, field, o);
  t.largest_gap = (p.V - j.V).rowwise().norm().maxCoeff() * double(n);
  t.mesh = std::move(p);
  return t;
}

TEST_CASE(
    "hexmesh: relocate — Picard reaches Jacobi's fixed point in a fraction of the iterations") {
  const Index n = 10;
  SECTION("the graded plane") {
    const TwoSolvers t = both_solvers(graded_field(n), n);
    WARN("graded plane: picard " << t.picard.iterations << " solves (" << t.picard.linear_iterations
                                 << " CG), jacobi " << t.jacobi.iterations
                                 << " sweeps; largest gap " << t.largest_gap << " of a cell");
    CHECK(t.picard.converged);
    CHECK(t.jacobi.converged);
    CHECK(t.largest_gap < 1e-3);
    CHECK(t.picard.iterations * 20 < t.jacobi.iterations);
  }
  SECTION("a rotating anisotropic metric, finest near a point") {
    const auto field = field_of(4, [](const Vec3& c) {
      const double h = 0.05 + 0.12 * (c - Vec3(0.3, 0.6, 0.4)).norm();
      const Mat3 R = Eigen::AngleAxisd(c.x(), Vec3::UnitZ()).toRotationMatrix();
      return Metric::from_sizes(R, h, 1.5 * h, 0.8 * h);
    });
    const TwoSolvers t = both_solvers(field, n);
    WARN("rotating metric: picard "
         << t.picard.iterations << " solves (" << t.picard.linear_iterations << " CG), jacobi "
         << t.jacobi.iterations << " sweeps; largest gap " << t.largest_gap << " of a cell");
    CHECK(t.picard.converged);
    CHECK(t.jacobi.converged);
    CHECK(t.largest_gap < 1e-3);
    CHECK(t.picard.iterations * 5 < t.jacobi.iterations);
    CHECK(on_their_faces(t.mesh));
    CHECK(mesh_stats(t.mesh, {}, &field).inverted == 0);
  }
}

TEST_CASE("overlay_grid: the axes re-sized from a relocated grid's edge lengths") {
  // A grid of 4 x 5 x 6 cells over the unit cube, sizes 0.1, 0.2, 0.5 along x, y, z:
  // every edge along x has metric length 0.25 / 0.1, along y 0.2 / 0.2, along z
  // (1/6) / 0.5, and each axis holds its own count of the lattice's edges.
  const HexMesh grid = overlay_grid(unit_box(), 4, 5, 6);
  const Metric m = Metric::from_sizes(Mat3::Identity(), 0.1, 0.2, 0.5);
  const auto field = field_of(4, [&](const Vec3&) { return m; });
  const std::vector<std::uint8_t> all(size_t(grid.hexes()), 1);
  const auto lengths = lattice_axis_lengths(grid, {4, 5, 6}, all, field);
  CHECK(lengths[0].size() == 4 * 6 * 7);
  CHECK(lengths[1].size() == 5 * 5 * 7);
  CHECK(lengths[2].size() == 6 * 5 * 6);
  const double expected[3] = {2.5, 1.0, 1.0 / 3};
  for (int a = 0; a < 3; ++a)
    for (const double l : lengths[size_t(a)])
      CHECK(std::abs(l - expected[a]) <= 1e-9 * expected[a]);
  // The solid's span (cells − 2 × margin) × q95 / √2, q95 the 0.95 quantile of the lengths.
  CHECK(resized_axes({22, 22, 22}, {lengths[0], lengths[1], lengths[2]}, 1, kMaxGrid) ==
        std::array<Index, 3>{Index(std::lround(20 * 2.5 / std::sqrt(2.0))) + 2,
                             Index(std::lround(20 / std::sqrt(2.0))) + 2,
                             Index(std::lround(20 / 3.0 / std::sqrt(2.0))) + 2});
  // 96 edges of length √2 and 4 of 10 (4 % long): unchanged; an axis without edges too.
  std::vector<double> mostly(96, std::sqrt(2.0));
  mostly.insert(mostly.end(), 4, 10.0);
  CHECK(resized_axes({12, 30, 7}, {mostly, {}, mostly}, 1, kMaxGrid) ==
        std::array<Index, 3>{12, 30, 7});
  // Clamped to [2 × margin + 2, max_cells].
  const std::vector<double> tiny(10, 0.01), huge(10, 100.0);
  CHECK(resized_axes({12, 12, 12}, {tiny, huge, {}}, 1, 50) == std::array<Index, 3>{4, 50, 12});
  // Not the lattice of these cells: refused.
  CHECK_THROWS_AS(lattice_axis_lengths(grid, {5, 5, 5}, all, field), InternalError);
}

TEST_CASE("overlay_grid: cells per axis from the field's line metric lengths") {
  // Sizes 1/10, 1/20, 1/40 along x, y, z over the unit cube: every line has metric length
  // 10, 20, 40 along its axis, so any quantile gives those counts plus the margin.
  const Metric m = Metric::from_sizes(Mat3::Identity(), 0.1, 0.05, 0.025);
  const auto field = field_of(4, [&](const Vec3&) { return m; });
  for (const double q : {0.5, 0.9, 1.0}) {
    const auto n = grid_cells_from_field(field, unit_box(), q, 1.0, kMaxGrid);
    CHECK(n == std::array<Index, 3>{12, 22, 42});
  }
  // Sizes 1/4 in the half x < 1/2 and 1/40 in the other: lines along y and z have length
  // 4 or 40 (half of them each), lines along x 2 + 20 = 22.
  const auto split = field_of(
      4, [&](const Vec3& c) { return Metric::identity_scaled(c.x() < 0.5 ? 0.25 : 0.025); });
  CHECK(grid_cells_from_field(split, unit_box(), 0.25, 0, kMaxGrid) ==
        std::array<Index, 3>{22, 4, 4});
  CHECK(grid_cells_from_field(split, unit_box(), 0.9, 0, kMaxGrid) ==
        std::array<Index, 3>{22, 40, 40});
  // The cap, and a bad quantile.
  CHECK(grid_cells_from_field(split, unit_box(), 0.9, 0, 30) == std::array<Index, 3>{22, 30, 30});
  CHECK_THROWS_AS(grid_cells_from_field(split, unit_box(), 1.5, 0, 30), BadOption);
}

TEST_CASE(
    "hexmesh: relocate — where Eq. 5's equilibrium folds, Picard evens the springs and "
    "converges") {
  // A spherical shell (radius 0.3, 0.04 thick) of sizes 0.002 across and 0.05 along, in a
  // background of 0.5: a 10³ grid drawn onto it folds unless its steps are cut.
  const auto field = field_of(5, [](const Vec3& c) {
    const Vec3 r = c - Vec3(0.45, 0.5, 0.55);
    if (std::abs(r.norm() - 0.3) > 0.02) return Metric::from_sizes(Mat3::Identity(), 0.5, 0.5, 0.5);
    Mat3 R;
    R.col(0) = r.normalized();
    R.col(1) = R.col(0).unitOrthogonal();
    R.col(2) = R.col(0).cross(Vec3(R.col(1)));
    return Metric::from_sizes(R, 0.002, 0.05, 0.05);
  });
  HexMesh mesh = overlay_grid(unit_box(), 10);
  Options o;
  o.max_iterations = 500;
  const RelocationReport r = relocate(mesh, field, o);
  WARN("shell: " << r.iterations << " solves, " << r.step_halvings << " halvings, "
                 << r.blended_vertices << " of " << mesh.vertices() << " vertices evened");
  CHECK(r.converged);
  CHECK(r.step_halvings > 0);
  CHECK(r.blended_vertices > 0);
  CHECK(r.blended_vertices < mesh.vertices() / 2);
  CHECK(mesh_stats(mesh, {}, &field).inverted == 0);
  CHECK(on_their_faces(mesh));
}

TEST_CASE(
    "hexmesh: relocate — Picard's nested start reaches the grid's own fixed point in fewer "
    "solves on it") {
  // 16³ and 20³ grids: one coarser lattice (8³, 10³) solved first, then the grid.
  const Index n = GENERATE(16, 20);
  const auto plane = graded_field(n);
  const auto rotating = field_of(4, [](const Vec3& c) {
    const double h = 0.03 + 0.08 * (c - Vec3(0.3, 0.6, 0.4)).norm();
    const Mat3 R = Eigen::AngleAxisd(c.x(), Vec3::UnitZ()).toRotationMatrix();
    return Metric::from_sizes(R, h, 1.5 * h, 0.8 * h);
  });
  for (const auto* field : {&plane, &rotating}) {
    HexMesh nested = overlay_grid(unit_box(), n), single = nested;
    Options o;
    o.tolerance = 1e-7;
    o.max_iterations = 2000;
    const RelocationReport rn = relocate(nested, *field, o);
    o.levels = 1;
    const RelocationReport rs = relocate(single, *field, o);
    const double gap = (nested.V - single.V).rowwise().norm().maxCoeff() * double(n);
    INFO(n << "^3, " << (field == &plane ? "graded plane" : "rotating metric") << ": nested "
           << rn.iterations << " solves on the grid after " << rn.levels.front().solves
           << " on the coarse one, single " << rs.iterations << "; gap " << gap << " of a cell");
    REQUIRE(rn.levels.size() == 2);
    CHECK(rn.levels[0].cells == Cells{n / 2, n / 2, n / 2});
    CHECK(rn.levels[1].cells == Cells{n, n, n});
    CHECK(rn.levels[1].solves == rn.iterations);
    CHECK(rn.levels[0].solves > 0);
    CHECK(rs.levels.empty());
    CHECK(rn.converged);
    CHECK(rs.converged);
    CHECK(gap < 1e-3);
    CHECK(rn.iterations < rs.iterations);
    CHECK(on_their_faces(nested));
    CHECK(mesh_stats(nested, {}, field).inverted == 0);
  }
}

TEST_CASE("hexmesh: relocate — without the fold guard Picard iterates Eq. 5 itself") {
  // The tilted thin slab below (sizes 0.001 across): the guard cuts steps there and evens
  // the springs, so its end point is not Eq. 5's equilibrium. Without the guard no step
  // is cut and no spring evened, and the positions come nearer Eq. 5's equilibrium (they
  // do not settle on it in 300 solves: vertices rock across the slab's jumps of 500x).
  const auto slab = field_of(5, [](const Vec3& c) {
    const Vec3 n = Vec3(1, 0.7, 0.4).normalized();
    if (std::abs((c - Vec3(0.5, 0.5, 0.5)).dot(n)) > 0.03)
      return Metric::from_sizes(Mat3::Identity(), 0.5, 0.5, 0.5);
    Mat3 R;
    R.col(0) = n;
    R.col(1) = n.unitOrthogonal();
    R.col(2) = n.cross(Vec3(R.col(1)));
    return Metric::from_sizes(R, 0.001, 0.2, 0.2);
  });
  Options o;
  o.max_iterations = 300;
  o.quality_floor = 0;
  HexMesh guarded = overlay_grid(unit_box(), 10), whole = guarded;
  const RelocationReport g = relocate(guarded, slab, o);
  o.fold_guard = false;
  const RelocationReport w = relocate(whole, slab, o);
  INFO("guarded: " << g.iterations << " solves, " << g.blended_vertices
                   << " evened, Eq. 5 residual " << g.equilibrium_residual
                   << "; whole steps: " << w.iterations << " solves, residual "
                   << w.equilibrium_residual << ", last step " << w.max_relative_move);
  CHECK(g.converged);
  CHECK(g.step_halvings > 0);
  CHECK(g.blended_vertices > 0);
  CHECK(w.step_halvings == 0);
  CHECK(w.held_vertices == 0);
  CHECK(w.blended_vertices == 0);
  CHECK(w.equilibrium_residual < 0.75 * g.equilibrium_residual);
  CHECK(on_their_faces(whole));
  // Where the guard cuts nothing (the graded plane) both give the same positions, bit for bit.
  const Index n = 10;
  const auto plane = graded_field(n);
  HexMesh a = overlay_grid(unit_box(), n), b = a;
  Options p;
  p.tolerance = 1e-7;
  p.max_iterations = 2000;
  const RelocationReport ra = relocate(a, plane, p);
  p.fold_guard = false;
  const RelocationReport rb = relocate(b, plane, p);
  CHECK(ra.step_halvings == 0);
  CHECK(ra.converged);
  CHECK(rb.converged);
  CHECK(ra.iterations == rb.iterations);
  CHECK(a.V == b.V);
}

TEST_CASE("hexmesh: relocate — Picard keeps every hex above hex.quality-floor") {
  // A thin slab tilted against the grid, sizes 0.001 across and 0.2 along in a background
  // of 0.5: without a floor the equilibrium shears hexes to a scaled Jacobian below 0.3.
  const auto field = field_of(5, [](const Vec3& c) {
    const Vec3 n = Vec3(1, 0.7, 0.4).normalized();
    const Vec3 r = c - Vec3(0.5, 0.5, 0.5);
    if (std::abs(r.dot(n)) > 0.03) return Metric::from_sizes(Mat3::Identity(), 0.5, 0.5, 0.5);
    Mat3 R;
    R.col(0) = n;
    R.col(1) = n.unitOrthogonal();
    R.col(2) = n.cross(Vec3(R.col(1)));
    return Metric::from_sizes(R, 0.001, 0.2, 0.2);
  });
  for (const double floor : {0.0, 0.3, 0.6}) {
    HexMesh mesh = overlay_grid(unit_box(), 10);
    Options o;
    o.max_iterations = 500;
    o.quality_floor = floor;
    const RelocationReport r = relocate(mesh, field, o);
    const auto q = min_scaled_jacobians(mesh);
    const double worst = *std::min_element(q.begin(), q.end());
    INFO("floor " << floor << ": " << r.iterations << " solves, worst scaled Jacobian " << worst);
    CHECK(r.converged);
    CHECK(r.step_halvings > 0);
    CHECK(worst > 0);
    CHECK(worst >= floor);
    if (floor == 0) CHECK(worst < 0.3);  // so the floors above are what keeps the hexes
  }
  Options bad;
  bad.quality_floor = 1;
  CHECK_THROWS_AS(bad.validate(), BadOption);
  bad.quality_floor = -0.1;
  CHECK_THROWS_AS(bad.validate(), BadOption);
}
