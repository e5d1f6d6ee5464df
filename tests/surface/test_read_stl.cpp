#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "reader_test_support.hpp"
#include "shapes/shapes.hpp"
#include "surface/read_stl.hpp"

using namespace octometric;
using surface::read_stl;
using surface::write_stl_binary;
using testing::MessageContains;
using testing::ScratchDir;

namespace {

std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void put_u32_le(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out += static_cast<char>((v >> (8 * i)) & 0xff);
}
void put_f32_le(std::string& out, float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  put_u32_le(out, u);
}

float get_f32_le(const std::string& bytes, std::size_t at) {
  std::uint32_t u = 0;
  for (int i = 0; i < 4; ++i)
    u |= std::uint32_t(static_cast<unsigned char>(bytes[at + i])) << (8 * i);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

// Binary STL with the given 80-byte header prefix and triangles (9 floats each).
std::string binary_stl(const std::string& header, const std::vector<std::vector<float>>& tris) {
  std::string out = header;
  out.resize(80, '\0');
  put_u32_le(out, static_cast<std::uint32_t>(tris.size()));
  for (const auto& t : tris) {
    for (int k = 0; k < 3; ++k) put_f32_le(out, 0.0f);
    for (const float x : t) put_f32_le(out, x);
    out += std::string(2, '\0');
  }
  return out;
}

const std::string two_facets =
    "solid two\n"
    "  facet normal 0 0 1\n"
    "    outer loop\n"
    "      vertex 0 0 0\n"
    "      vertex 1 0 0\n"
    "      vertex 0 1 0\n"
    "    endloop\n"
    "  endfacet\n"
    "  facet normal 0 0 -1\n"
    "    outer loop\n"
    "      vertex 0.5 -2.25 1e1\n"
    "      vertex +3 4 5\n"
    "      vertex -1.5E-1 6 7\n"
    "    endloop\n"
    "  endfacet\n"
    "endsolid two\n";

}  // namespace

TEST_CASE("read_stl: binary round trip of an icosphere gives three fresh corners per triangle") {
  ScratchDir dir("read_stl");
  const auto sphere = shapes::icosphere(1.5, 2, Vec3(0.25, -1, 2));
  const auto path = dir / "sphere.stl";
  write_stl_binary(path, sphere);
  REQUIRE(std::filesystem::file_size(path) == 84 + 50 * std::uintmax_t(sphere.num_triangles()));

  const auto m = read_stl(path);
  REQUIRE(m.num_triangles() == sphere.num_triangles());
  REQUIRE(m.num_vertices() == 3 * sphere.num_triangles());
  for (Index t = 0; t < m.num_triangles(); ++t) {
    for (int c = 0; c < 3; ++c) {
      CHECK(m.F(t, c) == 3 * t + c);
      for (int k = 0; k < 3; ++k) CHECK(m.V(3 * t + c, k) == double(float(sphere.corner(t, c)(k))));
    }
  }
}

TEST_CASE("read_stl: write_stl_binary stores outward unit normals") {
  ScratchDir dir("read_stl");
  const auto sphere = shapes::icosphere(1.0, 1);
  const auto path = dir / "normals.stl";
  write_stl_binary(path, sphere);
  const std::string bytes = read_bytes(path);
  REQUIRE(bytes.compare(0, 5, "solid") != 0);
  for (Index t = 0; t < sphere.num_triangles(); ++t) {
    float n[3];
    for (int k = 0; k < 3; ++k) n[k] = get_f32_le(bytes, 84 + 50 * std::size_t(t) + 4 * k);
    const Vec3 normal(n[0], n[1], n[2]);
    const Vec3 centre = (sphere.corner(t, 0) + sphere.corner(t, 1) + sphere.corner(t, 2)) / 3;
    CHECK(normal.norm() == Approx(1.0).epsilon(1e-6));
    CHECK(normal.dot(centre.normalized()) > 0.9);
  }
}

TEST_CASE("read_stl: ASCII facets give exact vertices") {
  ScratchDir dir("read_stl");
  const auto m = read_stl(dir.write("two.stl", two_facets));
  REQUIRE(m.num_triangles() == 2);
  REQUIRE(m.num_vertices() == 6);
  Points expected(6, 3);
  expected << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0.5, -2.25, 10, 3, 4, 5, -0.15, 6, 7;
  CHECK(m.V == expected);
  Triangles f(2, 3);
  f << 0, 1, 2, 3, 4, 5;
  CHECK(m.F == f);
}

TEST_CASE("read_stl: ASCII keywords in any case, several solids, CRLF, NaN normals, polygons") {
  ScratchDir dir("read_stl");
  const std::string text =
      "SOLID part1\r\n"
      "FACET NORMAL nan nan nan\r\n"
      "OUTER LOOP\r\n"
      "VERTEX 0 0 0\r\nVERTEX 1 0 0\r\nVERTEX 1 1 0\r\nVERTEX 0 1 0\r\n"
      "ENDLOOP\r\nENDFACET\r\n"
      "ENDSOLID part1\r\n"
      "solid\n"
      "facet normal 0 0 0 outer loop vertex 2 2 2 vertex 3 2 2 vertex 2 3 2 endloop endfacet\n"
      "endsolid";
  const auto m = read_stl(dir.write("multi.stl", text));
  // The quad is fanned into two triangles with fresh corners each.
  REQUIRE(m.num_triangles() == 3);
  REQUIRE(m.num_vertices() == 9);
  Points expected(9, 3);
  expected << 0, 0, 0, 1, 0, 0, 1, 1, 0,  //
      0, 0, 0, 1, 1, 0, 0, 1, 0,          //
      2, 2, 2, 3, 2, 2, 2, 3, 2;
  CHECK(m.V == expected);
  for (Index t = 0; t < 3; ++t)
    for (int c = 0; c < 3; ++c) CHECK(m.F(t, c) == 3 * t + c);
}

TEST_CASE("read_stl: a binary file whose header starts with 'solid' reads as binary") {
  ScratchDir dir("read_stl");
  std::string header = "solid binary but pretending";
  header.resize(80, ' ');  // padded with spaces, like some CAD exporters do
  const auto m = read_stl(
      dir.write("solid_binary.stl",
                binary_stl(header, {{0, 0, 0, 1, 0, 0, 0, 1, 0}, {1, 2, 3, 4, 5, 6, 7, 8, 9.5}})));
  REQUIRE(m.num_triangles() == 2);
  Points expected(6, 3);
  expected << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9.5;
  CHECK(m.V == expected);
}

TEST_CASE("read_stl: zero triangles is not a reader error") {
  ScratchDir dir("read_stl");
  const auto a = read_stl(dir.write("empty_ascii.stl", "solid nothing\nendsolid nothing\n"));
  CHECK(a.num_triangles() == 0);
  CHECK(a.num_vertices() == 0);
  const auto b = read_stl(dir.write("empty_binary.stl", binary_stl("empty", {})));
  CHECK(b.num_triangles() == 0);
  CHECK(b.num_vertices() == 0);
}

TEST_CASE("read_stl: truncated binary STL") {
  ScratchDir dir("read_stl");
  const auto path = dir / "whole.stl";
  write_stl_binary(path, shapes::icosphere(1.0, 1));  // 80 triangles, 4084 bytes
  std::string bytes = read_bytes(path);
  bytes.resize(bytes.size() - 30);
  const auto cut = dir.write("cut.stl", bytes);
  REQUIRE_THROWS_MATCHES(read_stl(cut), BadInput,
                         MessageContains({cut.string() + ": ",
                                          "binary STL declares 80 triangles (expects 4084 bytes) "
                                          "but file has 4054 bytes",
                                          "truncated"}));
}

TEST_CASE("read_stl: binary triangle count that disagrees with the size") {
  ScratchDir dir("read_stl");
  std::string bytes =
      binary_stl("mesh", {{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, 1, 1, 0, 1, 0, 1, 1}});
  SECTION("count too small") {
    bytes[80] = 1;
    const auto p = dir.write("count1.stl", bytes);
    REQUIRE_THROWS_MATCHES(
        read_stl(p), BadInput,
        MessageContains({p.string(), "declares 1 triangles (expects 134 bytes) but file has 184"}));
  }
  SECTION("a billion triangles declared: refused without allocating") {
    std::string count;
    put_u32_le(count, 1000000000);
    bytes.replace(80, 4, count);
    const auto p = dir.write("billion.stl", bytes);
    REQUIRE_THROWS_MATCHES(
        read_stl(p), BadInput,
        MessageContains({p.string(), "declares 1000000000 triangles (expects 50000000084 bytes)"}));
  }
  SECTION("header starting with 'solid', padded with NULs") {
    std::memcpy(bytes.data(), "solid", 5);
    bytes[80] = 7;
    const auto p = dir.write("solid_count.stl", bytes);
    REQUIRE_THROWS_MATCHES(read_stl(p), BadInput,
                           MessageContains({p.string(), "binary STL declares 7 triangles"}));
  }
}

TEST_CASE("read_stl: ASCII garbage tokens name the line and the token") {
  ScratchDir dir("read_stl");
  std::string text = two_facets;
  text.replace(text.find("vertex 1 0 0"), 12, "vertex 1 abc 0");
  const auto p = dir.write("garbage.stl", text);
  REQUIRE_THROWS_MATCHES(
      read_stl(p), BadInput,
      MessageContains({p.string() + ": line 5: expected a number after 'vertex', found 'abc'"}));

  text = two_facets;
  text.replace(text.find("outer loop"), 10, "outer lop");
  const auto q = dir.write("keyword.stl", text);
  REQUIRE_THROWS_MATCHES(read_stl(q), BadInput,
                         MessageContains({q.string() + ": line 3:", "expected 'loop'", "'lop'"}));

  // Control bytes in a token are shown escaped and the message stays on one line.
  text = two_facets;
  text.replace(text.rfind("endfacet"), 8, std::string("end\x01\n\x02", 6));
  const auto r = dir.write("control.stl", text);
  REQUIRE_THROWS_MATCHES(read_stl(r), BadInput,
                         MessageContains({r.string(), "line 15", "'end\\x01'"}));
}

TEST_CASE("read_stl: NaN and infinite coordinates") {
  ScratchDir dir("read_stl");
  for (const std::string bad : {"nan", "NaN", "inf", "-Infinity", "1e999"}) {
    std::string text = two_facets;
    text.replace(text.find("vertex +3 4 5"), 13, "vertex +3 " + bad + " 5");
    const auto p = dir.write("nan.stl", text);
    REQUIRE_THROWS_MATCHES(read_stl(p), BadInput,
                           MessageContains({p.string() + ": line 12:", "NaN or infinite"}));
  }
  std::string bytes = binary_stl("x", {{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, 1, 1, 0, 1, 0, 1, 1}});
  std::string nan;
  put_f32_le(nan, std::numeric_limits<float>::quiet_NaN());
  bytes.replace(84 + 50 + 12 + 4 * 4, 4, nan);  // triangle 1, corner 1, y
  const auto p = dir.write("nan_binary.stl", bytes);
  REQUIRE_THROWS_MATCHES(read_stl(p), BadInput,
                         MessageContains({p.string() + ": byte offset 162:", "triangle 1 corner 1",
                                          "NaN or infinite"}));
}

TEST_CASE("read_stl: truncated ASCII STL, empty and unrecognisable files") {
  ScratchDir dir("read_stl");
  const std::string cut = two_facets.substr(0, two_facets.find("endloop\n  endfacet\nendsolid"));
  const auto a = dir.write("cut_facet.stl", cut);
  REQUIRE_THROWS_MATCHES(read_stl(a), BadInput,
                         MessageContains({a.string(), "line 14", "found end of file"}));
  const auto b = dir.write("no_endsolid.stl", two_facets.substr(0, two_facets.find("endsolid")));
  REQUIRE_THROWS_MATCHES(read_stl(b), BadInput,
                         MessageContains({b.string(), "file ends before 'endsolid'"}));
  const auto c = dir.write("empty.stl", "");
  REQUIRE_THROWS_MATCHES(read_stl(c), BadInput, MessageContains({c.string(), "empty file"}));
  const auto d = dir.write("short.stl", std::string("\x00\x01\x02garbage", 10));
  REQUIRE_THROWS_MATCHES(read_stl(d), BadInput,
                         MessageContains({d.string(), "too short for a binary STL"}));
  const auto e = dir.write("two_corners.stl",
                           "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                           "endloop\nendfacet\nendsolid s\n");
  REQUIRE_THROWS_MATCHES(read_stl(e), BadInput,
                         MessageContains({e.string(), "line 6", "facet with 2 vertices"}));
  REQUIRE_THROWS_MATCHES(read_stl(dir / "missing.stl"), BadInput,
                         MessageContains({"missing.stl", "no such file"}));
}
