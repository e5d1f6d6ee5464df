// Zhu's size-function options: defaults off, validation naming the keys, the
// sizing.fixed strings and points files.
#include <catch2/catch.hpp>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "sizing/zhu_options.hpp"
#include "temp_dir.hpp"

using namespace octometric;
using namespace octometric::sizing;
using Catch::Matchers::Contains;

TEST_CASE("zhu options: all off by default, valid") {
  const ZhuOptions o;
  CHECK_FALSE(o.any());
  CHECK_NOTHROW(o.validate());
  CHECK(o.proximity_side == ProximitySide::inside);
  CHECK(o.growth_law == GrowthLaw::zhu_loop);  // the paper's §4.2 loop
}

TEST_CASE("zhu options: out-of-range values name their key") {
  auto fails = [](auto change, const std::string& key) {
    ZhuOptions o;
    change(o);
    CHECK_THROWS_WITH(o.validate(), Contains("sizing." + key));
    CHECK_THROWS_AS(o.validate(), BadOption);
  };
  fails([](ZhuOptions& o) { o.fixed_growth = 0.9; }, "fixed-growth");
  fails([](ZhuOptions& o) { o.fixed_limit = -1; }, "fixed-limit");
  fails([](ZhuOptions& o) { o.curvature_angle = 0; }, "curvature-angle");
  fails([](ZhuOptions& o) { o.curvature_angle = 4; }, "curvature-angle");
  fails([](ZhuOptions& o) { o.curvature_growth = std::nan(""); }, "curvature-growth");
  fails([](ZhuOptions& o) { o.curvature_limit = std::nan(""); }, "curvature-limit");
  fails([](ZhuOptions& o) { o.proximity_cells = 0; }, "proximity-cells");
  fails([](ZhuOptions& o) { o.proximity_growth = 0.5; }, "proximity-growth");
  fails([](ZhuOptions& o) { o.proximity_limit = -2; }, "proximity-limit");
  fails([](ZhuOptions& o) { o.fixed = {"patch:1:0.1", "cube:1:2"}; }, "fixed");
  CHECK_THROWS_WITH(parse_proximity_side("across"), Contains("sizing.proximity-side"));
  CHECK(parse_proximity_side("both") == ProximitySide::both);
}

TEST_CASE("zhu options: sizing.fixed strings") {
  const auto p = parse_fixed_size("patch:3,5:0.05");
  CHECK(p.kind == FixedSize::Kind::patches);
  CHECK(p.patches == std::vector<Index>{3, 5});
  CHECK(p.size == 0.05);
  const auto b = parse_fixed_size("box:0,1,2,3,4.5,6:0.1");
  CHECK(b.kind == FixedSize::Kind::box);
  CHECK(b.box.min == Vec3(0, 1, 2));
  CHECK(b.box.max == Vec3(3, 4.5, 6));
  CHECK(b.size == 0.1);
  const auto q = parse_fixed_size("points:C:/dir/p.txt:0.02");  // the size after the last ':'
  CHECK(q.kind == FixedSize::Kind::points);
  CHECK(q.file == "C:/dir/p.txt");
  CHECK(q.size == 0.02);
  for (const char* bad :
       {"patch:3", "patch::0.1", "patch:1,x:0.1", "patch:-1:0.1", "patch:1.5:0.1", "patch:1:0",
        "patch:1:-0.1", "patch:1:abc", "box:0,0,0,1,1:0.1", "box:1,0,0,0,1,1:0.1",
        "box:0,0,0,1,1,q:0.1", "points::0.1", "sphere:1:0.1", "", "0.1"}) {
    INFO(bad);
    CHECK_THROWS_AS(parse_fixed_size(bad), BadOption);
    CHECK_THROWS_WITH(parse_fixed_size(bad), Contains("sizing.fixed"));
  }
}

TEST_CASE("zhu options: points files, errors naming file and line") {
  testing::TempDir dir("zhu_points");
  const auto good = (dir.path() / "good.txt").string();
  std::ofstream(good) << "# sources\n1 2 3\n\n  4.5 -1 0  # a comment\n";
  const auto points = read_points_file(good);
  REQUIRE(points.size() == 2);
  CHECK(points[1] == Vec3(4.5, -1, 0));
  const auto bad = (dir.path() / "bad.txt").string();
  std::ofstream(bad) << "1 2 3\n1 2\n";
  CHECK_THROWS_AS(read_points_file(bad), BadInput);
  CHECK_THROWS_WITH(read_points_file(bad), Contains("bad.txt:2"));
  std::ofstream(bad) << "1 2 3\n1 2 z\n";
  CHECK_THROWS_WITH(read_points_file(bad), Contains("bad.txt:2") && Contains("'z'"));
  CHECK_THROWS_AS(read_points_file((dir.path() / "missing.txt").string()), BadInput);
}
