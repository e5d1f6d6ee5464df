// Medit .mesh / .sol: write → read gives back the same vertices, tets, references, sizes
// and metrics bit for bit; the reader takes the sections MMG adds and comments, and
// refuses malformed files with BadInput naming the file and the line.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/medit.hpp"
#include "temp_dir.hpp"

using namespace octometric;
using Catch::Matchers::Contains;
using octometric::testing::TempDir;

namespace {

void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

// Awkward doubles: thirds, tiny and huge magnitudes, negative zero, subnormal-adjacent.
std::vector<Vec3> random_points(size_t n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Vec3> p;
  for (size_t i = 0; i < n; ++i) p.emplace_back(u(rng) / 3, u(rng) * 1e-9, u(rng) * 1e7);
  p.emplace_back(-0.0, 1e-300, 1.0 / 3);
  return p;
}

}  // namespace

TEST_CASE("medit: .mesh and .sol round trip exactly") {
  TempDir dir("io-medit");
  std::mt19937_64 rng(7);
  const auto V = random_points(40, rng);
  std::vector<std::array<Index, 4>> T;
  std::vector<int> refs;
  std::uniform_int_distribution<Index> pick(0, Index(V.size()) - 1);
  for (int t = 0; t < 25; ++t) {
    T.push_back({pick(rng), pick(rng), pick(rng), pick(rng)});
    refs.push_back(t % 3 + 1);
  }
  io::write_medit_mesh(dir / "a.mesh", V, T, refs);
  const auto back = io::read_medit_mesh(dir / "a.mesh");
  CHECK(back.vertices == V);
  CHECK(back.tets == T);
  CHECK(back.tet_refs == refs);
  CHECK(back.vertex_refs == std::vector<int>(V.size(), 0));
  CHECK(std::signbit(back.vertices.back().x()));  // -0 survives

  std::vector<metric::Metric> M;
  std::vector<double> h;
  std::uniform_real_distribution<double> u(0, 1);
  for (size_t i = 0; i < V.size(); ++i) {
    const Mat3 R =
        Eigen::AngleAxisd(u(rng) * 6, Vec3(u(rng), u(rng), 1).normalized()).toRotationMatrix();
    M.push_back(metric::Metric::from_sizes(R, 1e-3 + u(rng), 0.5 / 3, 10 * u(rng) + 1e-3));
    h.push_back(M.back().h_min());
  }
  io::write_medit_sol(dir / "a.sol", std::span<const metric::Metric>(M));
  const auto sol = io::read_medit_sol(dir / "a.sol");
  CHECK(sol.sizes.empty());
  CHECK(sol.metrics == M);
  io::write_medit_sol(dir / "h.sol", std::span<const double>(h));
  const auto hs = io::read_medit_sol(dir / "h.sol");
  CHECK(hs.metrics.empty());
  CHECK(hs.sizes == h);
}

TEST_CASE("medit: the .sol tensor is in MMG's order m11 m12 m22 m13 m23 m33") {
  TempDir dir("io-medit-order");
  metric::Metric m;
  m.m = {1, 2, 3, 0.1, 0.2, 0.3};  // xx yy zz xy yz xz
  io::write_medit_sol(dir / "o.sol", std::span<const metric::Metric>(&m, 1));
  std::ifstream in(dir / "o.sol");
  std::string w;
  std::vector<std::string> words;
  while (in >> w) words.push_back(w);
  const std::vector<std::string> expected = {"MeshVersionFormatted",
                                             "2",
                                             "Dimension",
                                             "3",
                                             "SolAtVertices",
                                             "1",
                                             "1",
                                             "3",
                                             "1",
                                             "0.1",
                                             "2",
                                             "0.3",
                                             "0.2",
                                             "3",
                                             "End"};
  CHECK(words == expected);
}

TEST_CASE("medit: the reader skips MMG's other sections and comments") {
  TempDir dir("io-medit-mmg");
  write_text(dir / "m.mesh",
             "# written by hand\nMeshVersionFormatted 2\n\nDimension\n3\nVertices\n4\n"
             "0 0 0 1\n1 0 0 1\n0 1 0 2\n0 0 1 2\nCorners 1 1\nTriangles 1\n1 2 3 7\n"
             "Edges\n1\n1 2 0\nRequiredVertices 2 1 2\nTetrahedra 1\n1 2 3 4 5 # a tet\n"
             "Normals 1 0 0 1\nNormalAtVertices 1 1 1\nEnd\n");
  const auto m = io::read_medit_mesh(dir / "m.mesh");
  REQUIRE(m.vertices.size() == 4);
  CHECK(m.vertices[3] == Vec3(0, 0, 1));
  CHECK(m.vertex_refs == std::vector<int>{1, 1, 2, 2});
  REQUIRE(m.tets.size() == 1);
  CHECK(m.tets[0] == std::array<Index, 4>{0, 1, 2, 3});
  CHECK(m.tet_refs == std::vector<int>{5});
}

TEST_CASE("medit: malformed files are BadInput naming the file and the line") {
  TempDir dir("io-medit-bad");
  const std::string head = "MeshVersionFormatted 2\nDimension 3\n";
  struct Bad {
    const char* what;
    std::string text;
    const char* where;  // file:line expected in the message
    const char* message;
  };
  const std::vector<Bad> meshes = {
      {"no header", "Dimension 3\nVertices 0\nEnd\n", ":1:", "MeshVersionFormatted"},
      {"2D", "MeshVersionFormatted 2\nDimension 2\n", ":2:", "dimension 2"},
      {"letter for a coordinate", head + "Vertices 2\n0 0 0 0\n0 x 0 0\n", ":5:", "'x'"},
      {"NaN coordinate", head + "Vertices 1\n0 nan 0 0\n", ":4:", "not finite"},
      {"truncated", head + "Vertices 2\n0 0 0 0\n0 0\n", ":6:", "end of file"},
      {"huge count", head + "Vertices 999999999999\n0 0 0 0\n", ":3:", "more than the file"},
      {"negative count", head + "Vertices -1\n", ":3:", "negative"},
      {"index 0", head + "Vertices 1\n0 0 0 0\nTetrahedra 1\n1 1 0 1 0\n", ":6:", "vertex index 0"},
      {"index too large", head + "Vertices 1\n0 0 0 0\nTetrahedra 1\n1 1 2 1 0\n",
       ":6:", "vertex index 2"},
      {"unknown keyword", head + "Vertices 0\nPolyhedra 3\n", ":4:", "'Polyhedra'"},
      {"no vertices", head + "End\n", ":3:", "no 'Vertices'"},
  };
  for (const auto& b : meshes) {
    INFO(b.what);
    const auto p = dir / "bad.mesh";
    write_text(p, b.text);
    CHECK_THROWS_MATCHES(io::read_medit_mesh(p), BadInput,
                         Catch::Matchers::Predicate<std::exception>(
                             [&](const std::exception& e) {
                               const std::string m = e.what();
                               return m.find(p.string() + b.where) != std::string::npos &&
                                      m.find(b.message) != std::string::npos;
                             },
                             std::string("names ") + b.where + " and " + b.message));
  }
  const std::vector<Bad> sols = {
      {"two fields", head + "SolAtVertices 1\n2 1 1\n1 1\n", ":4:", "2 fields"},
      {"vector type", head + "SolAtVertices 1\n1 2\n1 1 1\n", ":4:", "field type 2"},
      {"short tensor", head + "SolAtVertices 1\n1 3\n1 0 1 0 0\nEnd\n", ":6:", "tensor"},
      {"no SolAtVertices", head + "SolAtTriangles 1\n1 1\n1\n", ":3:", "SolAtVertices"},
  };
  for (const auto& b : sols) {
    INFO(b.what);
    const auto p = dir / "bad.sol";
    write_text(p, b.text);
    CHECK_THROWS_MATCHES(io::read_medit_sol(p), BadInput,
                         Catch::Matchers::Predicate<std::exception>(
                             [&](const std::exception& e) {
                               const std::string m = e.what();
                               return m.find(p.string() + b.where) != std::string::npos &&
                                      m.find(b.message) != std::string::npos;
                             },
                             std::string("names ") + b.where + " and " + b.message));
  }
  CHECK_THROWS_AS(io::read_medit_mesh(dir / "missing.mesh"), BadInput);
}

TEST_CASE("medit: bad ids or reference counts are refused before anything is written") {
  TempDir dir("io-medit-ids");
  const std::vector<Vec3> V = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  const std::vector<std::array<Index, 4>> T = {{0, 1, 2, 4}};
  CHECK_THROWS_AS(io::write_medit_mesh(dir / "x.mesh", V, T), InternalError);
  const std::vector<std::array<Index, 4>> ok = {{0, 1, 2, 3}};
  const std::vector<int> refs = {1, 2};
  CHECK_THROWS_AS(io::write_medit_mesh(dir / "x.mesh", V, ok, refs), InternalError);
  CHECK(std::filesystem::is_empty(dir.path()));
}
