// Regression runs of the shipped cases: cases/<name>/expected.json lists figures of
// summary.json with tolerances; tools/bless_case.py rewrites the values on purpose.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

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

}  // namespace

TEST_CASE("shipped cases reproduce their expected figures") {
  const std::filesystem::path cases = std::filesystem::path(OCTOMETRIC_SOURCE_DIR) / "cases";
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(cases)) {
    const auto expected_path = entry.path() / "expected.json";
    if (!std::filesystem::exists(expected_path)) continue;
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
      const auto* got = find_dotted(summary, key);
      INFO(entry.path().filename().string() << " " << key);
      REQUIRE(got != nullptr);
      const double value = spec.at("value").get<double>();
      const double abs_tol = spec.value("abs", 0.0);
      const double rel_tol = spec.value("rel", 0.0);
      CHECK(std::abs(got->get<double>() - value) <= abs_tol + rel_tol * std::abs(value));
      ++checked;
    }
  }
  CHECK(checked > 0);
}
