#include "surface/read_stl.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "core/assert.hpp"
#include "core/error.hpp"
#include "core/output_files.hpp"
#include "surface/byte_order.hpp"
#include "surface/input_file.hpp"
#include "surface/text_scanner.hpp"

namespace octometric::surface {

namespace {

using detail::quote_token;

constexpr std::uint64_t header_bytes = 80;
constexpr std::uint64_t preamble_bytes = 84;  // header + uint32 triangle count
constexpr std::uint64_t record_bytes = 50;    // normal, 3 corners (12 floats), uint16
constexpr std::uint64_t max_triangles = std::numeric_limits<Index>::max() / 3;

bool equals_ignoring_case(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char c = a[i];
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    if (c != b[i]) return false;
  }
  return true;
}

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

std::size_t utf8_bom_length(std::string_view bytes) {
  return bytes.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
}

// ASCII STL starts with "solid" and is text; a control byte in the first bytes (a
// binary header padded with NULs, a small triangle count, float data) rules it out.
bool could_be_ascii(std::string_view bytes) {
  std::size_t i = utf8_bom_length(bytes);
  const std::size_t probe = std::min<std::size_t>(bytes.size(), preamble_bytes + record_bytes);
  for (std::size_t k = i; k < probe; ++k) {
    const auto c = static_cast<unsigned char>(bytes[k]);
    if ((c < 0x20 && !is_space(static_cast<char>(c))) || c == 0x7f) return false;
  }
  while (i < bytes.size() && is_space(bytes[i])) ++i;
  return equals_ignoring_case(bytes.substr(i, 5), "solid");
}

std::string size_mismatch_message(std::uint32_t count, std::uint64_t size) {
  const std::uint64_t expected = preamble_bytes + record_bytes * count;
  return "binary STL declares " + std::to_string(count) + " triangles (expects " +
         std::to_string(expected) + " bytes) but file has " + std::to_string(size) + " bytes" +
         (size < expected ? " (truncated file?)" : "");
}

TriangleMesh read_binary(const std::filesystem::path& path, std::string_view bytes,
                         std::uint32_t count) {
  if (count > max_triangles)
    detail::throw_at_byte(path, header_bytes,
                          "binary STL declares " + std::to_string(count) +
                              " triangles, more than 32-bit vertex indices allow");
  TriangleMesh mesh;
  const auto n = static_cast<Eigen::Index>(count);
  mesh.V.resize(3 * n, 3);
  mesh.F.resize(n, 3);
  const char* data = bytes.data();
  for (Eigen::Index t = 0; t < n; ++t) {
    const std::uint64_t record = preamble_bytes + record_bytes * static_cast<std::uint64_t>(t);
    const char* corners = data + record + 12;  // skip the stored normal
    for (int c = 0; c < 3; ++c) {
      for (int k = 0; k < 3; ++k) {
        const float x = detail::load<float>(corners + 12 * c + 4 * k, false);
        if (!std::isfinite(x))
          detail::throw_at_byte(path, record + 12 + 12 * c + 4 * k,
                                "triangle " + std::to_string(t) + " corner " + std::to_string(c) +
                                    " has a NaN or infinite coordinate");
        mesh.V(3 * t + c, k) = x;
      }
    }
    const auto v0 = static_cast<Index>(3 * t);
    mesh.F.row(t) << v0, v0 + 1, v0 + 2;
  }
  return mesh;
}

class AsciiStlParser {
 public:
  AsciiStlParser(const std::filesystem::path& path, std::string_view bytes)
      : path_(path), s_(bytes, utf8_bom_length(bytes), 1) {
    // A facet takes at least ~90 bytes of text, usually ~250.
    coords_.reserve(bytes.size() / 250 * 9);
  }

  TriangleMesh parse() {
    expect("solid", "at the start of an ASCII STL");
    s_.skip_line();  // the solid's name
    for (;;) {
      const std::string_view tok = s_.next();
      if (equals_ignoring_case(tok, "facet")) {
        parse_facet();
      } else if (equals_ignoring_case(tok, "endsolid")) {
        s_.skip_line();
        const std::string_view after = s_.next();
        if (after.empty()) break;
        if (!equals_ignoring_case(after, "solid"))
          fail("expected 'solid' or the end of the file after 'endsolid', found " +
               quote_token(after));
        s_.skip_line();
      } else if (tok.empty()) {
        fail("file ends before 'endsolid' (truncated file?)");
      } else {
        fail("expected 'facet' or 'endsolid', found " + quote_token(tok));
      }
    }
    TriangleMesh mesh;
    const auto n_vertices = static_cast<Eigen::Index>(coords_.size() / 3);
    if (n_vertices / 3 > static_cast<Eigen::Index>(max_triangles))
      detail::throw_in_file(path_, "too many triangles for 32-bit vertex indices");
    mesh.V = Eigen::Map<const Points>(coords_.data(), n_vertices, 3);
    mesh.F.resize(n_vertices / 3, 3);
    for (Eigen::Index t = 0; t < mesh.F.rows(); ++t) {
      const auto v0 = static_cast<Index>(3 * t);
      mesh.F.row(t) << v0, v0 + 1, v0 + 2;
    }
    return mesh;
  }

 private:
  [[noreturn]] void fail(const std::string& message) const {
    detail::throw_at_line(path_, s_.line(), message);
  }

  void expect(std::string_view keyword, std::string_view where) {
    const std::string_view tok = s_.next();
    if (!equals_ignoring_case(tok, keyword))
      fail("expected '" + std::string(keyword) + "' " + std::string(where) + ", found " +
           quote_token(tok));
  }

  double number(std::string_view after, bool finite_only) {
    const std::string_view tok = s_.next();
    double x = 0;
    const detail::NumberParse r = detail::parse_double(tok, x);
    if (r == detail::NumberParse::ok) return x;
    if (r == detail::NumberParse::not_finite) {
      if (!finite_only) return 0.0;  // e.g. "facet normal nan nan nan" of a degenerate facet
      fail("coordinate " + quote_token(tok) + " after '" + std::string(after) +
           "' is NaN or infinite");
    }
    fail("expected a number after '" + std::string(after) + "', found " + quote_token(tok));
  }

  void parse_facet() {
    expect("normal", "after 'facet'");
    for (int k = 0; k < 3; ++k) number("normal", false);  // recomputed from the corners
    expect("outer", "after the facet normal");
    expect("loop", "after 'outer'");
    polygon_.clear();
    for (;;) {
      const std::string_view tok = s_.next();
      if (equals_ignoring_case(tok, "vertex")) {
        for (int k = 0; k < 3; ++k) polygon_.push_back(number("vertex", true));
      } else if (equals_ignoring_case(tok, "endloop")) {
        break;
      } else {
        fail("expected 'vertex' or 'endloop', found " + quote_token(tok));
      }
    }
    const std::size_t n = polygon_.size() / 3;
    if (n < 3) fail("facet with " + std::to_string(n) + " vertices (needs at least 3)");
    expect("endfacet", "after 'endloop'");
    // Fan polygons; every triangle gets fresh corners like any STL triangle.
    for (std::size_t k = 1; k + 1 < n; ++k)
      for (const std::size_t c : {std::size_t(0), k, k + 1})
        coords_.insert(coords_.end(), polygon_.begin() + 3 * c, polygon_.begin() + 3 * c + 3);
  }

  const std::filesystem::path& path_;
  detail::TextScanner s_;
  std::vector<double> coords_;
  std::vector<double> polygon_;
};

}  // namespace

TriangleMesh read_stl(const std::filesystem::path& path) {
  const std::string bytes = detail::read_whole_file(path);
  const std::uint64_t size = bytes.size();
  if (size < preamble_bytes) {
    if (!could_be_ascii(bytes))
      detail::throw_in_file(path, "file of " + std::to_string(size) +
                                      " bytes is too short for a binary STL (84-byte preamble) "
                                      "and is not an ASCII STL (no leading 'solid')");
    return AsciiStlParser(path, bytes).parse();
  }
  const auto count = detail::load<std::uint32_t>(bytes.data() + header_bytes, false);
  if (size == preamble_bytes + record_bytes * count) return read_binary(path, bytes, count);
  if (!could_be_ascii(bytes)) detail::throw_in_file(path, size_mismatch_message(count, size));
  try {
    return AsciiStlParser(path, bytes).parse();
  } catch (const BadInput& e) {
    // A binary STL whose header starts with "solid" and whose size is off lands here.
    if (bytes.find('\0') == std::string::npos) throw;
    throw BadInput(std::string(e.what()) +
                   "; read as a binary STL instead: " + size_mismatch_message(count, size));
  }
}

void write_stl_binary(const std::filesystem::path& path, const TriangleMesh& mesh) {
  const Eigen::Index n = mesh.F.rows();
  if (static_cast<std::uint64_t>(n) > std::numeric_limits<std::uint32_t>::max())
    throw Error(path.string() + ": " + std::to_string(n) + " triangles do not fit a binary STL");
  for (Eigen::Index t = 0; t < n; ++t)
    for (int c = 0; c < 3; ++c)
      OM_ASSERT(mesh.F(t, c) >= 0 && mesh.F(t, c) < mesh.num_vertices(),
                "triangle " + std::to_string(t) + " refers to a vertex out of range");

  std::string buf(preamble_bytes + record_bytes * static_cast<std::uint64_t>(n), '\0');
  // Deliberately not "solid ...": that would invite readers to try ASCII first.
  constexpr std::string_view header = "binary STL written by octometric";
  std::memcpy(buf.data(), header.data(), header.size());
  detail::store_little_endian(buf.data() + header_bytes, static_cast<std::uint32_t>(n));
  for (Eigen::Index t = 0; t < n; ++t) {
    char* rec = buf.data() + preamble_bytes + record_bytes * static_cast<std::uint64_t>(t);
    const Vec3 a = mesh.corner(t, 0), b = mesh.corner(t, 1), c = mesh.corner(t, 2);
    Vec3 normal = (b - a).cross(c - a);
    const double len = normal.norm();
    normal = len > 0 ? Vec3(normal / len) : Vec3::Zero();
    const Vec3* vectors[4] = {&normal, &a, &b, &c};
    for (int v = 0; v < 4; ++v)
      for (int k = 0; k < 3; ++k)
        detail::store_little_endian(rec + 12 * v + 4 * k, static_cast<float>((*vectors[v])(k)));
    // The trailing uint16 "attribute byte count" stays 0.
  }
  write_file_atomically(path, [&](std::ostream& out) {
    out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  });
}

}  // namespace octometric::surface
