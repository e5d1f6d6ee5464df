// Regression runs of the shipped cases: cases/<name>/expected.json lists figures of
// summary.json with tolerances, or {"key": A, "above": B} for figure A > figure B;
// tools/bless_case.py rewrites the values on purpose (never the comparisons). Where the
// run writes a body-fitted mesh, the channels of the case's truth.json are probed across.
#include <vtkCellLocator.h>
#include <vtkNew.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "core/types.hpp"

using octometric::testing::quote;
using octometric::testing::run_cli;
using octometric::testing::TempDir;

namespace {

const nlohmann::json* find_dotted(const nlohmann::json& j, const std::string& key) {
  const nlohmann::json* node = &j;
  size_t start = 0;
  while (start <= key.size()) {
    const size_t dot = std::min(key.find('.', start), key.size());
    const std::string part = key.substr(start, dot - start);
    if (node->is_array()) {
      const size_t i = std::stoul(part);
      if (i >= node->size()) return nullptr;
      node = &(*node)[i];
    } else {
      if (!node->is_object() || !node->contains(part)) return nullptr;
      node = &(*node)[part];
    }
    start = dot + 1;
  }
  return node;
}

using octometric::Vec3;

// The cells `locator` finds along the segment p ± half n (2,001 samples), in order, once each.
std::vector<vtkIdType> hexes_along(vtkCellLocator* locator, const Vec3& p, const Vec3& n,
                                   double half) {
  std::vector<vtkIdType> met;
  constexpr int kSamples = 2000;
  for (int i = 0; i <= kSamples; ++i) {
    const Vec3 x = p + (2.0 * i / kSamples - 1.0) * half * n;
    double xyz[3] = {x[0], x[1], x[2]};
    const vtkIdType c = locator->FindCell(xyz);
    if (c >= 0 && std::find(met.begin(), met.end(), c) == met.end()) met.push_back(c);
  }
  return met;
}

// The extent of cell c of `grid` along the unit direction d.
double extent(vtkUnstructuredGrid* grid, vtkIdType c, const Vec3& d) {
  vtkCell* cell = grid->GetCell(c);
  double lo = 1e300, hi = -1e300;
  for (vtkIdType k = 0; k < cell->GetNumberOfPoints(); ++k) {
    double x[3];
    grid->GetPoint(cell->GetPointId(k), x);
    const double s = d[0] * x[0] + d[1] * x[1] + d[2] * x[2];
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  return hi - lo;
}

// Thin walls stay thin: along each probe's normal through its channel (truth.json), the
// body-fitted mesh has at least 2 hexes, flat across the channel (on average at most half
// as thick along the normal as they are wide along the channel). Returns the probes.
int check_channels(const std::filesystem::path& truth_path, const std::filesystem::path& vtu) {
  std::ifstream in(truth_path);
  const auto truth = nlohmann::json::parse(in);
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName(vtu.string().c_str());
  reader->Update();
  vtkUnstructuredGrid* grid = reader->GetOutput();
  REQUIRE(grid->GetNumberOfCells() > 0);
  vtkNew<vtkCellLocator> locator;
  locator->SetDataSet(grid);
  locator->BuildLocator();
  int probes = 0;
  for (const auto& probe : truth.at("probes")) {
    const auto pt = probe.at("point"), nm = probe.at("normal");
    const Vec3 p(pt[0].get<double>(), pt[1].get<double>(), pt[2].get<double>());
    const Vec3 n = Vec3(nm[0].get<double>(), nm[1].get<double>(), nm[2].get<double>()).normalized();
    const double width = probe.at("width").get<double>();
    const std::vector<vtkIdType> met = hexes_along(locator, p, n, 0.75 * width);
    const Vec3 t1 = n.unitOrthogonal(), t2 = n.cross(t1);
    double across = 0, along = 0;
    for (vtkIdType c : met) {
      across += extent(grid, c, n);
      along += std::max(extent(grid, c, t1), extent(grid, c, t2));
    }
    INFO(probe.at("name").get<std::string>()
         << ": " << met.size() << " hexes, across " << across << ", along " << along);
    CHECK(met.size() >= 2);
    CHECK(across < 0.5 * along);
    ++probes;
  }
  return probes;
}

const std::filesystem::path kCases = std::filesystem::path(OCTOMETRIC_SOURCE_DIR) / "cases";
const char* const kCaseNames[] = {"torus", "wj-wide", "wj-medium", "wj-narrow"};

// Runs cases/<name> and checks every figure of its expected.json; returns the count.
int check_case(const std::string& name) {
  int checked = 0;
  {
    const std::filesystem::directory_entry entry(kCases / name);
    const auto expected_path = entry.path() / "expected.json";
    REQUIRE(std::filesystem::exists(expected_path));
    std::ifstream in(expected_path);
    const auto expected = nlohmann::json::parse(in);
    TempDir out("case");
    const std::string command = expected.at("command").get<std::string>();
    std::string args = command + " " +
                       quote(entry.path() / expected.at("input").get<std::string>()) + " --out " +
                       quote(out / "run") + " --quiet";
    if (std::filesystem::exists(entry.path() / "case.ini"))
      args += " --config " + quote(entry.path() / "case.ini");
    const auto r = run_cli(args);
    INFO(entry.path().filename().string() << ": " << r.err);
    REQUIRE(r.exit_code == 0);
    std::ifstream summary_in(out / "run" / "summary.json");
    const auto summary = nlohmann::json::parse(summary_in);
    for (const auto& [key, spec] : expected.at("figures").items()) {
      INFO(entry.path().filename().string() << " " << key);
      if (spec.contains("above")) {  // {"key": A, "above": B}: figure A > figure B
        const auto* a = find_dotted(summary, spec.at("key").get<std::string>());
        const auto* b = find_dotted(summary, spec.at("above").get<std::string>());
        REQUIRE(a != nullptr);
        REQUIRE(b != nullptr);
        CHECK(a->get<double>() > b->get<double>());
        ++checked;
        continue;
      }
      const auto* got = find_dotted(summary, key);
      REQUIRE(got != nullptr);
      const double value = spec.at("value").get<double>();
      const double abs_tol = spec.value("abs", 0.0);
      const double rel_tol = spec.value("rel", 0.0);
      CHECK(std::abs(got->get<double>() - value) <= abs_tol + rel_tol * std::abs(value));
      ++checked;
    }
    if (expected.at("figures").contains("hexfit.elements")) {  // the case fits a mesh
      const auto truth = entry.path() / "truth.json", fitted = out / "run" / "hex_mesh.vtu";
      REQUIRE(std::filesystem::exists(truth));
      REQUIRE(std::filesystem::exists(fitted));
      checked += check_channels(truth, fitted);
    }
  }
  return checked;
}

}  // namespace

// One test per case, so that CTest runs them side by side.
TEST_CASE("shipped case torus reproduces its expected figures") {
  CHECK(check_case("torus") > 5);
}
TEST_CASE("shipped case wj-wide reproduces its expected figures") {
  CHECK(check_case("wj-wide") > 10);
}
TEST_CASE("shipped case wj-medium reproduces its expected figures") {
  CHECK(check_case("wj-medium") > 10);
}
TEST_CASE("shipped case wj-narrow reproduces its expected figures") {
  CHECK(check_case("wj-narrow") > 10);
}

// wj-narrow's case does not fit a mesh (it would take minutes): run it with --hex.fit true
// (nightly, tests/apps/CMakeLists.txt).
TEST_CASE("wj-narrow's body-fitted mesh keeps its channels thin", "[.nightly]") {
  const auto dir = kCases / "wj-narrow";
  TempDir out("case");
  const auto r =
      run_cli("run " + quote(dir / "input.stl") + " --config " + quote(dir / "case.ini") +
              " --out " + quote(out / "run") + " --quiet --hex.fit true");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  std::ifstream summary_in(out / "run" / "summary.json");
  const auto summary = nlohmann::json::parse(summary_in);
  CHECK(summary.at("hexfit").at("inverted").get<long>() == 0);
  CHECK(check_channels(dir / "truth.json", out / "run" / "hex_mesh.vtu") == 6);
}

// hex.axis-passes 1 on the two faster water jackets: the field's grid over-resolves z
// (57 % and 82 % of the inside edges along z short after relocation, 1 % or less long),
// one pass re-sizes the axes from the relocated edges. Measured (2026-12-25): wj-wide
// 38x29x21 -> 37x28x16, in range 70.7 -> 82.3 %, long 2.9 -> 5.6 %, inside 1.87 -> 1.21
// N*; wj-medium 46x31x33 -> 51x31x21, 59.4 -> 71.5 %, 5.7 -> 6.9 %, 2.16 -> 1.39 N*.
TEST_CASE("one axis pass re-sizes the water jackets' grids towards the metric") {
  struct Expect {
    const char* name;
    double in_range, long_at_most, inside_to_predicted_below;
  };
  for (const Expect e :
       {Expect{"wj-wide", 0.80, 0.07, 1.4}, Expect{"wj-medium", 0.69, 0.085, 1.6}}) {
    const auto dir = kCases / e.name;
    TempDir out("axes");
    const auto r =
        run_cli("run " + quote(dir / "input.stl") + " --config " + quote(dir / "case.ini") +
                " --out " + quote(out / "run") + " --quiet --hex.fit false --hex.axis-passes 1");
    INFO(e.name << ": " << r.err);
    REQUIRE(r.exit_code == 0);
    std::ifstream summary_in(out / "run" / "summary.json");
    const auto hex = nlohmann::json::parse(summary_in).at("hex");
    INFO(hex.dump());
    const auto cells = hex.at("axis_cells");
    REQUIRE(cells.size() == 2);
    CHECK(cells[1][2].get<long>() < cells[0][2].get<long>());
    CHECK(hex.at("grid_cells") == cells[1]);
    CHECK(hex.at("converged").get<bool>());
    CHECK(hex.at("inverted_inside").get<long>() == 0);
    CHECK(hex.at("metric_length_in_range").get<double>() >= e.in_range);
    CHECK(hex.at("metric_length_long").get<double>() <= e.long_at_most);
    CHECK(hex.at("inside_to_predicted").get<double>() < e.inside_to_predicted_below);
  }
}

TEST_CASE("every shipped case with an expected.json has its test") {
  int cases = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kCases)) {
    if (!std::filesystem::exists(entry.path() / "expected.json")) continue;
    ++cases;
    const std::string name = entry.path().filename().string();
    INFO(name);
    CHECK(std::find(std::begin(kCaseNames), std::end(kCaseNames), name) != std::end(kCaseNames));
  }
  CHECK(cases == int(std::size(kCaseNames)));
}
