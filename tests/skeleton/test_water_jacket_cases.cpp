// The water-jacket cases (cases/wj-*): every channel is resolved — the leaf at each
// probe point on a channel's mid-surface (truth.json) is interior — and almost every
// boundary leaf passes the separation criterion.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "core/log.hpp"
#include "io/read_surface.hpp"
#include "pipeline/run_octree.hpp"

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

TEST_CASE("water-jacket cases: every channel holds interior cells at its probes") {
  set_log_quiet(true);
  const std::filesystem::path cases = std::filesystem::path(OCTOMETRIC_SOURCE_DIR) / "cases";
  int checked = 0;
  for (const char* name : {"wj-wide", "wj-medium", "wj-narrow"}) {
    const auto dir = cases / name;
    INFO(name);
    REQUIRE(std::filesystem::exists(dir / "truth.json"));
    std::ifstream truth_in(dir / "truth.json");
    const auto truth = nlohmann::json::parse(truth_in);
    pipeline::PipelineOptions options;
    options.octree.h_min = octree_h_min(dir / "case.ini");
    Summary summary;
    const auto surface =
        pipeline::run_surface_stage(io::read_surface(dir / "input.stl"), options, name, summary);
    CHECK(surface.surface.topology.component.at(0).genus == truth.at("genus").get<int>());
    const auto stage = pipeline::run_octree_stage(surface, options, summary);
    const auto& t = stage.octree;
    for (const auto& probe : truth.at("probes")) {
      const auto p = probe.at("point");
      std::uint32_t x, y, z;
      REQUIRE(t.frame.to_index(Vec3(p[0], p[1], p[2]), x, y, z));
      const Index leaf = t.tree.find_leaf(x, y, z);
      INFO(probe.at("name").get<std::string>() << " width " << probe.at("width"));
      // Interior: the cell meets no triangle, so it fits between the channel's walls.
      CHECK(t.cell_class[size_t(leaf)] == octree::CellClass::interior);
      ++checked;
    }
    const auto boundary = summary.at("octree.boundary").get<double>();
    CHECK(summary.at("octree.separation_unresolved").get<double>() <= 0.001 * boundary);
  }
  CHECK(checked == 18);
}
