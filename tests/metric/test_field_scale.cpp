// A field's metric lengths scaled by s (M ← s² M, hex.target-elements): both queries
// answer s² times the field's, the scale is recorded in the .omf file (version 3) and
// survives a save and load, a version-2 file loads unscaled, a bad scale is refused.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>

#include "../skeleton/skeleton_test_support.hpp"
#include "core/error.hpp"
#include "metric/build_metric.hpp"
#include "metric/field.hpp"
#include "omf_digest.hpp"
#include "shapes/shapes.hpp"
#include "temp_dir.hpp"

using namespace octometric;
using metric::Metric;

namespace {

struct TorusField {
  std::unique_ptr<testing::SkeletonRun> run;
  std::unique_ptr<metric::MetricField> field;
  std::vector<Metric> metrics;
  std::vector<metric::Provenance> provenance;
  double h_inf = 0;
};

// The torus's field as the metric stage builds it.
TorusField torus_field() {
  pipeline::PipelineOptions options;
  TorusField t;
  t.run = testing::run_skeleton(shapes::torus(3, 1, 48, 24), options);
  const metric::SurfaceGeometry g{*t.run->bvh, t.run->surface.split.mesh, t.run->surface.curvature};
  metric::MetricReport report;
  t.metrics = metric::build_metric(t.run->tree(), g, t.run->skel().thickness, options.metric,
                                   report, nullptr, {}, &t.provenance);
  t.h_inf = report.h_inf;
  const auto& tree = t.run->tree();
  t.field = std::make_unique<metric::MetricField>(tree.frame, tree.tree, t.metrics, t.h_inf,
                                                  t.provenance);
  return t;
}

std::vector<Vec3> sample_points() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-5, 5);
  std::vector<Vec3> points;
  for (int k = 0; k < 3000; ++k) points.emplace_back(u(rng), u(rng), u(rng) / 2);
  points.emplace_back(100, 0, 0);  // outside the root
  return points;
}

std::string read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// `body` (every byte before the digest) with its digest, written to `p`.
void write_with_digest(const std::filesystem::path& p, std::string body) {
  const std::uint64_t digest = testing::fnv1a(body.data(), body.size());
  body.append(reinterpret_cast<const char*>(&digest), 8);
  std::ofstream out(p, std::ios::binary);
  out.write(body.data(), std::streamsize(body.size()));
}

}  // namespace

TEST_CASE("field scale: both interpolations answer s² times the field's") {
  const auto t = torus_field();
  const double s = 1.7;
  const metric::MetricField scaled = t.field->scaled_lengths(s);
  CHECK(scaled.scale() == s);
  CHECK(scaled.h_inf() == t.h_inf / s);
  CHECK(scaled.provenance() == t.provenance);
  for (size_t i = 0; i < t.metrics.size(); ++i)
    REQUIRE(scaled.metrics()[i] == t.metrics[i].scaled(s * s));
  const auto points = sample_points();
  std::vector<Metric> a(points.size()), b(points.size());
  t.field->metrics_at(points, a, metric::Interpolation::cell);
  scaled.metrics_at(points, b, metric::Interpolation::cell);
  for (size_t k = 0; k < points.size(); ++k) REQUIRE(b[k] == a[k].scaled(s * s));
  t.field->metrics_at(points, a, metric::Interpolation::log_euclidean);
  scaled.metrics_at(points, b, metric::Interpolation::log_euclidean);
  // The same as a field built on the scaled metrics (its own corner table).
  const metric::MetricField rebuilt(t.run->tree().frame, t.run->tree().tree, scaled.metrics(),
                                    t.h_inf / s, t.provenance);
  std::vector<Metric> c(points.size());
  rebuilt.metrics_at(points, c, metric::Interpolation::log_euclidean);
  for (size_t k = 0; k < points.size(); ++k) {
    const double norm = a[k].trace() * s * s;
    for (int q = 0; q < 6; ++q) {
      REQUIRE(std::abs(b[k].m[size_t(q)] - s * s * a[k].m[size_t(q)]) <= 1e-12 * norm);
      REQUIRE(std::abs(c[k].m[size_t(q)] - b[k].m[size_t(q)]) <= 1e-10 * norm);
    }
  }
  // Scaled twice: the factors multiply.
  CHECK(scaled.scaled_lengths(2).scale() == Approx(2 * s).epsilon(1e-15));
  CHECK_THROWS_AS(t.field->scaled_lengths(0), InternalError);
  CHECK_THROWS_AS(t.field->scaled_lengths(std::numeric_limits<double>::quiet_NaN()), InternalError);
}

TEST_CASE("field scale: saved and loaded (version 3), a version-2 file loads unscaled") {
  const auto t = torus_field();
  testing::TempDir dir("field-scale");
  const metric::MetricField scaled = t.field->scaled_lengths(0.8);
  scaled.save(dir / "scaled.omf");
  const auto loaded = metric::MetricField::load(dir / "scaled.omf");
  CHECK(loaded.scale() == 0.8);
  CHECK(loaded.metrics() == scaled.metrics());
  CHECK(loaded.h_inf() == scaled.h_inf());
  t.field->save(dir / "f.omf");
  const std::string bytes = read_bytes(dir / "f.omf");
  std::uint32_t version;
  std::memcpy(&version, bytes.data() + 8, 4);
  CHECK(version == 3);
  CHECK(metric::MetricField::load(dir / "f.omf").scale() == 1);
  // Version 2: the same bytes without the scale before the digest.
  std::string v2 = bytes.substr(0, bytes.size() - 16);
  const std::uint32_t two = 2;
  std::memcpy(v2.data() + 8, &two, 4);
  write_with_digest(dir / "v2.omf", v2);
  const auto old = metric::MetricField::load(dir / "v2.omf");
  CHECK(old.scale() == 1);
  CHECK(old.metrics() == t.metrics);
  CHECK(old.provenance() == t.provenance);
  // A scale that is not finite and positive, and a version from the future, are refused.
  for (const double bad : {0.0, -1.0, std::numeric_limits<double>::infinity()}) {
    std::string b = bytes.substr(0, bytes.size() - 8);
    std::memcpy(b.data() + b.size() - 8, &bad, 8);
    write_with_digest(dir / "bad.omf", b);
    CHECK_THROWS_AS(metric::MetricField::load(dir / "bad.omf"), BadInput);
  }
  std::string v4 = bytes.substr(0, bytes.size() - 8);
  const std::uint32_t four = 4;
  std::memcpy(v4.data() + 8, &four, 4);
  write_with_digest(dir / "v4.omf", v4);
  CHECK_THROWS_AS(metric::MetricField::load(dir / "v4.omf"), BadInput);
}
