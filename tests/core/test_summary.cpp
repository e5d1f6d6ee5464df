#include <catch2/catch.hpp>
#include <fstream>

#include "core/error.hpp"
#include "core/summary.hpp"
#include "temp_dir.hpp"

using namespace octometric;

TEST_CASE("summary keys nest by dots and write as JSON") {
  Summary s;
  s.set("surface.vertices", 12);
  s.set("surface.triangles", 20);
  s.set("timing.surface_s", 0.5);
  CHECK(s.json()["surface"]["vertices"] == 12);
  CHECK(s.json()["surface"]["triangles"] == 20);
  CHECK(s.at("timing.surface_s").get<double>() == 0.5);
  CHECK(s.contains("surface.vertices"));
  CHECK_FALSE(s.contains("surface.edges"));
  CHECK_THROWS_AS(s.at("nope.nothing"), Error);

  testing::TempDir t("summary");
  s.write(t / "summary.json");
  std::ifstream in(t / "summary.json");
  const auto back = nlohmann::json::parse(in);
  CHECK(back == s.json());
}
