// Quadros's source points on shapes with known answers: skeleton sources of a slab give
// t / cells_across in the middle (and so does the whole field), curvature sources of a
// sphere 2 r sin(θ/2), curve sources of a box L / 2 at the quarter points of its 12 edges,
// independent of vertex and triangle order; the whole field is bit-identical with 1 and 2
// threads. A hidden [bench] case times each step on the water-jacket cases.
#include <omp.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <random>
#include <string>

#include "../skeleton/skeleton_test_support.hpp"
#include "core/stopwatch.hpp"
#include "io/read_surface.hpp"
#include "shapes/shapes.hpp"
#include "sizing/quadros_size_field.hpp"

using namespace octometric;
using namespace octometric::sizing;

namespace {

QuadrosGeometry geometry_of(const testing::SkeletonRun& r) {
  return {r.tree(),
          r.skel(),
          r.surface.surface.mesh,
          r.surface.surface.features,
          r.surface.split.mesh,
          r.surface.curvature};
}

// The same surface with its vertices renumbered, its triangles reordered and each
// triangle's corners rotated (orientation kept).
surface::TriangleMesh scrambled(const surface::TriangleMesh& m, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<Index> perm(size_t(m.num_vertices()));
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);
  surface::TriangleMesh out;
  out.V.resize(m.V.rows(), 3);
  for (Index v = 0; v < m.num_vertices(); ++v) out.V.row(perm[size_t(v)]) = m.V.row(v);
  std::vector<Index> order(size_t(m.num_triangles()));
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  out.F.resize(m.F.rows(), 3);
  for (Index f = 0; f < m.num_triangles(); ++f) {
    const Index src = order[size_t(f)];
    const int r = int(rng() % 3);
    for (int c = 0; c < 3; ++c) out.F(f, c) = perm[size_t(m.F(src, (c + r) % 3))];
  }
  return out;
}

}  // namespace

TEST_CASE("quadros: slab of thickness t — skeleton sources and the field ≈ t / 3 inside") {
  const double t = 1.0;
  pipeline::PipelineOptions options;
  options.octree.h_min = t / 16;
  const auto r =
      testing::run_skeleton(shapes::box(Vec3(0, 0, 0), Vec3(20 * t, 20 * t, t), 20), options);
  QuadrosOptions q;
  q.skeleton_sources = true;
  const SizeBounds bounds = resolve_bounds(q, r->tree());
  const auto sources = skeleton_sources(r->tree(), r->skel(), q, bounds);
  double worst_source = 0, smallest = 1e9, largest = 0;
  Index middle = 0;
  for (const auto& s : sources) {
    REQUIRE(s.type == SourceType::skeleton);
    REQUIRE(s.scope == Approx(q.skeleton_scope * s.size * q.cells_across / 2).epsilon(1e-12));
    const Vec3& c = s.centre;
    if (c.x() < 2 * t || c.x() > 18 * t || c.y() < 2 * t || c.y() > 18 * t) continue;
    worst_source = std::max(worst_source, std::abs(s.size / (t / 3) - 1));
    smallest = std::min(smallest, s.size);
    largest = std::max(largest, s.size);
    ++middle;
  }
  QuadrosReport report;
  const auto size = quadros_size_field(geometry_of(*r), q, report);
  const auto& tree = r->tree();
  double worst_mid = 0, lo = 1e9, hi = 0;
  Index checked = 0, mid = 0;
  for (Index i = 0; i < tree.tree.size(); ++i) {
    if (tree.cell_class[size_t(i)] == octree::CellClass::exterior) {
      REQUIRE(std::isinf(size[size_t(i)]));
      continue;
    }
    const Vec3 c = tree.frame.cell_centre(tree.tree.leaf(i));
    if (c.x() < 3 * t || c.x() > 17 * t || c.y() < 3 * t || c.y() > 17 * t) continue;
    lo = std::min(lo, size[size_t(i)]);
    hi = std::max(hi, size[size_t(i)]);
    ++checked;
    if (r->skel().flag[size_t(i)] == skeleton::SkeletonFlag::kept) {
      worst_mid = std::max(worst_mid, std::abs(size[size_t(i)] / (t / 3) - 1));
      ++mid;
    }
  }
  WARN("slab: " << sources.size() << " skeleton sources (" << middle
                << " in the middle), worst source error " << worst_source << "; field over "
                << checked << " leaves in [" << lo << ", " << hi << "], worst error on the " << mid
                << " skeleton leaves " << worst_mid << "; links " << report.interpolation.links[0]
                << ", filled " << report.interpolation.filled << ", lipschitz rounds "
                << report.lipschitz.rounds << " exact " << report.lipschitz.exact_step);
  CHECK(middle > 1000);
  CHECK(worst_source <= 0.05);
  CHECK(checked > 1000);
  // Eq. 12 is a convex combination of local sizes f ∈ [(1 − end_factor) s, s] of the
  // middle sources (the only ones whose scope, 0.75 t, reaches x, y ∈ [3t, 17t]): the
  // field lies in that interval. At the skeleton leaves (the mid-plane) a source sits at
  // the leaf centre and takes the whole distance weight, so the size there is at least
  // (1 + (1 − end_factor)) s / 2: within end_factor / 2 of t/3.
  CHECK(lo >= (1 - q.end_factor) * smallest * (1 - 1e-12));
  CHECK(hi <= largest * (1 + 1e-12));
  CHECK(mid > 1000);
  CHECK(worst_mid <= q.end_factor / 2 + 1e-12);
  CHECK(report.sources[size_t(SourceType::skeleton)] == Index(sources.size()));
  CHECK(report.sources[size_t(SourceType::curvature)] == 0);
  CHECK(report.lipschitz.violations_after == 0);
}

TEST_CASE("quadros: curvature sources of a sphere are 2 r sin(θ/2)") {
  const double radius = 2.0;
  pipeline::PipelineOptions options;
  Summary summary;
  const auto stage = pipeline::run_surface_stage(shapes::icosphere(radius, 4), options, "sphere");
  QuadrosOptions q;
  const SizeBounds bounds{1e-3, 10};
  const auto sources = curvature_sources(stage.split.mesh, stage.curvature, q, bounds);
  const double expected = 2 * radius * std::sin(q.curvature_angle / 2);
  double worst = 0;
  for (const auto& s : sources) {
    worst = std::max(worst, std::abs(s.size / expected - 1));
    REQUIRE(s.scope == Approx(q.curvature_scope * s.size).epsilon(1e-12));
  }
  WARN("sphere: " << sources.size() << " curvature sources, worst error " << worst);
  CHECK(Index(sources.size()) == stage.split.mesh.num_vertices());
  CHECK(worst <= 0.05);
  // A d_max below the curvature size drops every source (a flat-enough surface).
  CHECK(curvature_sources(stage.split.mesh, stage.curvature, q, {1e-3, 0.9 * expected}).empty());
}

TEST_CASE("quadros: curve sources of a box — L/2 at the quarter points of its 12 edges") {
  pipeline::PipelineOptions options;
  const auto mesh = shapes::box(Vec3(0, 0, 0), Vec3(4, 2, 1), 6);
  Summary summary;
  const auto stage = pipeline::run_surface_stage(mesh, options, "box");
  QuadrosOptions q;
  const SizeBounds bounds{1e-3, 10};
  Index curves = 0;
  const auto sources =
      curve_sources(stage.surface.mesh, stage.surface.features, q, bounds, &curves);
  CHECK(curves == 12);
  REQUIRE(sources.size() == 24);
  std::map<double, int> by_size;
  for (const auto& s : sources) {
    ++by_size[s.size];
    CHECK(s.scope == s.size);  // curve_scope = 1
    // At a quarter of its edge: one coordinate at L/4 or 3L/4, the others at 0 or the extent.
    int along = -1;
    for (int k = 0; k < 3; ++k) {
      const double e = k == 0 ? 4 : k == 1 ? 2 : 1;
      const double u = s.centre[k] / e;
      if (std::abs(u) > 1e-12 && std::abs(u - 1) > 1e-12) {
        CHECK(along < 0);
        along = k;
        CHECK((std::abs(u - 0.25) < 1e-12 || std::abs(u - 0.75) < 1e-12));
        CHECK(s.size == Approx(e / 2).epsilon(1e-12));
      }
    }
    CHECK(along >= 0);
  }
  CHECK(by_size.size() == 3);
  for (const auto& [size, count] : by_size) CHECK(count == 8);

  // Independent of vertex numbering, triangle order and corner rotation.
  Summary s2;
  const auto other = pipeline::run_surface_stage(scrambled(mesh, 9), options, "box2");
  REQUIRE(other.surface.mesh.num_triangles() == stage.surface.mesh.num_triangles());
  const auto again = curve_sources(other.surface.mesh, other.surface.features, q, bounds);
  REQUIRE(again.size() == sources.size());
  for (size_t k = 0; k < sources.size(); ++k) {
    REQUIRE(again[k].centre == sources[k].centre);
    REQUIRE(again[k].size == sources[k].size);
    REQUIRE(again[k].scope == sources[k].scope);
  }

  // Truncation: d_max = 1 caps the 4-long edges at size 1 and places 4 points on each.
  const auto capped = curve_sources(stage.surface.mesh, stage.surface.features, q, {1e-3, 1});
  CHECK(capped.size() == 4 * 4 + 4 * 2 + 4 * 2);
  for (const auto& s : capped) CHECK(s.size <= 1);
}

TEST_CASE("quadros: the whole field with all three types is identical with 1 and 2 threads") {
  pipeline::PipelineOptions options;
  const auto r = testing::run_skeleton(shapes::cylinder(1, 6, 48, 24), options);
  QuadrosOptions q;
  q.skeleton_sources = q.curvature_sources = q.curve_sources = true;
  const int before = omp_get_max_threads();
  QuadrosReport r1, r2;
  omp_set_num_threads(1);
  const auto one = quadros_size_field(geometry_of(*r), q, r1);
  omp_set_num_threads(2);
  const auto two = quadros_size_field(geometry_of(*r), q, r2);
  omp_set_num_threads(before);
  WARN("cylinder: sources " << r1.sources[0] << " skeleton, " << r1.sources[1] << " curvature, "
                            << r1.sources[2] << " curve (" << r1.curves << " curves); sizes ["
                            << r1.min_size << ", " << r1.max_size << "]; lipschitz "
                            << r1.lipschitz.violations_before << " violations, "
                            << r1.lipschitz.rounds << " rounds, exact " << r1.lipschitz.exact_step);
  CHECK(r1.sources[0] > 0);
  CHECK(r1.sources[1] > 0);
  CHECK(r1.sources[2] > 0);
  CHECK(r1.curves == 2);
  CHECK(r1.min_size >= r1.bounds.d_min);
  CHECK(r1.max_size <= r1.bounds.d_max);
  REQUIRE(one == two);
}

namespace {

double ini_value(const std::filesystem::path& ini, const std::string& want_section,
                 const std::string& key) {
  std::ifstream in(ini);
  std::string line, section;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == '[') {
      section = line.substr(1, line.find(']') - 1);
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string::npos || section != want_section) continue;
    std::string name = line.substr(0, eq);
    name.erase(name.find_last_not_of(' ') + 1);
    if (name == key) return std::stod(line.substr(eq + 1));
  }
  return 0.0;
}

}  // namespace

TEST_CASE("quadros: timing of each step on the water-jacket cases", "[.][bench]") {
  set_log_quiet(true);
  const auto cases = std::filesystem::path(OCTOMETRIC_SOURCE_DIR) / "cases";
  for (const char* name : {"wj-wide", "wj-narrow"}) {
    const auto dir = cases / name;
    pipeline::PipelineOptions options;
    options.octree.h_min = ini_value(dir / "case.ini", "octree", "h-min");
    options.surface.feature_angle =
        to_radians(ini_value(dir / "case.ini", "surface", "feature-angle"));
    if (options.surface.feature_angle == 0) options.surface.feature_angle = to_radians(40);
    Stopwatch watch;
    testing::SkeletonRun run;
    auto stages = pipeline::run_pipeline(io::read_surface(dir / "input.stl"), name,
                                         pipeline::Stage::skeleton, options, run.summary);
    run.surface = std::move(*stages.surface);
    run.octree = std::move(*stages.octree);
    run.skeleton = std::move(*stages.skeleton);
    run.bvh = std::make_unique<spatial::TriangleBVH>(run.surface.surface.mesh);
    const double stages_s = watch.seconds();
    QuadrosOptions q;
    q.skeleton_sources = q.curvature_sources = q.curve_sources = true;
    QuadrosReport r;
    const auto size = quadros_size_field(geometry_of(run), q, r);
    Index pairs = 0;
    double worst = 0;
    const Lattice l = make_lattice(run.tree());
    for (const auto& [i, j] : l.pairs) {
      if (!l.solid[size_t(i)] || !l.solid[size_t(j)]) continue;
      ++pairs;
      worst = std::max(worst, std::abs(size[size_t(i)] - size[size_t(j)]) /
                                  (q.lipschitz * (l.point[size_t(i)] - l.point[size_t(j)]).norm()));
    }
    WARN(name << ": " << run.tree().tree.size() << " leaves, " << r.interpolation.points
              << " solid; stages before " << stages_s << " s; sources " << r.sources[0]
              << " skeleton / " << r.sources[1] << " curvature / " << r.sources[2] << " curve ("
              << r.curves << " curves); lattice " << r.lattice_s << " s, sources " << r.sources_s
              << " s, interpolation " << r.interpolate_s << " s (" << r.interpolation.links[0]
              << " / " << r.interpolation.links[1] << " / " << r.interpolation.links[2]
              << " links, " << r.interpolation.filled << " filled, " << r.interpolation.defaulted
              << " defaulted), lipschitz " << r.lipschitz_s << " s ("
              << r.lipschitz.violations_before << " violations, " << r.lipschitz.rounds
              << " rounds, " << r.lipschitz.violations_after_filters << " left, drop mean "
              << r.lipschitz.mean_drop << " largest " << r.lipschitz.largest_drop << ", exact step "
              << r.lipschitz.exact_step << " lowered " << r.lipschitz.exact_lowered << "), total "
              << r.total_s << " s; sizes [" << r.min_size << ", " << r.max_size << "] within ["
              << r.bounds.d_min << ", " << r.bounds.d_max << "]; worst pair ratio " << worst
              << " over " << pairs);
    CHECK(worst <= 1 + 1e-12);
  }
}
