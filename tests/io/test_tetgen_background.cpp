// write_tetgen_background: the three files in TetGen 1.5's formats (headers, 1-based
// numbering, one size per point in point order), values exact; a bad size refused before
// any file appears.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/write_tetgen_background.hpp"
#include "temp_dir.hpp"

using namespace octometric;
using octometric::testing::TempDir;

namespace {

// Two tets sharing the face 1 2 3 (5 nodes).
octree::TetMesh two_tets() {
  octree::TetMesh m;
  m.nodes = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1.0 / 3, 1, 1)};
  m.tets = {{0, 1, 2, 3}, {1, 2, 3, 4}};
  m.tet_leaf = {0, 0};
  return m;
}

std::vector<double> numbers(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::vector<double> v;
  for (double x; in >> x;) v.push_back(x);
  CHECK(in.eof());  // every token was a number
  return v;
}

}  // namespace

TEST_CASE("write_tetgen_background: .b.node, .b.ele and .b.mtr") {
  TempDir dir("io-tetgen");
  const auto mesh = two_tets();
  const std::vector<double> h = {0.1, 0.2, 1.0 / 7, 0.4, 5e-5};
  const auto base = dir / "part";
  io::write_tetgen_background(base, mesh, h);

  const auto node = numbers(dir / "part.b.node");
  REQUIRE(node.size() == 4 + 5 * 4);
  CHECK(std::vector<double>(node.begin(), node.begin() + 4) == std::vector<double>{5, 3, 0, 0});
  for (size_t i = 0; i < 5; ++i) {
    CHECK(node[4 + 4 * i] == double(i + 1));
    for (int d = 0; d < 3; ++d) CHECK(node[4 + 4 * i + 1 + size_t(d)] == mesh.nodes[i][d]);
  }

  const auto ele = numbers(dir / "part.b.ele");
  REQUIRE(ele.size() == 3 + 2 * 5);
  CHECK(std::vector<double>(ele.begin(), ele.begin() + 3) == std::vector<double>{2, 4, 0});
  for (size_t t = 0; t < 2; ++t) {
    CHECK(ele[3 + 5 * t] == double(t + 1));
    for (int c = 0; c < 4; ++c)
      CHECK(ele[3 + 5 * t + 1 + size_t(c)] == mesh.tets[t][size_t(c)] + 1);
  }

  const auto mtr = numbers(dir / "part.b.mtr");
  REQUIRE(mtr.size() == 2 + 5);
  CHECK(mtr[0] == 5);
  CHECK(mtr[1] == 1);
  CHECK(std::vector<double>(mtr.begin() + 2, mtr.end()) == h);
}

TEST_CASE("write_tetgen_background: bad sizes or ids leave no file") {
  TempDir dir("io-tetgen-bad");
  auto mesh = two_tets();
  const auto base = dir / "part";
  CHECK_THROWS_AS(io::write_tetgen_background(base, mesh, std::vector<double>(4, 1.0)),
                  InternalError);
  CHECK_THROWS_AS(io::write_tetgen_background(base, mesh, std::vector<double>{1, 1, 0, 1, 1}),
                  InternalError);
  CHECK_THROWS_AS(
      io::write_tetgen_background(
          base, mesh, std::vector<double>{1, 1, std::numeric_limits<double>::infinity(), 1, 1}),
      InternalError);
  mesh.tets[1][3] = 5;
  CHECK_THROWS_AS(io::write_tetgen_background(base, mesh, std::vector<double>(5, 1.0)),
                  InternalError);
  CHECK(std::filesystem::is_empty(dir.path()));
}
