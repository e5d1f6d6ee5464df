// `octometric run` with size sources and exports, and `octometric export`: the sizing
// summary keys, the provenance the query reports where a fixed size rules, the same keys
// from an INI file, the exported files with their sizes in the summary, and one-line
// errors with exit codes and nothing left behind for bad sizing options, bad export
// options and a bad field file.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_runner.hpp"
#include "shapes/shapes.hpp"
#include "surface/read_stl.hpp"

using namespace octometric;
using octometric::testing::quote;
using octometric::testing::read_summary;
using octometric::testing::run_cli;
using octometric::testing::TempDir;

namespace {

size_t files_in(const std::filesystem::path& dir) {
  if (!std::filesystem::exists(dir)) return 0;
  return size_t(std::distance(std::filesystem::directory_iterator(dir),
                              std::filesystem::directory_iterator()));
}

}  // namespace

TEST_CASE("run with size sources: summary keys, provenance in the query, exports") {
  TempDir t("cli-sizing");
  const auto stl = t / "torus.stl";
  surface::write_stl_binary(stl, shapes::torus(2.0, 0.5, 48, 24));
  const auto dir = t / "run";
  // A fixed size of 0.05 in a box around (2, 0, 0) on the tube's core circle, proximity
  // and skeleton sources on, two exports.
  const auto r = run_cli("run " + quote(stl) + " --out " + quote(dir) +
                         " --sizing.fixed box:1.8,-0.2,-0.2,2.2,0.2,0.2:0.05"
                         " --sizing.proximity --sizing.skeleton-sources"
                         " --export.formats gmsh-msh,mmg --threads 2");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto s = read_summary(dir);
  CHECK(s["sizing"]["fixed"]["min_source_size"] == 0.05);
  CHECK(s["sizing"]["fixed"]["entities"] == 1);
  CHECK(s["sizing"]["proximity"]["hits"].get<int>() > 0);
  CHECK(s["sizing"]["quadros"]["sources"]["skeleton"].get<int>() > 0);
  CHECK(s["sizing"]["quadros"]["lipschitz"]["violations_after"] == 0);
  CHECK(s["metric"]["provenance"]["fixed"].get<int>() > 0);
  CHECK(s["metric"]["lowered_by_sources"].get<int>() > 0);
  CHECK(s["metric"]["h_min"].get<double>() <= 0.05 * (1 + 1e-9));
  for (const char* f : {"field.msh", "field.mesh", "field.sol"})
    CHECK(std::filesystem::exists(dir / f));
  CHECK(!std::filesystem::exists(dir / "field.pos"));
  CHECK(s["export"]["gmsh-msh"]["bytes"].get<std::uintmax_t>() ==
        std::filesystem::file_size(dir / "field.msh"));

  // The query names the source that set the size.
  std::ofstream(t / "p.txt") << "2 0 0\n";
  const auto q = run_cli("query " + quote(dir / "field.omf") + " --points " + quote(t / "p.txt"));
  REQUIRE(q.exit_code == 0);
  CHECK(q.out.find(" fixed\n") != std::string::npos);

  // The same fixed size from an INI file.
  std::ofstream(t / "case.ini") << "[sizing]\nfixed = box:1.8,-0.2,-0.2,2.2,0.2,0.2:0.05\n";
  const auto ini = run_cli("run " + quote(stl) + " --out " + quote(t / "ini") + " --config " +
                           quote(t / "case.ini") + " --quiet");
  REQUIRE(ini.exit_code == 0);
  const auto si = read_summary(t / "ini");
  CHECK(si["sizing"]["fixed"]["min_source_size"] == 0.05);
  CHECK(si["metric"]["provenance"]["fixed"].get<int>() > 0);

  // export from the saved field: TetGen's background mesh only.
  const auto e = run_cli("export " + quote(dir / "field.omf") + " --out " + quote(t / "exp") +
                         " --export.formats tetgen --export.tensor false");
  INFO(e.err);
  REQUIRE(e.exit_code == 0);
  for (const char* f : {"field.b.node", "field.b.ele", "field.b.mtr", "summary.json"})
    CHECK(std::filesystem::exists(t / "exp" / f));
  CHECK(files_in(t / "exp") == 4);
  const auto se = read_summary(t / "exp");
  CHECK(se["export"]["tets"].get<int>() > 0);
}

TEST_CASE("sizing and export options: one-line errors, exit codes, nothing left behind") {
  TempDir t("cli-sizing-bad");
  const auto stl = t / "torus.stl";
  surface::write_stl_binary(stl, shapes::torus(2.0, 0.5, 24, 12));
  struct Case {
    std::string args, key;
    int code;
  };
  const std::vector<Case> cases{
      {"run " + quote(stl) + " --sizing.fixed patch:x:0.1", "sizing.fixed", 2},
      {"run " + quote(stl) + " --sizing.fixed circle:1:0.1", "sizing.fixed", 2},
      {"run " + quote(stl) + " --sizing.fixed patch:99:0.1", "sizing.fixed", 2},
      {"run " + quote(stl) + " --sizing.proximity --sizing.proximity-cells 0",
       "sizing.proximity-cells", 2},
      {"run " + quote(stl) + " --sizing.growth-law cubic", "sizing.growth-law", 2},
      {"run " + quote(stl) + " --sizing.lipschitz -1", "sizing.lipschitz", 2},
      {"run " + quote(stl) + " --sizing.fixed points:" + quote(t / "none.xyz") + ":0.1", "none.xyz",
       3},
      {"run " + quote(stl) + " --export.formats gmsh,mmg", "gmsh", 2},
      {"run " + quote(stl) + " --export.leaves some", "export.leaves", 2},
      {"export " + quote(t / "missing.omf"), "missing.omf", 3},
  };
  for (const auto& c : cases) {
    const auto out = t / "out";
    const auto r = run_cli(c.args + " --out " + quote(out) + " --quiet");
    INFO(c.args << "\n" << r.err);
    CHECK(r.exit_code == c.code);
    CHECK(r.err.find(c.key) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(files_in(out) == 0);
  }
}
