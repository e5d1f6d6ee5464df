#include "surface/read_off.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "surface/input_file.hpp"
#include "surface/text_scanner.hpp"

namespace octometric::surface {

namespace {

using detail::quote_token;

// Smallest text a record can take: "0 0 0\n" for a vertex, "0\n" for a face.
constexpr std::uint64_t min_vertex_bytes = 6;
constexpr std::uint64_t min_face_bytes = 2;

std::string describe_on_line(std::string_view tok) {
  return tok.empty() ? std::string("end of line") : quote_token(tok);
}

class OffParser {
 public:
  OffParser(const std::filesystem::path& path, std::string_view bytes)
      : path_(path), s_(bytes, bytes.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0, 1, '#') {}

  TriangleMesh parse() {
    const auto [nv, nf] = read_counts();
    TriangleMesh mesh;
    read_vertices(nv, mesh.V);
    const std::vector<Index> tris = read_faces(nv, nf);
    if (tris.size() / 3 > static_cast<std::size_t>(std::numeric_limits<Index>::max()))
      detail::throw_in_file(path_, "too many triangles for 32-bit indices");
    mesh.F =
        Eigen::Map<const Triangles>(tris.data(), static_cast<Eigen::Index>(tris.size() / 3), 3);
    return mesh;
  }

 private:
  [[noreturn]] void fail(const std::string& message) const {
    detail::throw_at_line(path_, s_.line(), message);
  }

  // The optional header word and the counts line: (nv, nf), checked against the file size.
  std::pair<std::int64_t, std::int64_t> read_counts() {
    std::string_view tok = s_.next();
    if (tok.empty()) fail("no OFF header or counts (file holds only comments or blanks)");
    if (tok.size() >= 3 && tok.substr(tok.size() - 3) == "OFF") {
      check_header_prefix(tok.substr(0, tok.size() - 3));
      const std::string_view binary = s_.next_on_line();
      if (binary == "BINARY") fail("binary OFF is not supported (only text OFF)");
      if (!binary.empty()) {
        tok = binary;  // counts on the header line: "OFF 8 6 0"
      } else {
        tok = s_.next();
      }
    }
    const std::int64_t nv = count(tok, "'OFF' or the vertex count (a non-negative integer)");
    const std::int64_t nf =
        count(s_.next_on_line(), "the face count (a non-negative integer) after the vertex count");
    s_.skip_line();  // the edge count, unused
    check_counts_fit(nv, nf);
    return {nv, nf};
  }

  // The nv vertex lines into V (nv by 3), the extra values on each line skipped.
  void read_vertices(std::int64_t nv, Points& V) {
    V.resize(static_cast<Eigen::Index>(nv), 3);
    for (std::int64_t v = 0; v < nv; ++v) {
      for (int k = 0; k < 3; ++k) {
        const std::string_view tok = k == 0 ? s_.next() : s_.next_on_line();
        double x = 0;
        const detail::NumberParse r = detail::parse_double(tok, x);
        if (r == detail::NumberParse::not_finite)
          fail("vertex " + std::to_string(v) + " has a NaN or infinite coordinate " +
               quote_token(tok));
        if (r != detail::NumberParse::ok) {
          if (k == 0 && tok.empty())
            fail("file ends after " + std::to_string(v) + " of " + std::to_string(nv) +
                 " vertices (truncated file?)");
          fail("expected 3 coordinates for vertex " + std::to_string(v) + ", found " +
               (k == 0 ? quote_token(tok) : describe_on_line(tok)));
        }
        V(static_cast<Eigen::Index>(v), k) = x;
      }
      s_.skip_line();  // colours, normals, texture coordinates (COFF, NOFF, STOFF)
    }
  }

  // The nf face lines, each polygon fanned into triangles (three indices each).
  std::vector<Index> read_faces(std::int64_t nv, std::int64_t nf) {
    std::vector<Index> tris;
    tris.reserve(3 * static_cast<std::size_t>(std::min<std::uint64_t>(
                         static_cast<std::uint64_t>(nf), s_.remaining() / 8)));
    for (std::int64_t f = 0; f < nf; ++f) {
      read_polygon(f, nv, nf);
      for (std::size_t c = 1; c + 1 < polygon_.size(); ++c)
        tris.insert(tris.end(), {polygon_[0], polygon_[c], polygon_[c + 1]});
    }
    return tris;
  }

  // Face line f, `k i0 .. ik-1 [colour...]`, into polygon_.
  void read_polygon(std::int64_t f, std::int64_t nv, std::int64_t nf) {
    std::string_view tok = s_.next();
    std::int64_t k = 0;
    if (tok.empty())
      fail("file ends after " + std::to_string(f) + " of " + std::to_string(nf) +
           " faces (truncated file?)");
    if (!detail::parse_int64(tok, k))
      fail("expected the vertex count of face " + std::to_string(f) + ", found " +
           quote_token(tok));
    if (k < 3)
      fail("face " + std::to_string(f) + " has " + std::to_string(k) +
           " vertices (needs at least 3)");
    if (static_cast<std::uint64_t>(k) > s_.remaining())
      fail("face " + std::to_string(f) + " declares " + std::to_string(k) +
           " vertices but the file ends before them (truncated file?)");
    polygon_.clear();
    for (std::int64_t c = 0; c < k; ++c) {
      tok = s_.next_on_line();
      std::int64_t i = 0;
      if (!detail::parse_int64(tok, i))
        fail("expected " + std::to_string(k) + " vertex indices for face " + std::to_string(f) +
             ", found " + describe_on_line(tok));
      if (i < 0 || i >= nv)
        fail("face " + std::to_string(f) + " refers to vertex " + std::to_string(i) +
             " but there are " + std::to_string(nv) + " vertices (indices 0 to " +
             std::to_string(nv - 1) + ")");
      polygon_.push_back(static_cast<Index>(i));
    }
    s_.skip_line();  // face colour
  }

  // [ST][C][N][4][n]OFF: texture coordinates, colours and normals are extra values on a
  // vertex line, skipped; homogeneous (4) and n-dimensional (n) vertices are not surfaces
  // in 3D as such.
  void check_header_prefix(std::string_view prefix) {
    std::string_view rest = prefix;
    for (const std::string_view part : {"ST", "C", "N"})
      if (rest.substr(0, part.size()) == part) rest.remove_prefix(part.size());
    if (rest == "4" || rest == "4n" || rest == "n")
      fail("header " + quote_token(std::string(prefix) + "OFF") +
           ": homogeneous or n-dimensional OFF is not supported");
    if (!rest.empty()) fail("unknown OFF header " + quote_token(std::string(prefix) + "OFF"));
  }

  std::int64_t count(std::string_view tok, const char* expected) {
    std::int64_t n = 0;
    if (!detail::parse_int64(tok, n) || n < 0)
      fail(std::string("expected ") + expected + ", found " + describe_on_line(tok));
    return n;
  }

  // Refuses absurd counts before anything is allocated from them.
  void check_counts_fit(std::int64_t nv, std::int64_t nf) {
    const std::uint64_t rest = s_.remaining() + 1;  // the last line may lack its newline
    const auto unv = static_cast<std::uint64_t>(nv), unf = static_cast<std::uint64_t>(nf);
    if (unv > rest / min_vertex_bytes || unf > rest / min_face_bytes ||
        unv * min_vertex_bytes + unf * min_face_bytes > rest)
      fail("header declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
           " faces, but only " + std::to_string(s_.remaining()) +
           " bytes follow, too few for that many (a vertex takes at least " +
           std::to_string(min_vertex_bytes) + " bytes, a face " + std::to_string(min_face_bytes) +
           "; truncated file or corrupt counts)");
    if (nv > std::numeric_limits<Index>::max()) fail("too many vertices for 32-bit indices");
  }

  const std::filesystem::path& path_;
  detail::TextScanner s_;
  std::vector<Index> polygon_;
};

}  // namespace

TriangleMesh read_off(const std::filesystem::path& path) {
  const std::string bytes = detail::read_whole_file(path);
  return OffParser(path, bytes).parse();
}

}  // namespace octometric::surface
