// Provenance of each leaf's size: thickness inside a slab, curvature on a sphere's
// surface, a size source's label exactly where it lowers the size (and nothing else
// changed), gradation where the front lowers it, exterior outside; the labels survive a
// save and load, and a version-1 file (no labels) still loads, labelled unknown.
#include <catch2/catch.hpp>
#include <cstring>
#include <fstream>
#include <limits>

#include "../skeleton/skeleton_test_support.hpp"
#include "core/error.hpp"
#include "metric/build_metric.hpp"
#include "metric/field.hpp"
#include "omf_digest.hpp"
#include "shapes/shapes.hpp"
#include "temp_dir.hpp"

using namespace octometric;
using metric::Metric;
using metric::Provenance;

namespace {

struct Labelled {
  std::unique_ptr<testing::SkeletonRun> run;
  std::vector<Metric> metrics;
  std::vector<Provenance> provenance;
  metric::MetricReport report;
};

Labelled run_labelled(const surface::TriangleMesh& mesh, const pipeline::PipelineOptions& options,
                      std::span<const metric::SizeSource> sources = {},
                      std::unique_ptr<testing::SkeletonRun> reuse = nullptr) {
  Labelled r;
  r.run = reuse ? std::move(reuse) : testing::run_skeleton(mesh, options);
  const metric::SurfaceGeometry g{*r.run->bvh, r.run->surface.split.mesh, r.run->surface.curvature};
  r.metrics = metric::build_metric(r.run->tree(), g, r.run->skel().thickness, options.metric,
                                   r.report, nullptr, sources, &r.provenance);
  return r;
}

Index count(const std::vector<Provenance>& p, Provenance q) {
  return Index(std::count(p.begin(), p.end(), q));
}

}  // namespace

TEST_CASE("provenance: thickness in a slab, exterior outside, counts add up") {
  pipeline::PipelineOptions options;
  options.octree.h_min = 1.0 / 16;
  const auto r = run_labelled(shapes::box(Vec3(0, 0, 0), Vec3(20, 20, 1), 20), options);
  const auto& tree = r.run->tree();
  Index mid = 0, mid_thickness = 0;
  for (Index i = 0; i < tree.tree.size(); ++i) {
    const auto c = tree.cell_class[size_t(i)];
    const Vec3 p = tree.frame.cell_centre(tree.tree.leaf(i));
    if (c == octree::CellClass::exterior) {
      CHECK(r.provenance[size_t(i)] == Provenance::exterior);
    } else if (p.x() > 4 && p.x() < 16 && p.y() > 4 && p.y() < 16) {
      ++mid;
      mid_thickness += r.provenance[size_t(i)] == Provenance::thickness;
    }
  }
  REQUIRE(mid > 100);
  CHECK(mid_thickness == mid);
  Index total = 0;
  for (const auto n : r.report.provenance) total += n;
  CHECK(total == tree.tree.size());
  CHECK(r.report.provenance[size_t(Provenance::exterior)] ==
        count(r.provenance, Provenance::exterior));
}

TEST_CASE("provenance: curvature on a sphere's boundary leaves") {
  pipeline::PipelineOptions options;
  const auto r = run_labelled(shapes::icosphere(1.0, 4), options);
  const auto& tree = r.run->tree();
  Index boundary = 0, curvature = 0;
  for (Index i = 0; i < tree.tree.size(); ++i)
    if (tree.cell_class[size_t(i)] == octree::CellClass::boundary) {
      ++boundary;
      curvature += r.provenance[size_t(i)] == Provenance::curvature;
    }
  REQUIRE(boundary > 100);
  // h_κ = θ r ≈ 0.39 < h_τ = 2r / 3: curvature, except where the size sits at a clamp.
  CHECK(double(curvature) > 0.9 * double(boundary));
}

TEST_CASE("provenance: a size source lowers exactly where it is smaller, and says so") {
  pipeline::PipelineOptions options;
  options.octree.h_min = 1.0 / 16;
  const auto mesh = shapes::box(Vec3(0, 0, 0), Vec3(20, 20, 1), 20);
  const auto plain = run_labelled(mesh, options);
  const auto& tree = plain.run->tree();
  const double s = 0.05;
  metric::SizeSource fixed{
      Provenance::fixed,
      std::vector<double>(size_t(tree.tree.size()), std::numeric_limits<double>::infinity())};
  for (Index i = 0; i < tree.tree.size(); ++i)
    if (tree.frame.cell_centre(tree.tree.leaf(i)).x() < 5) fixed.size[size_t(i)] = s;
  const std::vector<metric::SizeSource> sources{fixed};
  const auto r = run_labelled(mesh, options, sources, testing::run_skeleton(mesh, options));
  Index lowered = 0;
  for (Index i = 0; i < tree.tree.size(); ++i) {
    const bool solid = tree.cell_class[size_t(i)] != octree::CellClass::exterior;
    if (solid && fixed.size[size_t(i)] == s) {
      ++lowered;
      CHECK(r.provenance[size_t(i)] == Provenance::fixed);
      CHECK(r.metrics[size_t(i)].sizes()[0] <= s * (1 + 1e-12));
    } else {
      CHECK(r.metrics[size_t(i)] == plain.metrics[size_t(i)]);
      CHECK(r.provenance[size_t(i)] == plain.provenance[size_t(i)]);
    }
  }
  REQUIRE(lowered > 100);
  CHECK(r.report.lowered_by_sources == lowered);
}

TEST_CASE("provenance: gradation labels the leaves whose smallest size it lowered") {
  pipeline::PipelineOptions options;
  options.metric.gradation = 0.1;
  const auto r = run_labelled(shapes::torus(3, 1, 64, 32), options);
  options.metric.gradation = 0;
  const auto plain = run_labelled(shapes::torus(3, 1, 64, 32), options);
  const auto& tree = r.run->tree();
  Index graded = 0;
  for (Index i = 0; i < tree.tree.size(); ++i) {
    // Beyond rounding: a leaf rebuilt for its other sizes may move h3 by an ulp.
    const bool lower = r.metrics[size_t(i)].h_min() < plain.metrics[size_t(i)].h_min() * (1 - 1e-9);
    if (tree.cell_class[size_t(i)] == octree::CellClass::exterior) {
      CHECK(r.provenance[size_t(i)] == Provenance::exterior);
      continue;
    }
    CHECK(lower == (r.provenance[size_t(i)] == Provenance::gradation));
    graded += lower;
  }
  CHECK(graded > 0);
}

TEST_CASE("provenance: saved and loaded, a version-1 file loads as unknown") {
  pipeline::PipelineOptions options;
  const auto r = run_labelled(shapes::torus(3, 1, 48, 24), options);
  const auto& tree = r.run->tree();
  const metric::MetricField field(tree.frame, tree.tree, r.metrics, r.report.h_inf, r.provenance);
  testing::TempDir dir("provenance");
  field.save(dir / "f.omf");
  const auto loaded = metric::MetricField::load(dir / "f.omf");
  CHECK(loaded.provenance() == r.provenance);
  const Vec3 p(3, 0, 0);
  std::uint32_t x, y, z;
  REQUIRE(tree.frame.to_index(p, x, y, z));
  CHECK(loaded.provenance_at(p) == r.provenance[size_t(tree.tree.find_leaf(x, y, z))]);
  CHECK(loaded.provenance_at(Vec3(1e6, 0, 0)) == Provenance::exterior);
  // The same file as version 1: no labels (nor the scale of version 3), digest recomputed.
  std::string bytes;
  {
    std::ifstream in(dir / "f.omf", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const size_t n = size_t(tree.tree.size());
  std::string v1 = bytes.substr(0, bytes.size() - 16 - n);
  const std::uint32_t one = 1;
  std::memcpy(v1.data() + 8, &one, 4);
  const std::uint64_t digest = testing::fnv1a(v1.data(), v1.size());
  v1.append(reinterpret_cast<const char*>(&digest), 8);
  {
    std::ofstream out(dir / "v1.omf", std::ios::binary);
    out.write(v1.data(), std::streamsize(v1.size()));
  }
  const auto old = metric::MetricField::load(dir / "v1.omf");
  CHECK(old.metrics() == r.metrics);
  CHECK(count(old.provenance(), Provenance::unknown) == Index(n));
  // A label out of range is refused.
  std::string bad = bytes;
  bad[bytes.size() - 17] = char(100);  // the last label, before the scale and the digest
  const std::uint64_t d2 = testing::fnv1a(bad.data(), bad.size() - 8);
  std::memcpy(bad.data() + bad.size() - 8, &d2, 8);
  {
    std::ofstream out(dir / "bad.omf", std::ios::binary);
    out.write(bad.data(), std::streamsize(bad.size()));
  }
  CHECK_THROWS_AS(metric::MetricField::load(dir / "bad.omf"), BadInput);
}

TEST_CASE("provenance: log-Euclidean corners at the surface average the solid's leaves only") {
  pipeline::PipelineOptions options;
  const auto r = run_labelled(shapes::torus(3, 1, 64, 32), options);
  const auto& tree = r.run->tree();
  const metric::MetricField labelled(tree.frame, tree.tree, r.metrics, r.report.h_inf,
                                     r.provenance);
  const metric::MetricField unlabelled(tree.frame, tree.tree, r.metrics, r.report.h_inf);
  std::vector<double> with, without;
  for (Index i = 0; i < tree.tree.size(); ++i) {
    if (tree.cell_class[size_t(i)] != octree::CellClass::boundary) continue;
    // A point near the leaf's corner, inside it.
    const Box3 b = tree.frame.cell_box(tree.tree.leaf(i));
    const Vec3 p = b.min + 0.02 * (b.max - b.min);
    const double h = r.metrics[size_t(i)].h_min();
    with.push_back(labelled.size_at(p, metric::Interpolation::log_euclidean) / h);
    without.push_back(unlabelled.size_at(p, metric::Interpolation::log_euclidean) / h);
  }
  REQUIRE(with.size() > 500);
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  INFO("median size / leaf size: " << median(with) << " with labels, " << median(without)
                                   << " without");
  CHECK(median(with) < 1.25);
  CHECK(median(without) > 1.3);  // exterior leaves pull the corners towards h_inf
  CHECK(*std::max_element(with.begin(), with.end()) <
        *std::max_element(without.begin(), without.end()));
}

TEST_CASE("provenance: with labels the log-Euclidean field is continuous at the solid's boundary") {
  // A regular corner touching the solid averages the solid's leaves only, so where a
  // smaller solid leaf has a corner on a larger exterior leaf's face the exterior leaf is
  // interpolated over its virtual children, whose nodes are those corners: the two sides
  // agree. (Without it the log size jumped by up to 1.1 across such faces on wj-narrow's end
  // faces.) Either side of points on each shared face (its centre, a quarter and 0.95 of
  // the way to a corner), 1e-9 of the smaller leaf's size away, in the labelled field;
  // and the solid's own values are those of the corner means.
  pipeline::PipelineOptions options;
  const auto r = run_labelled(shapes::torus(3, 1, 64, 32), options);
  const auto& tree = r.run->tree();
  const metric::MetricField field(tree.frame, tree.tree, r.metrics, r.report.h_inf, r.provenance);
  double worst = 0;
  Index faces = 0, mixed = 0;
  std::vector<Index> around;
  for (Index i = 0; i < tree.tree.size(); ++i) {
    const auto& oi = tree.tree.leaf(i);
    tree.tree.neighbours(i, octree::Connectivity::face, around);
    for (const Index j : around) {
      const auto& oj = tree.tree.leaf(j);
      if (oj.level > oi.level || (oj.level == oi.level && j < i))
        continue;  // from the smaller side
      const Vec3 ci = tree.frame.cell_centre(oi), cj = tree.frame.cell_centre(oj);
      int axis = 0;
      (cj - ci).cwiseAbs().maxCoeff(&axis);
      Vec3 n = Vec3::Zero();
      n[axis] = cj[axis] > ci[axis] ? 1 : -1;
      const double half = 0.5 * tree.frame.cell_size(oi.level);
      Vec3 towards_corner = Vec3::Constant(half);
      towards_corner[axis] = 0;
      for (const double f : {0.0, 0.25, 0.95}) {
        const Vec3 p = ci + half * n + f * towards_corner;
        const double eps = 1e-9 * 2 * half;
        const Mat3 a = field.metric_at(p - eps * n, metric::Interpolation::log_euclidean).log();
        const Mat3 b = field.metric_at(p + eps * n, metric::Interpolation::log_euclidean).log();
        worst = std::max(worst, (a - b).norm() / std::max(1.0, a.norm()));
      }
      ++faces;
      mixed += (r.provenance[size_t(i)] == Provenance::exterior) !=
               (r.provenance[size_t(j)] == Provenance::exterior);
    }
  }
  INFO(faces << " faces, " << mixed << " between the solid and the outside, worst jump " << worst);
  CHECK(mixed > 1000);
  CHECK(worst < 1e-6);
}
