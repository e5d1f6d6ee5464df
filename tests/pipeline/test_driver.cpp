// The pipeline driver: it runs exactly the stages up to the one asked for, a run taken
// in steps gives what one call gives, each stage records its own figures, and the
// consumers of a saved field see the same field as the run that saved it.
#include <catch2/catch.hpp>

#include "core/error.hpp"
#include "core/log.hpp"
#include "pipeline/driver.hpp"
#include "shapes/shapes.hpp"
#include "surface/read_stl.hpp"
#include "temp_dir.hpp"

using namespace octometric;
using pipeline::Stage;

namespace {

// The summary without its timings, memory and other per-run measurements.
nlohmann::json figures(const Summary& s) {
  nlohmann::json j = s.json();
  j.erase("timing");
  j.erase("memory");
  return j;
}

pipeline::PipelineOptions small_options() {
  pipeline::PipelineOptions o;
  o.hex.grid = 8;
  o.hex.max_iterations = 20;
  return o;
}

}  // namespace

TEST_CASE("driver: runs the stages up to the last one asked for, no further") {
  set_log_quiet(true);
  const auto mesh = shapes::torus(3, 1, 48, 24);
  const auto options = small_options();
  Summary summary;
  const auto run = pipeline::run_pipeline(mesh, "torus", Stage::octree, options, summary);
  CHECK(run.surface);
  CHECK(run.bvh);
  CHECK(run.octree);
  CHECK_FALSE(run.skeleton);
  CHECK_FALSE(run.sizing);
  CHECK_FALSE(run.metric);
  CHECK_FALSE(run.hex);
  CHECK(summary.contains("surface.triangles"));
  CHECK(summary.at("octree.leaves") == run.octree->octree.tree.size());
  CHECK_FALSE(summary.contains("skeleton.cells"));

  Summary only_surface;
  const auto first = pipeline::run_pipeline(mesh, "torus", Stage::surface, options, only_surface);
  CHECK_FALSE(first.bvh);  // the surface stage alone needs no BVH
  CHECK_FALSE(only_surface.contains("timing.bvh_s"));
}

TEST_CASE("driver: a run in steps equals one call, figure for figure") {
  set_log_quiet(true);
  const auto mesh = shapes::torus(3, 1, 48, 24);
  const auto options = small_options();
  Summary whole, steps;
  const auto one = pipeline::run_pipeline(mesh, "torus", Stage::hex, options, whole);
  auto run = pipeline::run_pipeline(mesh, "torus", Stage::surface, options, steps);
  for (Stage s : {Stage::octree, Stage::skeleton, Stage::sizing, Stage::metric, Stage::hex})
    pipeline::continue_pipeline(run, s, options, steps);
  CHECK(figures(whole) == figures(steps));
  const auto& a = one.field().metrics();
  const auto& b = run.field().metrics();
  REQUIRE(a.size() == b.size());
  for (size_t i = 0; i < a.size(); ++i) REQUIRE(a[i].m == b[i].m);
  CHECK(one.hex->mesh.V == run.hex->mesh.V);
  // Each stage recorded its own figures; the sizing stage none while no source is on.
  for (const char* key : {"surface.triangles", "curvature.abs_k1_max", "octree.checksum",
                          "skeleton.cells", "thickness.median", "metric.h_min", "hex.elements",
                          "timing.bvh_s", "timing.metric_s", "timing.hex_s"})
    CHECK(whole.contains(key));
  CHECK_FALSE(whole.contains("sizing"));
  CHECK_FALSE(whole.contains("timing.sizing_s"));
}

TEST_CASE("driver: a size source is its own stage, recorded under sizing.*") {
  set_log_quiet(true);
  auto options = small_options();
  options.sizing.zhu.curvature = true;
  Summary summary;
  const auto run =
      pipeline::run_pipeline(shapes::torus(3, 1, 48, 24), "torus", Stage::metric, options, summary);
  REQUIRE(run.sizing);
  CHECK(run.sizing->sources.size() == 1);
  CHECK(summary.contains("sizing.curvature.entities"));
  CHECK(summary.contains("timing.sizing_s"));
  CHECK(summary.at("metric.lowered_by_sources").get<Index>() >= 0);
}

TEST_CASE("driver: the hex stage on a saved field is the hex stage of the run that saved it") {
  set_log_quiet(true);
  testing::TempDir dir("driver-saved-field");
  const auto mesh = shapes::torus(3, 1, 48, 24);
  const auto options = small_options();
  Summary whole;
  const auto run = pipeline::run_pipeline(mesh, "torus", Stage::hex, options, whole);
  run.field().save(dir / "field.omf");
  surface::write_stl_binary(dir / "torus.stl", mesh);

  Summary saved;
  const auto again = pipeline::run_on_saved_field(dir / "field.omf", dir / "torus.stl", Stage::hex,
                                                  options, saved);
  CHECK_FALSE(again.octree);  // only the surface stage and the consumer ran
  CHECK_FALSE(again.metric);
  REQUIRE(again.hex);
  CHECK(again.hex->mesh.V == run.hex->mesh.V);
  // N* is the metric stage's in the run, computed on the surface read back from the STL
  // file (single precision) on the saved field: the same to rounding.
  auto saved_hex = saved.at("hex"), whole_hex = whole.at("hex");
  CHECK(saved_hex["predicted_hexes"].get<double>() ==
        Approx(whole_hex["predicted_hexes"].get<double>()).epsilon(1e-5));
  for (const char* key : {"predicted_hexes", "inside_to_predicted"}) {
    saved_hex.erase(key);
    whole_hex.erase(key);
  }
  CHECK(saved_hex == whole_hex);
  CHECK(saved.at("field") == (dir / "field.omf").string());

  // A surface outside the field's octree is not the one the field was built from.
  auto moved = mesh;
  moved.V.col(0).array() += 100.0;
  surface::write_stl_binary(dir / "moved.stl", moved);
  Summary bad;
  CHECK_THROWS_AS(
      pipeline::run_on_saved_field(dir / "field.omf", dir / "moved.stl", Stage::hex, options, bad),
      BadInput);
}
