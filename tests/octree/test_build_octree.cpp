#include "octree/build_octree.hpp"

#include <omp.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "curvature/estimate_curvatures.hpp"
#include "shapes/shapes.hpp"
#include "spatial/triangle_bvh.hpp"

using namespace octometric;
using octree::CellClass;
using octree::Connectivity;

namespace {

struct Built {
  octree::Octree octree;
  octree::OctreeReport report;
};

// Targets of a mesh whose curvature asks for nothing (flat faces): h_max everywhere once
// build_octree clamps them.
std::vector<double> flat_targets(const surface::TriangleMesh& m) {
  return std::vector<double>(size_t(m.num_triangles()), std::numeric_limits<double>::infinity());
}

std::vector<double> curvature_targets(const surface::TriangleMesh& m, double theta) {
  return octree::triangle_target_sizes(m, curvature::estimate_curvatures(m), theta, 0.0,
                                       std::numeric_limits<double>::infinity());
}

// The invariants every built tree must satisfy (issue criteria).
void check_invariants(const octree::Octree& t, const spatial::TriangleBVH& bvh) {
  REQUIRE(t.tree.is_valid());
  REQUIRE(t.tree.is_balanced(Connectivity::face));
  octree::LinearOctree again = t.tree;
  again.balance(Connectivity::face);
  REQUIRE(again.checksum() == t.tree.checksum());
  REQUIRE(again.size() == t.tree.size());
  REQUIRE(t.cell_class.size() == size_t(t.tree.size()));
  REQUIRE(t.separation_refined.size() == size_t(t.tree.size()));
  Index too_fine = 0, wrong_boundary = 0;
  for (Index i = 0; i < t.tree.size(); ++i) {
    const auto& o = t.tree.leaf(i);
    if (o.level > t.finest_level || t.frame.cell_size(o.level) < t.h_min * (1 - 1e-12)) ++too_fine;
    const bool meets = bvh.any_triangle_overlaps(t.frame.cell_box(o));
    if (meets != (t.cell_class[size_t(i)] == CellClass::boundary)) ++wrong_boundary;
  }
  CHECK(too_fine == 0);
  CHECK(wrong_boundary == 0);
}

// With the criterion on, every boundary leaf passes or sits at the finest level — checked
// from scratch, leaf by leaf, against the build's incremental re-tests.
void check_separated(const octree::Octree& t, const octree::OctreeReport& report) {
  std::vector<Index> scratch;
  Index coarse_failing = 0, fine_failing = 0;
  for (Index i = 0; i < t.tree.size(); ++i) {
    if (t.cell_class[size_t(i)] != CellClass::boundary) continue;
    if (octree::leaf_passes_separation(t.tree, t.cell_class, i, scratch)) continue;
    if (t.tree.leaf(i).level < t.finest_level)
      ++coarse_failing;
    else
      ++fine_failing;
  }
  CHECK(coarse_failing == 0);
  CHECK(fine_failing == report.separation_unresolved);
}

Built build(const spatial::TriangleBVH& bvh, const std::vector<double>& targets,
            const octree::Options& options) {
  Built b;
  b.octree = octree::build_octree(bvh, targets, options, b.report);
  check_invariants(b.octree, bvh);
  if (options.separation) check_separated(b.octree, b.report);
  return b;
}

// Fraction of a grid of samples (x, y) over [lo, hi]² at height z whose leaf is of `want`.
double fraction_of_class(const octree::Octree& t, double lo, double hi, double z, CellClass want) {
  constexpr int kSamples = 41;
  int hits = 0, total = 0;
  for (int a = 0; a < kSamples; ++a)
    for (int b = 0; b < kSamples; ++b) {
      const Vec3 p(lo + (hi - lo) * a / (kSamples - 1), lo + (hi - lo) * b / (kSamples - 1), z);
      std::uint32_t x, y, zz;
      REQUIRE(t.frame.to_index(p, x, y, zz));
      ++total;
      if (t.cell_class[size_t(t.tree.find_leaf(x, y, zz))] == want) ++hits;
    }
  return double(hits) / total;
}

// Whether a cell of `level` fits in the slab lo < z < hi of the frame's grid.
bool cell_fits(const octree::Frame& frame, int level, double lo, double hi) {
  const double size = frame.cell_size(level);
  const double first = std::ceil((lo - frame.origin.z()) / size);
  return frame.origin.z() + (first + 1) * size <= hi;
}

// Plates of 1 × 1 in x, y: the root is 1.1 wide (padding 0.05), so the finest cells
// are c = 1.1 / 2^7 for h_min = 0.98 c, and every gap or wall below is 3.92 c or 2.94 c
// thick. The surfaces sit at ±1.96 c (gap or plate centred on the root's mid-plane, a
// cell boundary at every level), so no cell coarser than c fits in them: the coarse
// cells straddle the gap, as in a misaligned real part.
constexpr int kFinest = 7;
const double kCell = 1.1 / (1 << kFinest);
const double kHMin = 0.98 * kCell;

surface::TriangleMesh plate(double z0, double z1) {
  return shapes::box(Vec3(0, 0, z0), Vec3(1, 1, z1), 4);
}

octree::Options plate_options(double h_max, bool separation) {
  octree::Options o;
  o.h_min = kHMin;
  o.h_max = h_max;
  o.separation = separation;
  return o;
}

}  // namespace

TEST_CASE("octree options are validated", "[octree]") {
  octree::Options o;
  REQUIRE_NOTHROW(o.validate());
  auto throws = [](octree::Options bad) { REQUIRE_THROWS_AS(bad.validate(), BadOption); };
  o.h_min = -1;
  throws(o);
  o = {};
  o.h_min = 2;
  o.h_max = 1;
  throws(o);
  o = {};
  o.h_max = std::nan("");
  throws(o);
  o = {};
  o.curvature_angle = 0;
  throws(o);
  o = {};
  o.max_level = octree::kMaxLevel + 1;
  throws(o);
  o = {};
  o.max_leaves = -5;
  throws(o);
  o = {};
  o.padding = 0;
  throws(o);
  o = {};
  o.max_leaves = 1000;
  CHECK(octree::leaf_budget(o) == 1000);
  o.max_leaves = 0;
  CHECK(octree::leaf_budget(o) > 0);
}

TEST_CASE("triangle target sizes follow the curvature, clamped", "[octree]") {
  const double r = 2.0, theta = std::numbers::pi / 8;
  const auto sphere = shapes::icosphere(r, 4);
  const auto k = curvature::estimate_curvatures(sphere);
  const auto t = octree::triangle_target_sizes(sphere, k, theta, 0.0, 10.0);
  REQUIRE(t.size() == size_t(sphere.num_triangles()));
  for (const double h : t) REQUIRE(h == Approx(theta * r).epsilon(0.02));
  const auto clamped = octree::triangle_target_sizes(sphere, k, theta, 1.0, 10.0);
  for (const double h : clamped) REQUIRE(h == 1.0);
  curvature::VertexCurvature none = k;
  none.k1.setZero();
  none.k2.setZero();
  for (const double h : octree::triangle_target_sizes(sphere, none, theta, 0.01, 0.5))
    REQUIRE(h == 0.5);
}

TEST_CASE("sphere: boundary cells are sized by curvature", "[octree]") {
  const double r = 1.0;
  const auto sphere = shapes::icosphere(r, 5);
  const spatial::TriangleBVH bvh(sphere);
  // θ = π/8 leaves ~3.6 cells per radius, too coarse for the separation criterion, which
  // refines 24 of the boundary cells and their neighbours on top of curvature: curvature
  // alone is checked there. From π/16 on the criterion passes everywhere and must leave
  // the curvature sizes alone.
  struct Case {
    double theta;
    bool separation;
  };
  for (const Case c : {Case{std::numbers::pi / 8, false}, Case{std::numbers::pi / 16, true},
                       Case{std::numbers::pi / 32, true}}) {
    octree::Options o;
    o.curvature_angle = c.theta;
    o.separation = c.separation;
    const Built b = build(bvh, curvature_targets(sphere, c.theta), o);
    const auto& t = b.octree;
    const double want = std::clamp(c.theta * r, t.h_min, t.h_max);
    Index boundary = 0, off = 0, wrong_side = 0;
    double smallest = 1e300, largest = 0;
    for (Index i = 0; i < t.tree.size(); ++i) {
      const auto& leaf = t.tree.leaf(i);
      const double centre_r = t.frame.cell_centre(leaf).norm();
      const CellClass cls = t.cell_class[size_t(i)];
      if (cls == CellClass::boundary) {
        ++boundary;
        const double s = t.frame.cell_size(leaf.level);
        smallest = std::min(smallest, s);
        largest = std::max(largest, s);
        if (s > 2 * want || s < 0.5 * want) ++off;
      } else if ((cls == CellClass::interior) != (centre_r < r)) {
        ++wrong_side;
      }
    }
    CAPTURE(c.theta, c.separation, want, smallest / want, largest / want, t.tree.size(), boundary,
            b.report.curvature_passes, b.report.separation_iterations);
    INFO("boundary cells off the curvature size by more than 2x: " << off);
    CHECK(boundary > 0);
    CHECK(off == 0);
    CHECK(wrong_side == 0);
    CHECK(b.report.separation_refined == 0);
  }
}

TEST_CASE("two parallel plates: the separation criterion opens the gap", "[octree]") {
  const double t = 3 * kHMin, g = 4 * kHMin;
  // Equal plates put the gap's mid-plane on the root's (a cell boundary at every level):
  // the gap straddles every coarser cell. A thinner upper plate moves the frame by
  // 0.35 h_min, where cells of 2 h_min fit in the gap: then only h_max large makes the
  // case without the criterion fail.
  int straddled = 0;
  for (const double t_upper : {t, 2.3 * kHMin}) {
    const auto mesh = shapes::concatenate(plate(-g / 2 - t, -g / 2), plate(g / 2, g / 2 + t_upper));
    const spatial::TriangleBVH bvh(mesh);
    const auto targets = flat_targets(mesh);
    // h_max large (curvature and h_max ask for nothing), and h_max = the gap (cells of
    // half the gap near the plates, still straddling it).
    for (const double h_max : {1.0, g}) {
      const Built with = build(bvh, targets, plate_options(h_max, true));
      const Built without = build(bvh, targets, plate_options(h_max, false));
      REQUIRE(with.octree.frame.root_size == Approx(1.1));
      REQUIRE(with.octree.finest_level == kFinest);
      const double f_with = fraction_of_class(with.octree, 0.1, 0.9, 0.0, CellClass::exterior);
      const double f_without =
          fraction_of_class(without.octree, 0.1, 0.9, 0.0, CellClass::exterior);
      // Without the criterion nothing gets finer than h_max asks; the gap is genuinely
      // missed when no cell coarser than the finest fits in it (it straddles them all).
      const bool straddles = !cell_fits(with.octree.frame, kFinest - 1, -g / 2, g / 2);
      CAPTURE(t_upper / kHMin, h_max, straddles, f_with, f_without, with.octree.tree.size(),
              without.octree.tree.size(), with.report.separation_iterations,
              with.report.separation_refined_per_iteration, with.report.separation_unresolved);
      INFO("gap exterior fraction: with separation " << f_with << ", without " << f_without);
      CHECK(f_with >= 0.95);
      if (straddles || h_max > 8 * g) CHECK(f_without < 0.05);
      straddled += straddles;
    }
  }
  CHECK(straddled == 2);
}

TEST_CASE("thin plate: the separation criterion finds its interior", "[octree]") {
  const double t = 4 * kHMin;
  // Alone, the plate is centred on the root's mid-plane and straddles every coarser cell;
  // a small cube above it moves the frame to where cells of 2 h_min fit in the plate.
  int straddled = 0;
  const auto alone = plate(-t / 2, t / 2);
  const auto marked =
      shapes::concatenate(alone, shapes::box(Vec3(0.45, 0.45, 0.2), Vec3(0.55, 0.55, 0.2371), 1));
  for (const auto* mesh : {&alone, &marked}) {
    const spatial::TriangleBVH bvh(*mesh);
    const auto targets = flat_targets(*mesh);
    for (const double h_max : {1.0, t}) {
      const Built with = build(bvh, targets, plate_options(h_max, true));
      const Built without = build(bvh, targets, plate_options(h_max, false));
      REQUIRE(with.octree.finest_level == kFinest);
      const double f_with = fraction_of_class(with.octree, 0.1, 0.9, 0.0, CellClass::interior);
      const double f_without =
          fraction_of_class(without.octree, 0.1, 0.9, 0.0, CellClass::interior);
      const bool straddles = !cell_fits(with.octree.frame, kFinest - 1, -t / 2, t / 2);
      CAPTURE(mesh == &marked, h_max, straddles, f_with, f_without, with.octree.tree.size(),
              without.octree.tree.size(), with.report.separation_iterations,
              with.report.separation_refined_per_iteration, with.report.separation_unresolved);
      INFO("plate interior fraction: with separation " << f_with << ", without " << f_without);
      CHECK(f_with >= 0.95);
      if (straddles || h_max > 8 * t) CHECK(f_without < 0.05);
      straddled += straddles;
    }
  }
  CHECK(straddled == 2);
}

TEST_CASE("octree is the same for any thread count and triangle order", "[octree]") {
  const auto torus = shapes::torus(3, 1, 48, 24);
  const double gap = 0.1;
  auto mesh =
      shapes::concatenate(torus, shapes::box(Vec3(-3.5, -3.5, 1 + gap), Vec3(3.5, 3.5, 1.2), 4));
  const auto targets = curvature_targets(torus, std::numbers::pi / 8);
  std::vector<double> all = targets;
  all.resize(size_t(mesh.num_triangles()), std::numeric_limits<double>::infinity());
  octree::Options o;
  o.h_min = gap / 4;

  const int threads = omp_get_max_threads();
  const spatial::TriangleBVH bvh(mesh);
  omp_set_num_threads(1);
  const Built one = build(bvh, all, o);
  omp_set_num_threads(2);
  const Built two = build(bvh, all, o);
  omp_set_num_threads(threads);
  CAPTURE(one.octree.tree.size(), one.report.separation_iterations);
  CHECK(one.report.separation_iterations > 0);
  CHECK(one.octree.tree.checksum() == two.octree.tree.checksum());
  CHECK(one.octree.cell_class == two.octree.cell_class);
  CHECK(one.octree.separation_refined == two.octree.separation_refined);

  // Shuffled triangles (rows of F, with their targets); V kept.
  std::vector<Index> perm(static_cast<size_t>(mesh.num_triangles()));
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), std::mt19937(7));
  surface::TriangleMesh shuffled = mesh;
  std::vector<double> shuffled_targets(all.size());
  for (size_t f = 0; f < perm.size(); ++f) {
    shuffled.F.row(Eigen::Index(f)) = mesh.F.row(perm[f]);
    shuffled_targets[f] = all[size_t(perm[f])];
  }
  const spatial::TriangleBVH shuffled_bvh(shuffled);
  const Built three = build(shuffled_bvh, shuffled_targets, o);
  CHECK(one.octree.tree.checksum() == three.octree.tree.checksum());
  CHECK(one.octree.cell_class == three.octree.cell_class);
}

TEST_CASE("the leaf budget stops the refinement", "[octree]") {
  const auto sphere = shapes::icosphere(1.0, 3);
  const spatial::TriangleBVH bvh(sphere);
  const auto targets = curvature_targets(sphere, std::numbers::pi / 8);
  octree::Options o;
  o.max_leaves = 100;
  octree::OctreeReport report;
  REQUIRE_THROWS_AS(octree::build_octree(bvh, targets, o, report), ResourceLimit);
  try {
    octree::build_octree(bvh, targets, o, report);
  } catch (const ResourceLimit& e) {
    const std::string what = e.what();
    CAPTURE(what);
    CHECK(what.find("octree.max-leaves") != std::string::npos);
    CHECK(what.find("octree.h-min") != std::string::npos);
    CHECK(what.find("budget of 100 ") != std::string::npos);
    CHECK(what.find('\n') == std::string::npos);
  }

  // A budget the curvature passes fit in but the separation passes do not.
  const double t = 4 * kHMin;
  const auto slab = plate(-t / 2, t / 2);
  const spatial::TriangleBVH slab_bvh(slab);
  const Built without = build(slab_bvh, flat_targets(slab), plate_options(t, false));
  octree::Options tight = plate_options(t, true);
  tight.max_leaves = without.octree.tree.size() + 1000;
  try {
    octree::build_octree(slab_bvh, flat_targets(slab), tight, report);
    FAIL("no ResourceLimit");
  } catch (const ResourceLimit& e) {
    CHECK(std::string(e.what()).find("separation") != std::string::npos);
  }
  tight.max_leaves = 10 * without.octree.tree.size();
  CHECK_NOTHROW(octree::build_octree(slab_bvh, flat_targets(slab), tight, report));
  CHECK(report.max_leaves == tight.max_leaves);
}

TEST_CASE("separation test on a resolved slab", "[octree]") {
  const double t = 4 * kHMin;
  const auto mesh = plate(-t / 2, t / 2);
  const spatial::TriangleBVH bvh(mesh);
  const Built b = build(bvh, flat_targets(mesh), plate_options(t, true));
  const auto& oct = b.octree;
  // Every boundary leaf over the middle of the plate passes; the public test agrees with
  // what the build decided (unresolved leaves are at the finest level).
  std::vector<Index> scratch;
  Index checked = 0, failed = 0;
  for (Index i = 0; i < oct.tree.size(); ++i) {
    if (oct.cell_class[size_t(i)] != CellClass::boundary) continue;
    const Vec3 c = oct.frame.cell_centre(oct.tree.leaf(i));
    if (c.x() < 0.2 || c.x() > 0.8 || c.y() < 0.2 || c.y() > 0.8) continue;
    ++checked;
    if (!octree::leaf_passes_separation(oct.tree, oct.cell_class, i, scratch)) ++failed;
  }
  CAPTURE(checked, failed, b.report.separation_unresolved);
  CHECK(checked > 0);
  CHECK(failed == 0);
}
