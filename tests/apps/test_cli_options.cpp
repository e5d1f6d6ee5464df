// The command line's shape: each command's --help lists the options it reads and no
// other, defaults as a person writes them, "did you mean" for misspelt names, options a
// command does not read refused, and INI keys of other stages ignored.
#include <algorithm>
#include <catch2/catch.hpp>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "shapes/shapes.hpp"
#include "surface/read_stl.hpp"

using namespace octometric;
using octometric::testing::quote;
using octometric::testing::read_summary;
using octometric::testing::run_cli;
using octometric::testing::TempDir;

namespace {

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("each command's --help lists the options of the stages it runs and no other") {
  const std::vector<std::string> all = {"surface", "curvature", "octree", "skeleton", "sizing",
                                        "metric",  "hex",       "tet",    "export"};
  const std::map<std::string, std::set<std::string>> reads = {
      {"surface", {"surface", "curvature"}},
      {"octree", {"surface", "curvature", "octree"}},
      {"skeleton", {"surface", "curvature", "octree", "skeleton"}},
      {"run", {"surface", "curvature", "octree", "skeleton", "sizing", "metric", "hex", "export"}},
      {"hex", {"surface", "curvature", "hex"}},
      {"tet", {"surface", "curvature", "tet"}},
      {"export", {"export"}},
      {"query", {}},
  };
  for (const auto& [command, stages] : reads) {
    const auto r = run_cli(command + " --help");
    INFO(command << " --help:\n" << r.out);
    REQUIRE(r.exit_code == 0);
    CHECK(has(r.out, "usage: octometric " + command + " "));
    CHECK(has(r.out, "exit codes"));
    for (const auto& stage : all) CHECK(has(r.out, "--" + stage + ".") == stages.count(stage) > 0);
    // The general options: only those the command reads.
    CHECK(has(r.out, "--out ") == (command != "query"));
    CHECK(has(r.out, "--config ") == (command != "query"));
    CHECK(has(r.out, "--surface arg") == (command == "hex"));
    CHECK(has(r.out, "--field arg") == (command == "tet"));
    CHECK(has(r.out, "--points arg") == (command == "query"));
    CHECK(has(r.out, "--interpolation arg") == (command == "query"));
    CHECK(has(r.out, "--threads"));
  }
}

TEST_CASE("--help prints defaults as a person writes them") {
  const auto run = run_cli("run --help");
  REQUIRE(run.exit_code == 0);
  INFO(run.out);
  CHECK(has(run.out, "--surface.weld-tolerance arg (=1e-07)"));
  CHECK(has(run.out, "--surface.feature-angle arg (=40)"));     // degrees
  CHECK(has(run.out, "--skeleton.prune-angle arg (=120)"));     // degrees, radians inside
  CHECK(has(run.out, "--octree.curvature-angle arg (=22.5)"));  // degrees, radians inside
  CHECK(has(run.out, "--hex.grid-quantile arg (=0.9)"));
  CHECK(has(run.out, "--hex.grid-from-field [=arg(=true)] (=false)"));
  CHECK(has(run.out, "--octree.separation arg (=true)"));
  CHECK(has(run.out, "--hex.max-hexes arg (=50000000)"));
  for (const char* machine : {"99999", "00000000", "(=1)]", "e+0", "(=0.10000"})
    CHECK_FALSE(has(run.out, machine));
  // The top-level help says how `run` reaches the hex stage.
  CHECK(has(run_cli("--help").out, "--hex.grid-from-field"));
}

TEST_CASE("a misspelt option, INI key or command gets the nearest name") {
  TempDir t("cli-suggest");
  const auto stl = t / "box.stl";
  surface::write_stl_binary(stl, shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1), 2));
  const std::string base = "octree " + quote(stl) + " --out " + quote(t / "o") + " --quiet";
  auto r = run_cli(base + " --octree.h-mni 0.1");
  INFO(r.err);
  CHECK(r.exit_code == 2);
  CHECK(has(r.err, "did you mean --octree.h-min?"));
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  r = run_cli(base + " --h-min 0.1");
  CHECK(r.exit_code == 2);
  CHECK(has(r.err, "did you mean --octree.h-min?"));
  std::ofstream(t / "typo.ini") << "[surface]\nfeature-angel = 30\n";
  r = run_cli(base + " --config " + quote(t / "typo.ini"));
  CHECK(r.exit_code == 2);
  CHECK(has(r.err, "typo.ini"));
  CHECK(has(r.err, "did you mean [surface] feature-angle?"));
  r = run_cli("skeletn " + quote(stl) + " --out " + quote(t / "o"));
  CHECK(r.exit_code == 2);
  CHECK(has(r.err, "did you mean skeleton?"));
  CHECK_FALSE(std::filesystem::exists(t / "o"));
}

TEST_CASE("an INI key outside any section says that stage keys go under [stage] sections") {
  TempDir t("cli-ini-section");
  const auto stl = t / "box.stl";
  surface::write_stl_binary(stl, shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1), 2));
  const std::string base = "surface " + quote(stl) + " --out " + quote(t / "o") + " --quiet";
  const auto run_with = [&](const std::string& name, const std::string& ini) {
    std::ofstream(t / name) << ini;
    const auto r = run_cli(base + " --config " + quote(t / name));
    INFO(ini << r.err);
    CHECK(r.exit_code == 2);
    CHECK(has(r.err, name + ": unknown key "));
    CHECK(has(r.err, "under [stage] sections"));
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_FALSE(std::filesystem::exists(t / "o"));
    return r.err;
  };
  // A general option: it goes on the command line.
  CHECK(has(run_with("threads.ini", "threads = 2\n[surface]\nfeature-angle = 30\n"),
            "--threads goes on the command line"));
  // A stage key above its section: the section that holds it, or every one that does.
  CHECK(has(run_with("bare.ini", "feature-angle = 30\n"), "did you mean [surface] feature-angle?"));
  CHECK(has(run_with("shared.ini", "curvature-angle = 30\n"),
            "did you mean [octree] curvature-angle, [sizing] curvature-angle or [metric] "
            "curvature-angle?"));
  CHECK(has(run_with("other.ini", "no-such-key = 1\n"), "[surface] feature-angle = 30"));
}

TEST_CASE("an option the command does not read is refused with exit code 2") {
  TempDir t("cli-not-read");
  const auto stl = quote(t / "box.stl"), out = " --out " + quote(t / "o");
  const auto field = quote(t / "field.omf");
  struct Case {
    std::string args, option;
  };
  const std::vector<Case> cases = {
      {"hex " + field + " --surface " + stl + out + " --octree.h-min 0.1", "--octree.h-min"},
      {"surface " + stl + out + " --hex.grid 10", "--hex.grid"},
      {"tet " + stl + " --field " + field + out + " --metric.gradation 0.3", "--metric.gradation"},
      {"export " + field + out + " --surface.feature-angle 30", "--surface.feature-angle"},
      {"query " + field + " --octree.h-min 0.1", "--octree.h-min"},
      {"query " + field + out, "--out"},
      {"run " + stl + out + " --tet.uniform", "--tet.uniform"},
      {"surface " + stl + out + " --points " + stl, "--points"},
  };
  for (const auto& c : cases) {
    const auto r = run_cli(c.args);
    INFO(c.args << "\n" << r.err);
    CHECK(r.exit_code == 2);
    CHECK(has(r.err, "does not read " + c.option));
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_FALSE(std::filesystem::exists(t / "o"));
  }
}

TEST_CASE("a --config file may hold keys of stages the command does not run") {
  TempDir t("cli-other-stages");
  const auto stl = t / "box.stl";
  surface::write_stl_binary(stl, shapes::box(Vec3(0, 0, 0), Vec3(1, 2, 3), 3));
  // The case.ini of `run` and `hex` alike; [octree] even malformed: not read by `surface`.
  std::ofstream(t / "case.ini") << "[surface]\nfeature-angle = 30\n[metric]\ngradation = 0.3\n"
                                   "[hex]\ngrid-from-field = true\n[octree]\nh-min = abc\n";
  const auto r = run_cli("surface " + quote(stl) + " --out " + quote(t / "o") + " --config " +
                         quote(t / "case.ini") + " --quiet");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(read_summary(t / "o")["surface"]["feature_edges"] == 36);
}

TEST_CASE("an angle in degrees comes back in degrees in the summary") {
  TempDir t("cli-angles");
  const auto stl = t / "bar.stl";
  surface::write_stl_binary(stl, shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 4), 2));
  const auto r = run_cli("skeleton " + quote(stl) + " --out " + quote(t / "o") +
                         " --skeleton.prune-angle 97.5 --quiet");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(read_summary(t / "o")["skeleton"]["prune_angle_deg"].get<double>() == 97.5);
}
