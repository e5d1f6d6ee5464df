#include <catch2/catch.hpp>
#include <string>

#include "core/error.hpp"
#include "reader_test_support.hpp"
#include "surface/read_off.hpp"

using namespace octometric;
using surface::read_off;
using testing::MessageContains;
using testing::ScratchDir;

namespace {

// A square pyramid: 5 vertices, a quad base (fanned) and 4 triangles.
const std::string pyramid =
    "OFF\n"
    "# a square pyramid\n"
    "5 5 8\n"
    "0 0 0\n"
    "1 0 0\n"
    "1 1 0   # comment after a vertex\n"
    "0 1 0\n"
    "0.5 0.5 1.25e0\n"
    "4 3 2 1 0\n"
    "3 0 1 4\n"
    "3 1 2 4 255 0 0\n"  // a face colour
    "3 2 3 4 0.5 0.5 0.5 1\n"
    "3 3 0 4\n";

Points pyramid_vertices() {
  Points v(5, 3);
  v << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5, 0.5, 1.25;
  return v;
}
Triangles pyramid_triangles() {
  Triangles f(6, 3);
  f << 3, 2, 1, 3, 1, 0, 0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4;
  return f;
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  s.replace(s.find(from), from.size(), to);
  return s;
}

}  // namespace

TEST_CASE("read_off: plain OFF with comments, face colours and a fanned quad") {
  ScratchDir dir("read_off");
  const auto m = read_off(dir.write("pyramid.off", pyramid));
  CHECK(m.V == pyramid_vertices());
  CHECK(m.F == pyramid_triangles());
}

TEST_CASE("read_off: header variants") {
  ScratchDir dir("read_off");
  SECTION("counts on the header line, CRLF") {
    std::string s;
    for (const char c : replace(pyramid, "OFF\n# a square pyramid\n5 5 8\n", "OFF 5 5 0\n")) {
      if (c == '\n') s += '\r';
      s += c;
    }
    const auto m = read_off(dir.write("one_line.off", s));
    CHECK(m.V == pyramid_vertices());
    CHECK(m.F == pyramid_triangles());
  }
  SECTION("no header word") {
    const auto m = read_off(dir.write("headerless.off", replace(pyramid, "OFF\n", "")));
    CHECK(m.F == pyramid_triangles());
  }
  SECTION("COFF and NOFF: extra values per vertex are skipped") {
    const std::string coff =
        "COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n3 0 1 2\n";
    const auto c = read_off(dir.write("c.off", coff));
    REQUIRE(c.num_vertices() == 3);
    CHECK(c.V(1, 0) == 1.0);
    CHECK(c.V(2, 1) == 1.0);
    CHECK(c.num_triangles() == 1);
    const std::string noff = "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n";
    CHECK(read_off(dir.write("n.off", noff)).V == c.V);
  }
  SECTION("zero faces is not a reader error") {
    const auto m = read_off(dir.write("no_faces.off", "OFF\n2 0 0\n0 0 0\n1 1 1"));
    CHECK(m.num_vertices() == 2);
    CHECK(m.num_triangles() == 0);
  }
  SECTION("unsupported variants are refused") {
    const auto p = dir.write("binary.off", "OFF BINARY\n");
    REQUIRE_THROWS_MATCHES(read_off(p), BadInput, MessageContains({p.string(), "binary OFF"}));
    const auto q = dir.write("four.off", "4OFF\n1 0 0\n0 0 0 1\n");
    REQUIRE_THROWS_MATCHES(read_off(q), BadInput, MessageContains({q.string(), "line 1:", "4OFF"}));
  }
}

TEST_CASE("read_off: counts of 10^12 are refused before allocating") {
  ScratchDir dir("read_off");
  const auto p = dir.write("huge_v.off", replace(pyramid, "5 5 8", "1000000000000 5 8"));
  REQUIRE_THROWS_MATCHES(read_off(p), BadInput,
                         MessageContains({p.string() + ": line 3:",
                                          "declares 1000000000000 vertices", "bytes follow"}));
  const auto q = dir.write("huge_f.off", replace(pyramid, "5 5 8", "5 1000000000000 8"));
  REQUIRE_THROWS_MATCHES(read_off(q), BadInput,
                         MessageContains({q.string() + ": line 3:", "1000000000000 faces"}));
  const auto r = dir.write("negative.off", replace(pyramid, "5 5 8", "-5 5 8"));
  REQUIRE_THROWS_MATCHES(read_off(r), BadInput,
                         MessageContains({r.string() + ": line 3:", "'-5'"}));
}

TEST_CASE("read_off: truncated files") {
  ScratchDir dir("read_off");
  const auto p = dir.write("few_vertices.off",
                           "OFF\n5 0 0\n0.0 0.0 0.0\n1.0 0.0 0.0\n1.0 1.0 0.0\n0.0 1.0 0.0\n");
  REQUIRE_THROWS_MATCHES(read_off(p), BadInput,
                         MessageContains({p.string(), "after 4 of 5 vertices", "truncated"}));
  const auto q = dir.write("few_faces.off", pyramid.substr(0, pyramid.find("3 3 0 4")));
  REQUIRE_THROWS_MATCHES(read_off(q), BadInput,
                         MessageContains({q.string(), "after 4 of 5 faces", "truncated"}));
  const auto r = dir.write("short_face.off", replace(pyramid, "3 0 1 4\n", "3 0 1\n"));
  REQUIRE_THROWS_MATCHES(read_off(r), BadInput,
                         MessageContains({r.string() + ": line 10:", "found end of line"}));
  const auto s = dir.write("short_vertex.off", replace(pyramid, "1 0 0\n", "1 0\n"));
  REQUIRE_THROWS_MATCHES(read_off(s), BadInput,
                         MessageContains({s.string() + ": line 5:", "vertex 1", "end of line"}));
  const auto e = dir.write("empty.off", "");
  REQUIRE_THROWS_MATCHES(read_off(e), BadInput, MessageContains({e.string(), "empty file"}));
  const auto c = dir.write("comments.off", "# nothing but\n# comments\n");
  REQUIRE_THROWS_MATCHES(read_off(c), BadInput, MessageContains({c.string(), "no OFF header"}));
}

TEST_CASE("read_off: out-of-range indices, garbage, NaN and infinite coordinates") {
  ScratchDir dir("read_off");
  const auto a = dir.write("past.off", replace(pyramid, "3 3 0 4", "3 3 0 5"));
  REQUIRE_THROWS_MATCHES(
      read_off(a), BadInput,
      MessageContains({a.string() + ": line 13:", "refers to vertex 5", "5 vertices"}));
  const auto b = dir.write("negative.off", replace(pyramid, "3 0 1 4", "3 0 -1 4"));
  REQUIRE_THROWS_MATCHES(read_off(b), BadInput,
                         MessageContains({b.string() + ": line 10:", "vertex -1"}));
  const auto c = dir.write("garbage.off", replace(pyramid, "0 1 0\n", "0 x1 0\n"));
  REQUIRE_THROWS_MATCHES(read_off(c), BadInput,
                         MessageContains({c.string() + ": line 7:", "'x1'"}));
  const auto d = dir.write("garbage_face.off", replace(pyramid, "3 0 1 4", "three 0 1 4"));
  REQUIRE_THROWS_MATCHES(read_off(d), BadInput,
                         MessageContains({d.string() + ": line 10:", "'three'"}));
  const auto e = dir.write("two.off", replace(pyramid, "3 0 1 4", "2 0 1"));
  REQUIRE_THROWS_MATCHES(read_off(e), BadInput,
                         MessageContains({e.string() + ": line 10:", "2 vertices"}));
  for (const std::string bad : {"nan", "inf", "-INFINITY", "1e999"}) {
    const auto f = dir.write("nan.off", replace(pyramid, "1 1 0   #", "1 " + bad + " 0 #"));
    REQUIRE_THROWS_MATCHES(
        read_off(f), BadInput,
        MessageContains({f.string() + ": line 6:", "vertex 2", "NaN or infinite"}));
  }
}
