#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "reader_test_support.hpp"
#include "surface/read_ply.hpp"

using namespace octometric;
using surface::read_ply;
using testing::MessageContains;
using testing::ScratchDir;

namespace {

const double quiet_nan = std::numeric_limits<double>::quiet_NaN();

// Writes PLY bodies value by value in any format; integers and floats of any PLY type,
// in an explicit byte order whatever the host.
class PlyBody {
 public:
  explicit PlyBody(std::string format) : format_(std::move(format)) {}

  void value(double v, const std::string& type) {
    if (format_ == "ascii") {
      if (std::isnan(v)) {
        text_ += "nan ";
      } else if (std::isinf(v)) {
        text_ += v > 0 ? "inf " : "-inf ";
      } else {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.17g ", v);
        text_ += buf;
      }
      return;
    }
    if (type == "float" || type == "float32")
      return bytes(std::bit_cast<std::uint32_t>(float(v)), 4);
    if (type == "double" || type == "float64") return bytes(std::bit_cast<std::uint64_t>(v), 8);
    const auto i = static_cast<std::int64_t>(v);
    if (type == "char" || type == "uchar" || type == "int8" || type == "uint8")
      return bytes(std::uint64_t(i), 1);
    if (type == "short" || type == "ushort" || type == "int16" || type == "uint16")
      return bytes(std::uint64_t(i), 2);
    return bytes(std::uint64_t(i), 4);
  }
  void end_entry() {
    if (format_ == "ascii") text_ += "\n";
  }
  const std::string& str() const { return text_; }

 private:
  void bytes(std::uint64_t u, int n) {
    const bool big = format_ == "binary_big_endian";
    for (int k = 0; k < n; ++k) {
      const int shift = 8 * (big ? n - 1 - k : k);
      text_ += static_cast<char>((u >> shift) & 0xff);
    }
  }
  std::string format_;
  std::string text_;
};

struct PlyLayout {
  std::string format = "ascii";
  std::string xyz_type = "float";
  std::string count_type = "uchar";
  std::string index_type = "int";
  std::string list_name = "vertex_indices";
};

// The square pyramid (quad base + 4 triangles) with extra vertex properties, an unknown
// element between vertices and faces, and extra face properties before and after the
// index list.
const std::vector<std::vector<double>> pyramid_vertices = {
    {0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 1.25}};
const std::vector<std::vector<int>> pyramid_faces = {
    {3, 2, 1, 0}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};

std::string header(const PlyLayout& l, const std::string& n_vertices = "5",
                   const std::string& n_faces = "5") {
  return "ply\nformat " + l.format + " 1.0\ncomment written by test_read_ply\n" +
         "element vertex " + n_vertices + "\nproperty " + l.xyz_type + " x\nproperty " +
         l.xyz_type + " y\nproperty " + l.xyz_type + " z\nproperty float nx\n" +
         "property uchar red\n" + "element edge 2\nproperty int vertex1\nproperty int vertex2\n" +
         "element face " + n_faces + "\nproperty uchar flags\nproperty list " + l.count_type + " " +
         l.index_type + " " + l.list_name + "\nproperty list uchar float texcoord\n" +
         "end_header\n";
}

std::string body(const PlyLayout& l, std::vector<std::vector<double>> verts = pyramid_vertices,
                 std::vector<std::vector<int>> faces = pyramid_faces) {
  PlyBody b(l.format);
  for (const auto& v : verts) {
    for (const double x : v) b.value(x, l.xyz_type);
    b.value(-0.5, "float");
    b.value(200, "uchar");
    b.end_entry();
  }
  for (int e = 0; e < 2; ++e) {
    b.value(e, "int");
    b.value(e + 1, "int");
    b.end_entry();
  }
  for (const auto& f : faces) {
    b.value(7, "uchar");
    b.value(double(f.size()), l.count_type);
    for (const int i : f) b.value(i, l.index_type);
    b.value(2, "uchar");
    b.value(0.25, "float");
    b.value(0.75, "float");
    b.end_entry();
  }
  return b.str();
}

std::string ply(const PlyLayout& l) {
  return header(l) + body(l);
}

void check_pyramid(const surface::TriangleMesh& m) {
  Points v(5, 3);
  v << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5, 0.5, 1.25;
  CHECK(m.V == v);
  Triangles f(6, 3);
  f << 3, 2, 1, 3, 1, 0, 0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4;
  CHECK(m.F == f);
}

}  // namespace

TEST_CASE("read_ply: ascii, binary little and big endian give the exact mesh") {
  ScratchDir dir("read_ply");
  PlyLayout l;
  l.format = GENERATE(as<std::string>{}, "ascii", "binary_little_endian", "binary_big_endian");
  l.xyz_type = GENERATE(as<std::string>{}, "float", "double");
  const auto types = GENERATE(table<std::string, std::string>({{"uchar", "int"},
                                                               {"uint8", "uint32"},
                                                               {"int", "int"},
                                                               {"ushort", "short"},
                                                               {"char", "uint16"}}));
  l.count_type = std::get<0>(types);
  l.index_type = std::get<1>(types);
  l.list_name = GENERATE(as<std::string>{}, "vertex_indices", "vertex_index");
  INFO(l.format << " " << l.xyz_type << " " << l.count_type << " " << l.index_type << " "
                << l.list_name);
  check_pyramid(read_ply(dir.write("pyramid.ply", ply(l))));
}

TEST_CASE("read_ply: CRLF header, no faces, vertices only") {
  ScratchDir dir("read_ply");
  std::string h = header(PlyLayout{});
  std::string crlf;
  for (const char c : h) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  check_pyramid(read_ply(dir.write("crlf.ply", crlf + body(PlyLayout{}))));

  const auto m = read_ply(dir.write(
      "no_faces.ply", header(PlyLayout{}, "5", "0") + body(PlyLayout{}, pyramid_vertices, {})));
  CHECK(m.num_vertices() == 5);
  CHECK(m.num_triangles() == 0);

  const auto p = read_ply(dir.write("points.ply",
                                    "ply\nformat binary_little_endian 1.0\nelement vertex 1\n"
                                    "property double x\nproperty double y\nproperty double z\n"
                                    "end_header\n" +
                                        std::string(24, '\0')));
  CHECK(p.num_vertices() == 1);
  CHECK(p.num_triangles() == 0);
}

TEST_CASE("read_ply: counts of 10^12 are refused before allocating") {
  ScratchDir dir("read_ply");
  for (const std::string format : {"ascii", "binary_little_endian"}) {
    PlyLayout l;
    l.format = format;
    const auto p = dir.write("huge_v.ply", header(l, "1000000000000") + body(l));
    REQUIRE_THROWS_MATCHES(
        read_ply(p), BadInput,
        MessageContains({p.string() + ": line 4:", "'vertex' declares 1000000000000 entries"}));
    const auto q = dir.write("huge_f.ply", header(l, "5", "1000000000000") + body(l));
    REQUIRE_THROWS_MATCHES(
        read_ply(q), BadInput,
        MessageContains({q.string() + ": line 13:", "'face' declares 1000000000000 entries"}));
  }
}

TEST_CASE("read_ply: truncated files") {
  ScratchDir dir("read_ply");
  PlyLayout l;
  l.format = "binary_little_endian";
  const std::string h = header(l), b = body(l);
  SECTION("inside the last face") {
    const auto p = dir.write("cut_face.ply", h + b.substr(0, b.size() - 5));
    REQUIRE_THROWS_MATCHES(read_ply(p), BadInput,
                           MessageContains({p.string() + ": byte offset",
                                            "file ends inside face 4 of 5", "truncated"}));
  }
  SECTION("inside the vertices") {
    const auto p = dir.write("cut_vertex.ply", h + b.substr(0, 30));
    REQUIRE_THROWS_MATCHES(read_ply(p), BadInput,
                           MessageContains({p.string(), "'vertex' declares 5 entries"}));
  }
  SECTION("ascii, missing faces") {
    l.format = "ascii";
    const std::string text = body(l);
    const auto p = dir.write("cut_ascii.ply", header(l) + text.substr(0, text.rfind("7 3")));
    REQUIRE_THROWS_MATCHES(
        read_ply(p), BadInput,
        MessageContains({p.string() + ": line", "file ends inside face 4 of 5"}));
  }
  SECTION("header without end_header") {
    const auto p = dir.write("no_end.ply", h.substr(0, h.find("end_header")));
    REQUIRE_THROWS_MATCHES(read_ply(p), BadInput,
                           MessageContains({p.string(), "before 'end_header'"}));
  }
  SECTION("empty file") {
    const auto p = dir.write("empty.ply", "");
    REQUIRE_THROWS_MATCHES(read_ply(p), BadInput, MessageContains({p.string(), "empty file"}));
  }
}

TEST_CASE("read_ply: face indices out of range") {
  ScratchDir dir("read_ply");
  for (const std::string format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    PlyLayout l;
    l.format = format;
    for (const int bad : {5, -1, 1000000}) {
      auto faces = pyramid_faces;
      faces[3][1] = bad;
      const auto p = dir.write("range.ply", header(l) + body(l, pyramid_vertices, faces));
      REQUIRE_THROWS_MATCHES(
          read_ply(p), BadInput,
          MessageContains({p.string() + (format == "ascii" ? ": line 28:" : ": byte offset"),
                           "face 3 refers to vertex " + std::to_string(bad), "5 vertices"}));
    }
  }
}

TEST_CASE("read_ply: NaN and infinite coordinates, garbage tokens") {
  ScratchDir dir("read_ply");
  for (const std::string format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    for (const std::string type : {"float", "double"}) {
      for (const double bad : {quiet_nan, std::numeric_limits<double>::infinity()}) {
        PlyLayout l;
        l.format = format;
        l.xyz_type = type;
        auto verts = pyramid_vertices;
        verts[2][1] = bad;
        const std::string h = header(l);
        const auto p = dir.write("nan.ply", h + body(l, verts));
        const std::size_t stride = 3 * (type == "float" ? 4 : 8) + 4 + 1;
        const std::string where =
            format == "ascii"
                ? ": line 20:"
                : ": byte offset " +
                      std::to_string(h.size() + 2 * stride + (type == "float" ? 4 : 8)) + ":";
        REQUIRE_THROWS_MATCHES(
            read_ply(p), BadInput,
            MessageContains({p.string() + where, "vertex 2", "NaN or infinite"}));
      }
    }
  }
  const std::string text = ply(PlyLayout{});
  std::string garbage = text;
  garbage.replace(garbage.find("0.5 0.5 1.25"), 3, "abc");
  const auto p = dir.write("garbage.ply", garbage);
  REQUIRE_THROWS_MATCHES(read_ply(p), BadInput,
                         MessageContains({p.string() + ": line 22:", "expected a number",
                                          "'x' of vertex 4", "'abc'"}));
  garbage = text;
  garbage.replace(garbage.find("\n7 3 0 1 4"), 3, "\n7 x");
  const auto q = dir.write("garbage_face.ply", garbage);
  REQUIRE_THROWS_MATCHES(read_ply(q), BadInput,
                         MessageContains({q.string() + ": line 26:", "list length", "'x3'"}));
}

TEST_CASE("read_ply: malformed headers") {
  ScratchDir dir("read_ply");
  const std::string h = header(PlyLayout{});
  const std::string b = body(PlyLayout{});
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = h;
    s.replace(s.find(from), from.size(), to);
    return s + b;
  };
  const struct {
    std::string from, to, name, hint;
  } cases[] = {
      {"ply\n", "plx\n", "not_ply", "line 1: not a PLY file"},
      {"format ascii 1.0", "format ebcdic 1.0", "format", "line 2: unknown PLY format 'ebcdic'"},
      {"property float x", "property float w", "no_x", "no scalar property 'x'"},
      {"vertex_indices", "corners", "no_list", "no 'vertex_indices' list property"},
      {"property float nx", "property quad nx", "type", "line 8: unknown property type 'quad'"},
      {"list uchar float", "list float float", "count_type", "list count type 'float'"},
      {"list uchar int", "list uchar float", "index_type", "not of an integer type"},
      {"element edge 2", "element edge -2", "negative", "line 10:"},
      {"element vertex 5", "elephant vertex 5", "keyword", "line 4: unknown PLY header"},
  };
  for (const auto& c : cases) {
    const auto p = dir.write(c.name + ".ply", with(c.from, c.to));
    REQUIRE_THROWS_MATCHES(read_ply(p), BadInput, MessageContains({p.string(), c.hint}));
  }
}
