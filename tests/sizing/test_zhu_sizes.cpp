// Zhu's size functions (sizing/zhu_sizes.hpp) on shapes with analytic answers: Figure 1's
// plate with a hole (fixed size), a slab and two plates (face–face proximity, inside and
// outside), a strip face (edge–edge proximity), a sphere (curvature); and their
// independence of triangle order and thread count.
#include <omp.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <numeric>
#include <random>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/stopwatch.hpp"
#include "pipeline/driver.hpp"
#include "shapes/shapes.hpp"
#include "sizing/lattice.hpp"
#include "sizing/zhu_sizes.hpp"
#include "temp_dir.hpp"

using namespace octometric;
using namespace octometric::sizing;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Run {
  pipeline::SurfaceStage surface;
  pipeline::OctreeStage octree;
  std::unique_ptr<spatial::TriangleBVH> bvh;
  Summary summary;
  ZhuInputs inputs(double h_max) const {
    return {surface.split.mesh, surface.surface.patches.tri2patch, surface.curvature, h_max,
            bvh.get()};
  }
};

std::unique_ptr<Run> run_stages(const surface::TriangleMesh& mesh,
                                const pipeline::PipelineOptions& options, bool with_octree) {
  set_log_quiet(true);
  auto r = std::make_unique<Run>();
  auto run = pipeline::run_pipeline(
      mesh, "test", with_octree ? pipeline::Stage::octree : pipeline::Stage::surface, options,
      r->summary);
  r->surface = std::move(*run.surface);
  if (with_octree) r->octree = std::move(*run.octree);
  r->bvh = std::make_unique<spatial::TriangleBVH>(r->surface.surface.mesh);  // over the moved mesh
  return r;
}

// A lattice of free points, all solid: the size functions evaluated where a test wants.
Lattice points_lattice(const std::vector<Vec3>& points) {
  Lattice l;
  l.point = points;
  l.cell.assign(points.size(), 0.0);
  l.solid.assign(points.size(), 1);
  return l;
}

double relative(double value, double expected) {
  return std::abs(value / expected - 1);
}

}  // namespace

TEST_CASE("zhu fixed: Figure 1 — size 0.05 on the hole, g = 1.2, limit 1") {
  const double r = 0.5, t = 1;
  pipeline::PipelineOptions options;
  const auto run = run_stages(shapes::plate_with_hole(10, t, r, 64, 16, 2), options, true);
  // The hole's patch: the triangles on the hole's wall.
  const auto& mesh = run->surface.split.mesh;
  const auto& tri2patch = run->surface.surface.patches.tri2patch;
  Index hole = -1;
  for (Index f = 0; f < mesh.num_triangles(); ++f) {
    const Vec3 c = (mesh.corner(f, 0) + mesh.corner(f, 1) + mesh.corner(f, 2)) / 3;
    if (std::hypot(c.x(), c.y()) < r + 1e-6) {
      if (hole >= 0) REQUIRE(tri2patch[size_t(f)] == hole);
      hole = tri2patch[size_t(f)];
    }
  }
  REQUIRE(hole >= 0);
  const auto inputs = run->inputs(run->octree.octree.h_max);
  ZhuOptions o;
  o.fixed = {"patch:" + std::to_string(hole) + ":0.05"};
  o.fixed_growth = 1.2;
  o.fixed_limit = 1.0;
  REQUIRE_NOTHROW(o.validate());

  // Along the +x ray from the hole (through a vertex of its polygon, so the distance to
  // the faceted hole is d exactly): s(d) = min(1, 0.05 + 0.2 d); the §4.2 loop instead
  // gives 0.05 up to d = 0.05, then slope 1/6.
  std::vector<Vec3> ray;
  for (int k = 0; k <= 90; ++k) ray.emplace_back(r + 0.05 * k, 0, t / 2);
  for (const auto law : {GrowthLaw::linear, GrowthLaw::zhu_loop}) {
    INFO(to_string(law));
    o.growth_law = law;
    const auto field = fixed_size_field(points_lattice(ray), inputs, o);
    double worst = 0;
    for (size_t k = 0; k < ray.size(); ++k) {
      const double d = ray[k].x() - r;
      const double grown =
          law == GrowthLaw::linear ? 0.05 + 0.2 * d : (d <= 0.05 ? 0.05 : 0.05 + (d - 0.05) / 6);
      worst = std::max(worst, relative(field[k], std::min(1.0, grown)));
    }
    CHECK(worst < 1e-9);
  }

  // On the octree's leaves (Zhu's background grid): the analytic distance to the
  // cylinder's wall, to 1% (the faceting moves the wall by r (1 − cos(π/64)) ≈ 6e-4).
  const Lattice lattice = make_lattice(run->octree.octree);
  for (const auto law : {GrowthLaw::zhu_loop, GrowthLaw::linear}) {
    INFO(to_string(law));
    o.growth_law = law;
    ZhuSourceReport report;
    const auto field = fixed_size_field(lattice, inputs, o, &report);
    double worst = 0;
    Index graded = 0, exterior_inf = 0, exterior = 0;
    for (size_t i = 0; i < lattice.point.size(); ++i) {
      if (!lattice.solid[i]) {
        ++exterior;
        exterior_inf += std::isinf(field[i]);
        continue;
      }
      const Vec3& c = lattice.point[i];
      const double dz = std::max({0.0, c.z() - t, -c.z()});
      const double d = std::hypot(std::hypot(c.x(), c.y()) - r, dz);
      const double grown =
          law == GrowthLaw::linear ? 0.05 + 0.2 * d : (d <= 0.05 ? 0.05 : 0.05 + (d - 0.05) / 6);
      const double expected = std::min(1.0, grown);
      graded += expected < 1;
      worst = std::max(worst, relative(field[i], expected));
    }
    WARN("Figure 1 on " << report.points << " solid leaves (" << graded << " graded, "
                        << report.entities << " source triangles): worst relative error " << worst
                        << ", radiate " << report.radiate_s << " s");
    CHECK(graded > 200);
    CHECK(worst < 0.01);
    CHECK(exterior > 0);
    CHECK(exterior_inf == exterior);
    CHECK(report.limit == 1.0);
    CHECK(report.min_size == 0.05);
  }
}

TEST_CASE("zhu fixed: boxes and point files, a patch that does not exist") {
  pipeline::PipelineOptions options;
  const auto run = run_stages(shapes::box(Vec3(0, 0, 0), Vec3(4, 4, 4), 2), options, false);
  const auto inputs = run->inputs(2.0);
  testing::TempDir dir("zhu_fixed");
  const auto file = (dir.path() / "points.txt").string();
  std::ofstream(file) << "3 3 3\n";
  ZhuOptions o;
  o.growth_law = GrowthLaw::linear;  // the expected values below are s + (g − 1) d
  o.fixed = {"box:0,0,0,1,1,1:0.1", "points:" + file + ":0.2"};
  const std::vector<Vec3> p = {Vec3(0.5, 0.5, 0.5), Vec3(2, 0.5, 0.5), Vec3(3, 3, 3.5),
                               Vec3(2, 2, 2)};
  const auto field = fixed_size_field(points_lattice(p), inputs, o);  // limit: h_max = 2
  CHECK(field[0] == 0.1);                                             // inside the box
  CHECK(field[1] == Approx(0.1 + 0.2 * 1));
  CHECK(field[2] == Approx(0.2 + 0.2 * 0.5));
  CHECK(field[3] == Approx(std::min(0.1 + 0.2 * std::sqrt(3.0), 0.2 + 0.2 * std::sqrt(3.0))));
  ZhuOptions none;
  CHECK(std::isinf(fixed_size_field(points_lattice(p), inputs, none)[0]));
  ZhuOptions missing;
  missing.fixed = {"patch:6:0.1"};  // a box has patches 0..5
  CHECK_THROWS_AS(fixed_size_field(points_lattice(p), inputs, missing), BadOption);
  CHECK_THROWS_WITH(fixed_size_field(points_lattice(p), inputs, missing),
                    Catch::Matchers::Contains("sizing.fixed"));
  missing.fixed = {"points:" + (dir.path() / "none.txt").string() + ":0.1"};
  CHECK_THROWS_AS(fixed_size_field(points_lattice(p), inputs, missing), BadInput);
}

TEST_CASE("zhu proximity: slab of thickness g — g/N at its faces, grown between them") {
  const double g = 1, cells = 3;
  pipeline::PipelineOptions options;
  options.octree.h_min = g / 8;
  const auto run = run_stages(shapes::box(Vec3(0, 0, 0), Vec3(20, 20, g), 20), options, true);
  const auto inputs = run->inputs(run->octree.octree.h_max);
  ZhuOptions o;
  o.growth_law = GrowthLaw::linear;  // the expected values below are s + (g − 1) d
  o.proximity = true;
  o.proximity_cells = cells;
  auto expected = [&](const Vec3& c) {
    const double d = c.z() < 0 ? -c.z() : c.z() > g ? c.z() - g : std::min(c.z(), g - c.z());
    return std::min(inputs.h_max, g / cells + 0.2 * d);
  };
  // Points through the slab's middle.
  std::vector<Vec3> p;
  for (int i = 0; i <= 10; ++i)
    for (int k = 0; k <= 20; ++k) p.emplace_back(5 + i, 5 + 0.7 * i, g * k / 20);
  const auto field = proximity_size_field(points_lattice(p), inputs, o);
  double worst = 0;
  for (size_t i = 0; i < p.size(); ++i) worst = std::max(worst, relative(field[i], expected(p[i])));
  CHECK(worst < 1e-9);
  // The octree's solid leaves away from the rim.
  const Lattice lattice = make_lattice(run->octree.octree);
  ZhuSourceReport report;
  const auto leaves = proximity_size_field(lattice, inputs, o, &report);
  double worst_leaf = 0;
  Index checked = 0;
  for (size_t i = 0; i < lattice.point.size(); ++i) {
    const Vec3& c = lattice.point[i];
    if (!lattice.solid[i] || c.x() < 3 || c.x() > 17 || c.y() < 3 || c.y() > 17) continue;
    worst_leaf = std::max(worst_leaf, relative(leaves[i], expected(c)));
    ++checked;
  }
  WARN("slab: " << checked << " leaves, worst " << worst_leaf << "; " << report.rays << " rays, "
                << report.hits << " facets with a gap, " << report.edge_sources << " edge sources");
  CHECK(checked > 1000);
  CHECK(worst_leaf < 1e-9);
  CHECK(report.min_size == Approx(g / cells));
}

TEST_CASE("zhu proximity: two plates a gap g apart — g/N between them with side = outside") {
  const double g = 0.5, cells = 2;
  pipeline::PipelineOptions options;
  const auto mesh = shapes::concatenate(shapes::box(Vec3(0, 0, 0), Vec3(10, 10, 1), 10),
                                        shapes::box(Vec3(0, 0, 1 + g), Vec3(10, 10, 2 + g), 10));
  const auto run = run_stages(mesh, options, false);
  const auto inputs = run->inputs(10.0);
  ZhuOptions o;
  o.growth_law = GrowthLaw::linear;  // the expected values below are s + (g − 1) d
  o.proximity = true;
  o.proximity_cells = cells;
  std::vector<Vec3> gap, plate;
  for (int i = 0; i <= 8; ++i)
    for (int k = 0; k <= 10; ++k) {
      gap.emplace_back(3 + 0.5 * i, 7 - 0.5 * i, 1 + g * k / 10);
      plate.emplace_back(3 + 0.5 * i, 3 + 0.5 * i, 1.0 * k / 10);
    }
  auto fields = [&](ProximitySide side) {
    o.proximity_side = side;
    return std::pair{proximity_size_field(points_lattice(gap), inputs, o),
                     proximity_size_field(points_lattice(plate), inputs, o)};
  };
  const auto [out_gap, out_plate] = fields(ProximitySide::outside);
  const auto [in_gap, in_plate] = fields(ProximitySide::inside);
  const auto [both_gap, both_plate] = fields(ProximitySide::both);
  double worst = 0;
  for (size_t i = 0; i < gap.size(); ++i) {
    const double d = std::min(gap[i].z() - 1, 1 + g - gap[i].z());
    worst = std::max(worst, relative(out_gap[i], g / cells + 0.2 * d));
    // Through the solid each plate is 1 thick: 1/N at its faces.
    worst = std::max(worst, relative(in_gap[i], 1 / cells + 0.2 * d));
    worst = std::max(worst, relative(both_gap[i], g / cells + 0.2 * d));
  }
  for (size_t i = 0; i < plate.size(); ++i) {
    const double z = plate[i].z();
    worst = std::max(worst, relative(out_plate[i], g / cells + 0.2 * (1 - z)));
    worst = std::max(worst, relative(in_plate[i], 1 / cells + 0.2 * std::min(z, 1 - z)));
    worst = std::max(worst, relative(both_plate[i], std::min(out_plate[i], in_plate[i])));
  }
  CHECK(worst < 1e-9);
}

TEST_CASE("zhu proximity: slender facets are split (§3.3), so a gap stays local") {
  // A small plate 0.5 above a coarse big one whose top is two 10 × 10 triangles: their
  // centroid rays hit nothing, yet they are split (the small plate faces them) until the
  // parts under the small plate find the gap, so the big plate's side of the gap gets
  // g / N too (unsplit: only the small plate's radiation, g / N + 0.2 g) and the rest of it
  // does not.
  const double g = 0.5, cells = 2;
  pipeline::PipelineOptions options;
  const auto mesh = shapes::concatenate(shapes::box(Vec3(0, 0, 0), Vec3(10, 10, 1), 1),
                                        shapes::box(Vec3(0, 0, 1 + g), Vec3(2, 2, 2 + g), 4));
  const auto run = run_stages(mesh, options, false);
  const auto inputs = run->inputs(10.0);
  ZhuOptions o;
  o.growth_law = GrowthLaw::linear;  // the expected values below are s + (g − 1) d
  o.proximity = true;
  o.proximity_cells = cells;
  o.proximity_side = ProximitySide::outside;
  o.proximity_edges = false;
  ZhuSourceReport report;
  const std::vector<Vec3> p = {Vec3(1, 1, 1), Vec3(1.5, 0.5, 1), Vec3(8, 8, 1), Vec3(9, 2, 1)};
  const auto field = proximity_size_field(points_lattice(p), inputs, o, &report);
  CHECK(field[0] == Approx(g / cells));
  CHECK(field[1] == Approx(g / cells));
  // Far from the small plate: grown from its footprint [0, 2]², which the split facets
  // overhang by at most their length (≤ 2 g),
  auto footprint = [](const Vec3& q) {
    return std::hypot(std::max(0.0, q.x() - 2), std::max(0.0, q.y() - 2));
  };
  for (size_t i = 2; i < p.size(); ++i) {
    INFO(i);
    CHECK(field[i] >= g / cells + 0.2 * (footprint(p[i]) - 2 * g));
    // and never above the small plate's own bottom face radiating g / N.
    CHECK(field[i] <= g / cells + 0.2 * std::hypot(footprint(p[i]), g) + 1e-12);
  }
  CHECK(report.facets > report.rays / 4);
  CHECK(report.facets > 20);
}

TEST_CASE("zhu proximity: edge–edge across a strip face, per patch") {
  // A 20 × 0.5 × 5 block: the top and bottom faces are strips 0.5 wide, the x faces
  // 0.5 × 5, the y faces 20 × 5. Each boundary segment is a source once per patch owning
  // it, with size (distance to the opposite edge) / N.
  const double cells = 2;
  pipeline::PipelineOptions options;
  const auto run = run_stages(shapes::box(Vec3(0, 0, 0), Vec3(20, 0.5, 5), 20), options, false);
  const auto inputs = run->inputs(100.0);
  const auto sources = edge_proximity_sources(inputs, cells);
  std::map<std::tuple<long, long, long>, std::vector<double>> at;  // midpoint → sizes
  std::map<std::tuple<long, long, long>, int> axis_of;
  for (const auto& s : sources) {
    REQUIRE(s.kind == SourceEntity::Kind::segment);
    const Vec3 m = (s.p[0] + s.p[1]) / 2;
    const auto key = std::make_tuple(std::lround(m.x() * 1e6), std::lround(m.y() * 1e6),
                                     std::lround(m.z() * 1e6));
    at[key].push_back(s.size);
    Eigen::Index axis = 0;
    (s.p[1] - s.p[0]).cwiseAbs().maxCoeff(&axis);
    axis_of[key] = int(axis);
  }
  // Along x: the strip's width 0.5 and the y face's height 5; along y: the x face's 5 and
  // the strip's length 20; along z: the x face's 0.5 and the y face's 20.
  const std::array<std::array<double, 2>, 3> expected = {
      {{0.5 / cells, 5 / cells}, {5 / cells, 20 / cells}, {0.5 / cells, 20 / cells}}};
  Index wrong = 0;
  for (auto& [key, sizes] : at) {
    std::sort(sizes.begin(), sizes.end());
    const auto& e = expected[size_t(axis_of[key])];
    const bool ok =
        sizes.size() == 2 && relative(sizes[0], e[0]) < 1e-12 && relative(sizes[1], e[1]) < 1e-12;
    if (!ok)
      UNSCOPED_INFO("segment at " << std::get<0>(key) * 1e-6 << " " << std::get<1>(key) * 1e-6
                                  << " " << std::get<2>(key) * 1e-6 << ": " << sizes.size()
                                  << " sizes, first " << sizes[0]);
    wrong += !ok;
  }
  CHECK(wrong == 0);
  CHECK(at.size() == 4 * 20 + 4 * 20 + 4 * 20);  // 12 edges of the block, 20 segments each
}

TEST_CASE("zhu curvature: sphere of radius r — 2 sin(θ/2) r on it, radiated by the law") {
  const double radius = 2, theta = 20 * std::numbers::pi / 180;
  const double s0 = 2 * std::sin(theta / 2) * radius;
  pipeline::PipelineOptions options;
  const auto run = run_stages(shapes::icosphere(radius, 4), options, true);
  const auto inputs = run->inputs(run->octree.octree.h_max);
  ZhuOptions o;
  o.growth_law = GrowthLaw::linear;  // the expected values below are s + (g − 1) d
  o.curvature = true;
  o.curvature_angle = theta;
  o.curvature_limit = 100;
  double worst_source = 0;
  for (const auto& s : curvature_sources(inputs, theta))
    worst_source = std::max(worst_source, relative(s.size, s0));
  // Along radii, inside and out: s0 + 0.2 |ρ − r|.
  std::vector<Vec3> p;
  std::vector<double> expected;
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 1);
  for (int k = 0; k < 40; ++k) {
    const Vec3 dir = Vec3(n(rng), n(rng), n(rng)).normalized();
    for (const double rho : {0.1, 0.5, 1.0, 1.5, 1.9, 2.0, 2.1, 2.5, 3.0, 5.0}) {
      p.push_back(rho * dir);
      expected.push_back(s0 + 0.2 * std::abs(rho - radius));
    }
  }
  const auto field = curvature_size_field(points_lattice(p), inputs, o);
  double worst = 0;
  for (size_t i = 0; i < p.size(); ++i) worst = std::max(worst, relative(field[i], expected[i]));
  // And on the octree's solid leaves.
  const Lattice lattice = make_lattice(run->octree.octree);
  ZhuSourceReport report;
  const auto leaves = curvature_size_field(lattice, inputs, o, &report);
  double worst_leaf = 0;
  for (size_t i = 0; i < lattice.point.size(); ++i) {
    if (!lattice.solid[i]) continue;
    const double e = s0 + 0.2 * std::abs(lattice.point[i].norm() - radius);
    worst_leaf = std::max(worst_leaf, relative(leaves[i], e));
  }
  WARN("sphere: worst source size error " << worst_source << ", along radii " << worst << ", on "
                                          << report.points << " leaves " << worst_leaf);
  CHECK(worst_source < 0.03);
  CHECK(worst < 0.03);
  CHECK(worst_leaf < 0.03);
  // A flat box has no curvature source: the limit everywhere.
  const auto flat = run_stages(shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1), 4), options, false);
  const auto flat_field =
      curvature_size_field(points_lattice({Vec3(0.5, 0.5, 0.5)}), flat->inputs(0.7), o);
  CHECK(flat_field[0] == 100);
}

TEST_CASE("zhu sizes: independent of triangle order and thread count") {
  pipeline::PipelineOptions options;
  const auto run = run_stages(shapes::plate_with_hole(10, 1, 0.5, 32, 6, 2), options, false);
  std::vector<Vec3> p;
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> xy(-5.5, 5.5), z(-0.5, 1.5);
  for (int i = 0; i < 3000; ++i) p.emplace_back(xy(rng), xy(rng), z(rng));
  const Lattice lattice = points_lattice(p);
  ZhuOptions o;
  o.growth_law = GrowthLaw::linear;  // the expected values below are s + (g − 1) d
  o.fixed = {"patch:1:0.05", "box:1,1,0,2,2,1:0.08"};
  o.curvature = true;
  o.proximity = true;
  o.proximity_side = ProximitySide::both;
  o.proximity_cells = 4;
  o.fixed_limit = o.curvature_limit = o.proximity_limit = 0;  // h_max
  const auto& mesh = run->surface.split.mesh;
  const auto& tri2patch = run->surface.surface.patches.tri2patch;
  const ZhuInputs inputs{mesh, tri2patch, run->surface.curvature, 1.5};
  // The same triangles in another order (vertices kept).
  std::vector<Index> perm(size_t(mesh.num_triangles()));
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);
  surface::TriangleMesh shuffled = mesh;
  std::vector<Index> shuffled_patch(perm.size());
  for (size_t f = 0; f < perm.size(); ++f) {
    shuffled.F.row(Eigen::Index(f)) = mesh.F.row(perm[f]);
    shuffled_patch[f] = tri2patch[size_t(perm[f])];
  }
  const ZhuInputs other{shuffled, shuffled_patch, run->surface.curvature, 1.5};
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  ZhuReport r1;
  const auto one = zhu_size_field(lattice, inputs, o, &r1);
  omp_set_num_threads(std::max(2, threads));
  const auto many = zhu_size_field(lattice, inputs, o);
  const auto reordered = zhu_size_field(lattice, other, o);
  omp_set_num_threads(threads);
  CHECK(one == many);
  CHECK(one == reordered);
  using Field = std::vector<double> (*)(const Lattice&, const ZhuInputs&, const ZhuOptions&,
                                        ZhuSourceReport*);
  for (const Field f :
       {Field(&proximity_size_field), Field(&curvature_size_field), Field(&fixed_size_field)})
    CHECK(f(lattice, inputs, o, nullptr) == f(lattice, other, o, nullptr));
  CHECK(r1.fixed.entities > 0);
  CHECK(r1.curvature.entities > 0);
  CHECK(r1.proximity.entities > 0);
  CHECK(r1.proximity.edge_sources > 0);
  // The combination is the minimum of the three.
  const auto a = fixed_size_field(lattice, inputs, o), b = curvature_size_field(lattice, inputs, o),
             c = proximity_size_field(lattice, inputs, o);
  for (size_t i = 0; i < p.size(); ++i) REQUIRE(one[i] == std::min({a[i], b[i], c[i]}));
}

// Timings on the wj-narrow case's octree (hidden: run with "[zhu-bench]").
TEST_CASE("zhu sizes: timings on cases/wj-narrow", "[.][zhu-bench]") {
  const std::filesystem::path input =
      std::filesystem::path(OCTOMETRIC_SOURCE_DIR) / "cases/wj-narrow/input.stl";
  if (!std::filesystem::exists(input)) {
    WARN("no " << input.string());
    return;
  }
  pipeline::PipelineOptions options;
  options.octree.h_min = 0.1;
  set_log_quiet(true);
  Run run;
  Stopwatch watch;
  auto stages = pipeline::run_pipeline(input, pipeline::Stage::octree, options, run.summary);
  run.surface = std::move(*stages.surface);
  run.octree = std::move(*stages.octree);
  run.bvh =
      std::make_unique<spatial::TriangleBVH>(run.surface.surface.mesh);  // over the moved mesh
  const double stages_s = watch.seconds();
  const Lattice lattice = make_lattice(run.octree.octree);
  const auto inputs = run.inputs(run.octree.octree.h_max);
  const auto& tree = run.octree.octree;
  const Box3 box = run.bvh->bounds();
  ZhuOptions o;
  o.growth_law = GrowthLaw::linear;  // the expected values below are s + (g − 1) d
  o.fixed = {"patch:0:" + std::to_string(tree.h_min),
             "box:" + std::to_string(box.min.x()) + "," + std::to_string(box.min.y()) + "," +
                 std::to_string(box.min.z()) + "," + std::to_string(box.center().x()) + "," +
                 std::to_string(box.center().y()) + "," + std::to_string(box.center().z()) + ":" +
                 std::to_string(2 * tree.h_min)};
  o.curvature = true;
  o.proximity = true;
  ZhuReport r;
  watch.restart();
  const auto field = zhu_size_field(lattice, inputs, o, &r);
  const double total_s = watch.seconds();
  auto line = [](const char* name, const ZhuSourceReport& s) {
    WARN(name << ": " << s.entities << " entities (min size " << s.min_size << ", limit " << s.limit
              << "), sources " << s.sources_s << " s, radiate " << s.radiate_s << " s on "
              << s.points << " points; rays " << s.rays << ", facets " << s.facets
              << ", with a gap " << s.hits << ", edge sources " << s.edge_sources);
  };
  WARN("wj-narrow: " << run.surface.split.mesh.num_triangles() << " triangles, "
                     << lattice.point.size() << " leaves (h_min " << tree.h_min << ", h_max "
                     << tree.h_max << "), stages " << stages_s << " s, Zhu total " << total_s
                     << " s, " << omp_get_max_threads() << " threads");
  line("fixed", r.fixed);
  line("curvature", r.curvature);
  line("proximity", r.proximity);
  CHECK(field.size() == lattice.point.size());
}
