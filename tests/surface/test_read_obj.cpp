#include <catch2/catch.hpp>
#include <string>

#include "core/error.hpp"
#include "reader_test_support.hpp"
#include "surface/read_obj.hpp"

using namespace octometric;
using surface::read_obj;
using testing::MessageContains;
using testing::ScratchDir;

namespace {

const std::string square_and_triangle =
    "# a comment\n"
    "mtllib scene.mtl\n"
    "o thing\n"
    "g group one\n"
    "v 0 0 0\n"
    "v 1 0 0 1.0\n"            // optional w
    "v 1 1 0 0.5 0.5 0.5 1\n"  // w-less colour extension: ignored past z
    "v 0 1 0\n"
    "vt 0 0\n"
    "vt 1 0\n"
    "vn 0 0 1\n"
    "usemtl red\n"
    "s off\n"
    "f 1/1/1 2/2/1 3//1 4\n"  // quad, mixed corner forms: fanned
    "\n"
    "v 0.5 0.5 -2.75e-1   # trailing comment\n"
    "f -5 -4/1 -1\n"  // relative: 1, 2, 5
    "l 1 2\n";

}  // namespace

TEST_CASE("read_obj: vertices, faces of every corner form, fanned polygons") {
  ScratchDir dir("read_obj");
  const auto m = read_obj(dir.write("mixed.obj", square_and_triangle));
  Points v(5, 3);
  v << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5, 0.5, -0.275;
  REQUIRE(m.V == v);
  Triangles f(3, 3);
  f << 0, 1, 2, 0, 2, 3, 0, 1, 4;
  CHECK(m.F == f);
}

TEST_CASE("read_obj: CRLF lines, faces before their vertices, vertices only") {
  ScratchDir dir("read_obj");
  const auto m = read_obj(dir.write("crlf.obj", "f 1 2 3\r\nv 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\n"));
  REQUIRE(m.num_vertices() == 3);
  REQUIRE(m.num_triangles() == 1);
  CHECK(m.F(0, 0) == 0);
  CHECK(m.F(0, 2) == 2);
  CHECK(m.V(2, 1) == 1.0);

  const auto points = read_obj(dir.write("points.obj", "v 1 2 3\nv 4 5 6\n"));
  CHECK(points.num_vertices() == 2);
  CHECK(points.num_triangles() == 0);  // not a reader error: cleanup reports it
}

TEST_CASE("read_obj: face indices out of range") {
  ScratchDir dir("read_obj");
  const std::string verts = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  SECTION("past the last vertex") {
    const auto p = dir.write("past.obj", verts + "f 1 2 3\nf 1 2 4\n");
    REQUIRE_THROWS_MATCHES(
        read_obj(p), BadInput,
        MessageContains({p.string() + ": line 5:", "vertex 4", "only 3 vertices"}));
  }
  SECTION("negative, before the first vertex") {
    const auto p = dir.write("before.obj", verts + "f -1 -2 -4\n");
    REQUIRE_THROWS_MATCHES(
        read_obj(p), BadInput,
        MessageContains({p.string() + ": line 4:", "-4", "before the first vertex"}));
  }
  SECTION("zero") {
    const auto p = dir.write("zero.obj", verts + "f 0 1 2\n");
    REQUIRE_THROWS_MATCHES(read_obj(p), BadInput,
                           MessageContains({p.string() + ": line 4:", "index 0"}));
  }
  SECTION("beyond 64 bits") {
    const auto p = dir.write("huge.obj", verts + "f 1 2 99999999999999999999999\n");
    REQUIRE_THROWS_MATCHES(read_obj(p), BadInput,
                           MessageContains({p.string() + ": line 4:", "expected a vertex index"}));
  }
}

TEST_CASE("read_obj: garbage, NaN and infinite coordinates, short faces, empty file") {
  ScratchDir dir("read_obj");
  const auto a = dir.write("garbage.obj", "v 0 0 0\nv 1 zero 0\n");
  REQUIRE_THROWS_MATCHES(
      read_obj(a), BadInput,
      MessageContains({a.string() + ": line 2:", "expected 3 numbers after 'v', found 'zero'"}));
  const auto b = dir.write("short_v.obj", "v 0 0\nv 1 0 0\n");
  REQUIRE_THROWS_MATCHES(read_obj(b), BadInput,
                         MessageContains({b.string() + ": line 1:", "found end of line"}));
  for (const std::string bad : {"nan", "-inf", "INF", "1e400"}) {
    const auto c = dir.write("nan.obj", "v 0 0 0\n\nv 1 " + bad + " 0\n");
    REQUIRE_THROWS_MATCHES(read_obj(c), BadInput,
                           MessageContains({c.string() + ": line 3:", "NaN or infinite"}));
  }
  const auto d = dir.write("corner.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2/x 3\n");
  REQUIRE_THROWS_MATCHES(read_obj(d), BadInput,
                         MessageContains({d.string() + ": line 4:", "'2/x'"}));
  const auto e = dir.write("two.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n");
  REQUIRE_THROWS_MATCHES(read_obj(e), BadInput,
                         MessageContains({e.string() + ": line 3:", "face with 2 vertices"}));
  const auto f = dir.write("binary.obj", std::string("v 0 0 0\n\x7f\x45LF\x02\x01", 14));
  REQUIRE_THROWS_MATCHES(read_obj(f), BadInput,
                         MessageContains({f.string() + ": line 2:", "expected an OBJ statement"}));
  const auto g = dir.write("empty.obj", "");
  REQUIRE_THROWS_MATCHES(read_obj(g), BadInput, MessageContains({g.string(), "empty file"}));
}
