// The hex count a field predicts, N* = ∫ sqrt(det M) over the solid, on analytic truths:
// a box under a constant isotropic metric (V / h³) and a constant anisotropic one
// (V / (h1 h2 h3)), both within 2e-4, a sphere and a torus (their polyhedra's volumes, within
// 4e-3), the exact
// cube-under-plane fraction, the same sum without provenance and for 1 and 2 threads.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>

#include "../skeleton/skeleton_test_support.hpp"
#include "metric/predicted_elements.hpp"
#include "shapes/shapes.hpp"

using namespace octometric;
using metric::Metric;
using metric::Provenance;

namespace {

// The volume of a closed, outward triangulated surface (divergence theorem).
double mesh_volume(const surface::TriangleMesh& m) {
  double v = 0;
  for (Index f = 0; f < m.num_triangles(); ++f)
    v += m.corner(f, 0).dot(m.corner(f, 1).cross(m.corner(f, 2))) / 6;
  return v;
}

// `mesh`'s octree at h_min with one constant metric on every leaf, exterior leaves
// labelled so (or every leaf unknown).
struct ConstantField {
  std::unique_ptr<testing::SkeletonRun> run;
  std::unique_ptr<metric::MetricField> field;
};

ConstantField constant_field(const surface::TriangleMesh& mesh, double h_min, const Metric& m,
                             bool labelled = true) {
  pipeline::PipelineOptions options;
  options.octree.h_min = h_min;
  ConstantField c;
  c.run = testing::run_skeleton(mesh, options);
  const auto& tree = c.run->tree();
  std::vector<Provenance> provenance;
  if (labelled)
    for (const auto cls : tree.cell_class)
      provenance.push_back(cls == octree::CellClass::exterior ? Provenance::exterior
                                                              : Provenance::thickness);
  c.field = std::make_unique<metric::MetricField>(
      tree.frame, tree.tree, std::vector<Metric>(size_t(tree.tree.size()), m), 100.0, provenance);
  return c;
}

}  // namespace

TEST_CASE("predicted elements: the unit cube under a plane, exactly") {
  using metric::cube_fraction_below;
  CHECK(cube_fraction_below(Vec3(1, 0, 0), 0.3) == Approx(0.3).epsilon(1e-14));
  CHECK(cube_fraction_below(Vec3(-1, 0, 0), -0.3) == Approx(0.7).epsilon(1e-14));
  CHECK(cube_fraction_below(Vec3(0, 0, 2), 0.5) == Approx(0.25).epsilon(1e-14));
  CHECK(cube_fraction_below(Vec3(1, 1, 1), 1.5) == Approx(0.5).epsilon(1e-14));
  // A corner simplex t³ / (6 a b c), and its complement.
  CHECK(cube_fraction_below(Vec3(1, 2, 3), 0.5) == Approx(0.125 / 36).epsilon(1e-13));
  CHECK(cube_fraction_below(Vec3(1, 2, 3), 5.5) == Approx(1 - 0.125 / 36).epsilon(1e-13));
  // A wedge t² / (2 a b) in two dimensions, a tilt of 1e-9 making no difference.
  CHECK(cube_fraction_below(Vec3(1, 1, 0), 0.5) == Approx(0.125).epsilon(1e-13));
  CHECK(cube_fraction_below(Vec3(1, 1, 1e-9), 0.5) == Approx(0.125).epsilon(1e-8));
  CHECK(cube_fraction_below(Vec3(1, 0, 0), -1) == 0);
  CHECK(cube_fraction_below(Vec3(1, 0, 0), 2) == 1);
  // Symmetric: the two sides add up to 1 for any plane.
  for (double t : {0.1, 0.7, 1.3, 2.2})
    CHECK(cube_fraction_below(Vec3(0.3, -0.8, 0.52), t) +
              cube_fraction_below(Vec3(-0.3, 0.8, -0.52), -t) ==
          Approx(1).epsilon(1e-12));
}

TEST_CASE("predicted elements: a box under a constant metric gives V / (h1 h2 h3)") {
  const Vec3 lo(0.13, -0.41, 0.27), hi(2.13, 2.59, 4.27);  // 2 × 3 × 4, faces anywhere in leaves
  const auto mesh = shapes::box(lo, hi, 4);
  const double v = 24;
  SECTION("isotropic h = 0.1") {
    const double h = 0.1;
    const auto c = constant_field(mesh, 0.2, Metric::identity_scaled(h));
    const auto p = metric::predicted_elements(*c.field, *c.run->bvh);
    CHECK(p.volume == Approx(v).epsilon(2e-4));
    CHECK(p.count == Approx(v / (h * h * h)).epsilon(2e-4));
    CHECK(p.cut_leaves > 0);
  }
  SECTION("anisotropic, rotated: sizes 0.5, 0.2, 0.05") {
    const Mat3 R = Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized()).toRotationMatrix();
    const auto c = constant_field(mesh, 0.2, Metric::from_sizes(R, 0.5, 0.2, 0.05));
    const auto p = metric::predicted_elements(*c.field, *c.run->bvh);
    CHECK(p.count == Approx(v / (0.5 * 0.2 * 0.05)).epsilon(2e-4));
  }
}

TEST_CASE("predicted elements: sphere and torus give their polyhedra's volumes / h³") {
  const double h = 0.05;
  for (const auto& mesh : {shapes::icosphere(1.0, 4), shapes::torus(2.0, 0.6, 96, 48)}) {
    const auto c = constant_field(mesh, 0.1, Metric::identity_scaled(h));
    const auto p = metric::predicted_elements(*c.field, *c.run->bvh);
    // The tangent plane of a sub-cube lies outside a convex surface on both sides of it:
    // measured +0.25 % (sphere) and +0.19 % (torus), second order in the sub-cube size.
    const double v = mesh_volume(mesh);
    CHECK(p.volume == Approx(v).epsilon(4e-3));
    CHECK(p.count == Approx(v / (h * h * h)).epsilon(4e-3));
    // More sub-cubes per cut leaf: closer still, or as close.
    const auto fine = metric::predicted_elements(*c.field, *c.run->bvh, 4);
    CHECK(std::abs(fine.volume - v) <= std::abs(p.volume - v) + 1e-4 * v);
  }
}

TEST_CASE("predicted elements: without provenance the same sum, and for 1 and 2 threads") {
  const auto mesh = shapes::torus(2.0, 0.6, 48, 24);
  const Metric m = Metric::from_sizes(Mat3::Identity(), 0.3, 0.2, 0.1);
  const auto labelled = constant_field(mesh, 0.1, m);
  const auto unknown = constant_field(mesh, 0.1, m, false);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto one = metric::predicted_elements(*labelled.field, *labelled.run->bvh);
  omp_set_num_threads(2);
  const auto two = metric::predicted_elements(*labelled.field, *labelled.run->bvh);
  omp_set_num_threads(threads);
  CHECK(one.count == two.count);
  CHECK(one.volume == two.volume);
  CHECK(one.cut_leaves == two.cut_leaves);
  const auto u = metric::predicted_elements(*unknown.field, *unknown.run->bvh);
  CHECK(u.count == one.count);
  // The box's metric volume: every leaf, the exterior ones too.
  const auto& frame = labelled.field->frame();
  Box3 root;
  root.min = frame.origin;
  root.max = frame.origin + Vec3::Constant(frame.root_size);
  const double all = std::pow(frame.root_size, 3) / (0.3 * 0.2 * 0.1);
  CHECK(metric::metric_volume(*labelled.field, root) == Approx(all).epsilon(1e-12));
  // Beyond the root, I / h_inf² (h_inf = 100 here).
  Box3 wider = root;
  wider.max.x() += frame.root_size;
  CHECK(metric::metric_volume(*labelled.field, wider) ==
        Approx(all + std::pow(frame.root_size, 3) / 1e6).epsilon(1e-12));
}
