// The hex stage on every shared model of tests/models/octree_expected.json, with the
// default options of the octree test plus metric.gradation 0.3 and a small overlay grid
// (hex.grid 16, hex.max-iterations 200): some hexes are inside the solid and none of them
// is inverted after relocation. The smallest inside scaled Jacobian, the inside counts
// and the time of each model are reported (WARN), not asserted. Skipped (77) without
// ../shared/models/. Labelled `nightly` (tests/models/CMakeLists.txt): about 2 minutes.
// Then the body-fitted mesh (hex.fit) of every closed model at the field's size: no hex
// inverted; the three models that are not closed are refused as such.
#define CATCH_CONFIG_RUNNER
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/stopwatch.hpp"
#include "io/read_surface.hpp"
#include "pipeline/driver.hpp"

using namespace octometric;

namespace {

const std::filesystem::path kModels = OCTOMETRIC_MODELS_DIR;

// The models of tests/models/octree_expected.json, in its order.
std::vector<std::string> model_names() {
  std::ifstream in(std::filesystem::path(OCTOMETRIC_SOURCE_DIR) /
                   "tests/models/octree_expected.json");
  REQUIRE(in);
  const auto expected = nlohmann::json::parse(in);  // kept: items() refers into it
  std::vector<std::string> names;
  for (const auto& item : expected["models"].items()) names.push_back(item.key());
  REQUIRE(names.size() == 19);
  return names;
}

}  // namespace

int main(int argc, char* argv[]) {
  if (!std::filesystem::is_directory(kModels)) return 77;  // CTest: skipped
  return Catch::Session().run(argc, argv);
}

TEST_CASE("every shared model's 16^3 overlay grid relocates without inverting inside") {
  set_log_quiet(true);
  const auto names = model_names();
  const Stopwatch all;
  for (const std::string& name : names) {
    INFO(name);
    pipeline::PipelineOptions options;
    options.metric.gradation = 0.3;
    options.hex.grid = 16;
    options.hex.max_iterations = 200;
    Summary summary;
    const Stopwatch watch;
    const auto mesh = io::read_surface(kModels / name);
    const auto run = pipeline::run_pipeline(mesh, name, pipeline::Stage::hex, options, summary);
    const auto& hex = *run.hex;
    CHECK(hex.after.hexes > 0);
    CHECK(hex.after.inverted == 0);
    WARN(name << ": inside " << hex.before.hexes << " -> " << hex.after.hexes
              << ", min scaled Jacobian inside " << hex.after.min_scaled_jacobian << " (mean "
              << hex.after.mean_scaled_jacobian << "), " << hex.relocation.iterations
              << " iterations, " << watch.seconds() << " s");
  }
  WARN("all models: " << all.seconds() << " s");
}

TEST_CASE("every closed shared model gets a body-fitted mesh with no inverted hex") {
  set_log_quiet(true);
  const auto names = model_names();
  const Stopwatch all;
  int fitted = 0, refused = 0, lifted = 0, rounds = 0;
  for (const std::string& name : names) {
    INFO(name);
    pipeline::PipelineOptions options;
    options.metric.gradation = 0.3;
    options.hex.grid_from_field = true;
    options.hex.fit = true;
    Summary summary;
    const Stopwatch watch;
    const auto mesh = io::read_surface(kModels / name);
    try {
      const auto run = pipeline::run_pipeline(mesh, name, pipeline::Stage::hex, options, summary);
      REQUIRE(run.hexfit);
      const auto& sj = run.hexfit->fit.scaled_jacobian;
      REQUIRE(!sj.empty());
      const double worst = *std::min_element(sj.begin(), sj.end());
      CHECK(worst > 0);
      // The last polish never lowers the worst hex, and lifts it on some models (measured
      // 2026-12-25, second session: cheese 0.0620 -> 0.0657, dino_toy 0.1039 -> 0.1054;
      // the horse's 0.136 -> 0.190 of the first session is gone with the notches filled,
      // its worst hex being 0.290 before the polish).
      const auto& polish = run.hexfit->fit.polish;
      CHECK(polish.min_sj_after >= polish.min_sj_before);
      CHECK(polish.min_sj_after == worst);
      lifted += polish.min_sj_after > polish.min_sj_before;
      // The guarded quality rounds after the polishes, kept only where they raised the
      // worst hex, are kept on some models (measured 2026-12-25, third session: 7 of 16,
      // e.g. the bunny 0.196 -> 0.465, pump_bottom 0.094 -> 0.328).
      rounds += run.hexfit->fit.quality_rounds > 0;
      ++fitted;
      WARN(name << ": " << sj.size() << " hexes, min scaled Jacobian " << worst << ", Hausdorff "
                << run.hexfit->relative(run.hexfit->hausdorff.hausdorff) << ", " << watch.seconds()
                << " s");
    } catch (const BadInput& e) {
      // Only a surface that is not closed may be refused.
      CHECK(std::string(e.what()).find("is not closed") != std::string::npos);
      ++refused;
    }
  }
  CHECK(fitted == 16);  // the 15 closed models and the 1.55M-triangle horse
  CHECK(refused == 3);  // motor_dirty, spider_degenerate, bunny_scan_open
  CHECK(lifted > 0);
  CHECK(rounds > 0);
  WARN("all models: " << all.seconds() << " s");
}
