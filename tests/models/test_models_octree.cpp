// Every shared model builds an octree with default options; its leaf count, level
// histogram and class counts match the figures stored in octree_expected.json (written
// only by tools/bless_models.py), within the file's tolerances.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/log.hpp"
#include "io/read_surface.hpp"
#include "pipeline/run_octree.hpp"

using namespace octometric;

TEST_CASE("every shared model builds its stored octree") {
  set_log_quiet(true);
  std::ifstream in(std::filesystem::path(OCTOMETRIC_SOURCE_DIR) /
                   "tests/models/octree_expected.json");
  REQUIRE(in);
  const auto expected = nlohmann::json::parse(in);
  const double tol_leaves = expected["tolerance"]["leaves"];
  const double tol_classes = expected["tolerance"]["classes"];
  const double tol_levels = expected["tolerance"]["levels"];
  auto near = [](double got, double want, double rel) {
    return std::abs(got - want) <= rel * std::max(want, 20.0);
  };
  for (const auto& [name, fig] : expected["models"].items()) {
    INFO(name);
    pipeline::PipelineOptions options;
    Summary summary;
    const auto mesh = io::read_surface(std::filesystem::path(OCTOMETRIC_MODELS_DIR) / name);
    const auto surface = pipeline::run_surface_stage(mesh, options, name, summary);
    const auto stage = pipeline::run_octree_stage(surface, options, summary);
    const auto got = summary.json()["octree"];
    CHECK(stage.octree.tree.is_valid());
    CHECK(stage.octree.tree.is_balanced(octree::Connectivity::face));
    CHECK(near(got["leaves"], fig["leaves"], tol_leaves));
    for (const char* c : {"boundary", "interior", "exterior"}) {
      INFO(c << ": " << got[c] << " vs " << fig[c]);
      CHECK(near(got[c], fig[c], tol_classes));
    }
    const auto& lv = fig["levels"];
    REQUIRE(got["levels"].size() == lv.size());
    for (size_t l = 0; l < lv.size(); ++l) {
      INFO("level " << l << ": " << got["levels"][l] << " vs " << lv[l]);
      CHECK(near(got["levels"][l], lv[l], tol_levels));
    }
  }
}
