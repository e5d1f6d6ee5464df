#include "surface/read_obj.hpp"

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "surface/input_file.hpp"
#include "surface/text_scanner.hpp"

namespace octometric::surface {

namespace {

using detail::quote_token;

constexpr std::int64_t max_vertices = std::numeric_limits<Index>::max();

std::string describe_on_line(std::string_view tok) {
  return tok.empty() ? std::string("end of line") : quote_token(tok);
}

bool is_letter(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}
bool is_digit(char c) {
  return c >= '0' && c <= '9';
}

// Statements other than v and f (vt, vn, g, o, s, usemtl, mtllib, l, curv, ...) are
// ignored; anything that is not even a word is garbage.
bool is_statement_word(std::string_view tok) {
  if (tok.empty() || !is_letter(tok[0])) return false;
  for (const char c : tok)
    if (!is_letter(c) && !is_digit(c) && c != '_') return false;
  return true;
}

// The "/vt/vn" tail of a face corner: up to two slashes, each part empty or an integer.
bool valid_corner_tail(std::string_view tail) {
  int slashes = 0;
  for (const char c : tail) {
    if (c == '/') {
      if (++slashes > 2) return false;
    } else if (!is_digit(c) && c != '-' && c != '+') {
      return false;
    }
  }
  return true;
}

class ObjParser {
 public:
  ObjParser(const std::filesystem::path& path, std::string_view bytes)
      : path_(path), s_(bytes, bytes.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0, 1, '#') {}

  TriangleMesh parse() {
    for (std::string_view tok = s_.next(); !tok.empty(); tok = s_.next()) {
      if (tok == "v") {
        parse_vertex();
      } else if (tok == "f") {
        parse_face();
      } else if (!is_statement_word(tok)) {
        fail("expected an OBJ statement (v, f, vt, vn, g, ...), found " + quote_token(tok));
      }
      s_.skip_line();  // w or colours after v, and every ignored statement
    }
    const auto nv = static_cast<std::int64_t>(coords_.size() / 3);
    if (max_positive_index_ > nv)
      detail::throw_at_line(path_, max_positive_line_,
                            "face refers to vertex " + std::to_string(max_positive_index_) +
                                " but the file has only " + std::to_string(nv) + " vertices");
    if (tris_.size() / 3 > static_cast<std::size_t>(std::numeric_limits<Index>::max()))
      detail::throw_in_file(path_, "too many triangles for 32-bit indices");
    TriangleMesh mesh;
    mesh.V = Eigen::Map<const Points>(coords_.data(), static_cast<Eigen::Index>(nv), 3);
    mesh.F =
        Eigen::Map<const Triangles>(tris_.data(), static_cast<Eigen::Index>(tris_.size() / 3), 3);
    return mesh;
  }

 private:
  [[noreturn]] void fail(const std::string& message) const {
    detail::throw_at_line(path_, s_.line(), message);
  }

  void parse_vertex() {
    if (static_cast<std::int64_t>(coords_.size() / 3) >= max_vertices)
      fail("too many vertices for 32-bit indices");
    for (int k = 0; k < 3; ++k) {
      const std::string_view tok = s_.next_on_line();
      double x = 0;
      const detail::NumberParse r = detail::parse_double(tok, x);
      if (r == detail::NumberParse::not_finite)
        fail("coordinate " + quote_token(tok) + " of vertex " +
             std::to_string(coords_.size() / 3 + 1) + " is NaN or infinite");
      if (r != detail::NumberParse::ok)
        fail("expected 3 numbers after 'v', found " + describe_on_line(tok));
      coords_.push_back(x);
    }
  }

  void parse_face() {
    const auto nv = static_cast<std::int64_t>(coords_.size() / 3);
    polygon_.clear();
    for (std::string_view tok = s_.next_on_line(); !tok.empty(); tok = s_.next_on_line()) {
      const std::size_t slash = tok.find('/');
      const std::string_view head = tok.substr(0, slash);
      std::int64_t i = 0;
      if (!detail::parse_int64(head, i) ||
          (slash != std::string_view::npos && !valid_corner_tail(tok.substr(slash + 1))))
        fail("expected a vertex index (a, a/b, a//c or a/b/c) after 'f', found " +
             quote_token(tok));
      if (i == 0) fail("vertex index 0 in a face (OBJ indices start at 1)");
      if (i < 0) {
        // Relative: -1 is the last vertex read so far.
        if (-i > nv)
          fail("relative vertex index " + std::to_string(i) +
               " goes before the first vertex (only " + std::to_string(nv) + " vertices so far)");
        i = nv + i;
      } else {
        // Vertices may follow the faces that use them; checked at the end.
        if (i > max_positive_index_) {
          if (i > max_vertices) fail("vertex index " + std::to_string(i) + " is too large");
          max_positive_index_ = i;
          max_positive_line_ = s_.line();
        }
        i = i - 1;
      }
      polygon_.push_back(static_cast<Index>(i));
    }
    if (polygon_.size() < 3)
      fail("face with " + std::to_string(polygon_.size()) + " vertices (needs at least 3)");
    for (std::size_t k = 1; k + 1 < polygon_.size(); ++k)
      tris_.insert(tris_.end(), {polygon_[0], polygon_[k], polygon_[k + 1]});
  }

  const std::filesystem::path& path_;
  detail::TextScanner s_;
  std::vector<double> coords_;
  std::vector<Index> tris_;
  std::vector<Index> polygon_;
  std::int64_t max_positive_index_ = 0;
  std::int64_t max_positive_line_ = 0;
};

}  // namespace

TriangleMesh read_obj(const std::filesystem::path& path) {
  const std::string bytes = detail::read_whole_file(path);
  return ObjParser(path, bytes).parse();
}

}  // namespace octometric::surface
