// The water-jacket cases (cases/wj-*): every channel is resolved — the leaf at each
// probe point on a channel's mid-surface (truth.json, written by the generator) is
// interior, and almost every boundary leaf passes the separation criterion — and the
// thickness τ there is the channel's true width to the tolerance in expected.json (15%).
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "core/log.hpp"
#include "io/read_surface.hpp"
#include "pipeline/driver.hpp"

using namespace octometric;

namespace {

// `key = value` under `[octree]` in a case.ini (the CLI reads it with
// Boost.Program_options; this test needs just the one key).
double octree_h_min(const std::filesystem::path& ini) {
  std::ifstream in(ini);
  std::string line, section;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == '[') {
      section = line.substr(1, line.find(']') - 1);
      continue;
    }
    const auto eq = line.find('=');
    if (section == "octree" && eq != std::string::npos &&
        line.substr(0, line.find_first_of(" =")) == "h-min")
      return std::stod(line.substr(eq + 1));
  }
  return 0.0;
}

}  // namespace

TEST_CASE("water-jacket cases: interior cells and τ = the channel width at every probe") {
  set_log_quiet(true);
  const std::filesystem::path cases = std::filesystem::path(OCTOMETRIC_SOURCE_DIR) / "cases";
  int checked = 0;
  for (const char* name : {"wj-wide", "wj-medium", "wj-narrow"}) {
    const auto dir = cases / name;
    INFO(name);
    REQUIRE(std::filesystem::exists(dir / "truth.json"));
    std::ifstream truth_in(dir / "truth.json"), expected_in(dir / "expected.json");
    const auto truth = nlohmann::json::parse(truth_in);
    const double tolerance = nlohmann::json::parse(expected_in).at("thickness_tolerance");
    pipeline::PipelineOptions options;
    options.octree.h_min = octree_h_min(dir / "case.ini");
    Summary summary;
    const auto run = pipeline::run_pipeline(io::read_surface(dir / "input.stl"), name,
                                            pipeline::Stage::skeleton, options, summary);
    CHECK(run.surface->surface.topology.component.at(0).genus == truth.at("genus").get<int>());
    const auto& skeleton = *run.skeleton;
    const auto& t = run.octree->octree;
    for (const auto& probe : truth.at("probes")) {
      const auto p = probe.at("point");
      std::uint32_t x, y, z;
      REQUIRE(t.frame.to_index(Vec3(p[0], p[1], p[2]), x, y, z));
      const Index leaf = t.tree.find_leaf(x, y, z);
      INFO(probe.at("name").get<std::string>() << " width " << probe.at("width"));
      // Interior: the cell meets no triangle, so it fits between the channel's walls.
      CHECK(t.cell_class[size_t(leaf)] == octree::CellClass::interior);
      const double width = probe.at("width").get<double>();
      const double tau = skeleton.skeleton.thickness[size_t(leaf)];
      INFO("τ = " << tau);
      CHECK(std::abs(tau - width) <= tolerance * width);
      CHECK(std::abs(tau - width) <= 0.06 * width);  // measured: within 5.3% on every probe
      ++checked;
    }
    const auto boundary = summary.at("octree.boundary").get<double>();
    CHECK(summary.at("octree.separation_unresolved").get<double>() <= 0.001 * boundary);
  }
  CHECK(checked == 18);
}
