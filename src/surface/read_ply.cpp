#include "surface/read_ply.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "surface/byte_order.hpp"
#include "surface/input_file.hpp"
#include "surface/text_scanner.hpp"

namespace octometric::surface {

namespace {

using detail::quote_token;

enum class Scalar { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

bool parse_scalar(std::string_view name, Scalar& type) {
  struct Name {
    std::string_view name;
    Scalar type;
  };
  static constexpr Name names[] = {
      {"char", Scalar::int8},      {"int8", Scalar::int8},       {"uchar", Scalar::uint8},
      {"uint8", Scalar::uint8},    {"short", Scalar::int16},     {"int16", Scalar::int16},
      {"ushort", Scalar::uint16},  {"uint16", Scalar::uint16},   {"int", Scalar::int32},
      {"int32", Scalar::int32},    {"uint", Scalar::uint32},     {"uint32", Scalar::uint32},
      {"float", Scalar::float32},  {"float32", Scalar::float32}, {"double", Scalar::float64},
      {"float64", Scalar::float64}};
  for (const Name& n : names) {
    if (n.name == name) {
      type = n.type;
      return true;
    }
  }
  return false;
}

std::size_t size_of(Scalar t) {
  switch (t) {
    case Scalar::int8:
    case Scalar::uint8:
      return 1;
    case Scalar::int16:
    case Scalar::uint16:
      return 2;
    case Scalar::int32:
    case Scalar::uint32:
    case Scalar::float32:
      return 4;
    case Scalar::float64:
      return 8;
  }
  return 8;
}

bool is_integer(Scalar t) {
  return t != Scalar::float32 && t != Scalar::float64;
}

// One scalar of PLY type t at p, converted to R. Integer R takes integer types only
// (checked in the header); a float type then reads as 0 rather than converting.
template <typename R>
R load_as(const char* p, Scalar t, bool big) {
  if constexpr (std::is_integral_v<R>)
    if (!is_integer(t)) return R(0);
  switch (t) {
    case Scalar::int8:
      return R(detail::load<std::int8_t>(p, big));
    case Scalar::uint8:
      return R(detail::load<std::uint8_t>(p, big));
    case Scalar::int16:
      return R(detail::load<std::int16_t>(p, big));
    case Scalar::uint16:
      return R(detail::load<std::uint16_t>(p, big));
    case Scalar::int32:
      return R(detail::load<std::int32_t>(p, big));
    case Scalar::uint32:
      return R(detail::load<std::uint32_t>(p, big));
    case Scalar::float32:
      return R(detail::load<float>(p, big));
    case Scalar::float64:
      return R(detail::load<double>(p, big));
  }
  return R(0);
}

double load_real(const char* p, Scalar t, bool big) {
  return load_as<double>(p, t, big);
}
std::int64_t load_integer(const char* p, Scalar t, bool big) {
  return load_as<std::int64_t>(p, t, big);
}

enum class Format { ascii, binary_little_endian, binary_big_endian };

struct Property {
  std::string name;
  bool is_list = false;
  Scalar count_type = Scalar::uint8;  ///< lists only
  Scalar type = Scalar::float32;      ///< the value type, or the entry type of a list
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
  std::int64_t line = 0;  ///< header line of the "element" statement
  // Roles, found once the header is read: property index of x, y, z (vertex) and of the
  // index list (face), -1 when absent.
  int xyz[3] = {-1, -1, -1};
  int indices = -1;

  bool all_scalar() const {
    for (const Property& p : properties)
      if (p.is_list) return false;
    return true;
  }
  /// Bytes of one entry in binary, lists counted empty: the least an entry can take.
  std::uint64_t min_binary_bytes() const {
    std::uint64_t n = 0;
    for (const Property& p : properties) n += size_of(p.is_list ? p.count_type : p.type);
    return n;
  }
};

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

class PlyReader {
 public:
  PlyReader(const std::filesystem::path& path, std::string_view bytes)
      : path_(path), bytes_(bytes) {}

  TriangleMesh read() {
    read_header();
    find_roles_and_check_counts();
    std::int64_t nv = 0;
    for (const Element& e : elements_)
      if (e.name == "vertex") nv = static_cast<std::int64_t>(e.count);
    mesh_.V.resize(static_cast<Eigen::Index>(nv), 3);
    if (format_ == Format::ascii) {
      read_ascii_body();
    } else {
      read_binary_body();
    }
    if (tris_.size() / 3 > static_cast<std::size_t>(std::numeric_limits<Index>::max()))
      detail::throw_in_file(path_, "too many triangles for 32-bit indices");
    mesh_.F =
        Eigen::Map<const Triangles>(tris_.data(), static_cast<Eigen::Index>(tris_.size() / 3), 3);
    return std::move(mesh_);
  }

 private:
  // ---------------------------------------------------------------- header
  void read_header() {
    std::size_t pos = 0;
    std::int64_t line = 0;
    bool have_format = false;
    for (;;) {
      if (pos >= bytes_.size())
        detail::throw_at_line(path_, line,
                              line == 0 ? std::string("empty file")
                                        : "file ends before 'end_header' (truncated header?)");
      const std::size_t nl = bytes_.find('\n', pos);
      std::string_view text = bytes_.substr(pos, nl == std::string_view::npos ? nl : nl - pos);
      if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
      pos = nl == std::string_view::npos ? bytes_.size() : nl + 1;
      ++line;
      const std::vector<std::string_view> w = split_words(text);
      auto fail = [&](const std::string& message) { detail::throw_at_line(path_, line, message); };
      if (line == 1) {
        if (w.size() != 1 || w[0] != "ply")
          fail("not a PLY file: expected 'ply' on the first line, found " + quote_token(text));
        continue;
      }
      if (w.empty()) continue;
      if (w[0] == "comment" || w[0] == "obj_info") continue;
      if (w[0] == "format") {
        if (w.size() != 3) fail("expected 'format <ascii|binary_...> 1.0'");
        if (w[1] == "ascii") {
          format_ = Format::ascii;
        } else if (w[1] == "binary_little_endian") {
          format_ = Format::binary_little_endian;
        } else if (w[1] == "binary_big_endian") {
          format_ = Format::binary_big_endian;
        } else {
          fail("unknown PLY format " + quote_token(w[1]));
        }
        if (w[2] != "1.0") fail("unsupported PLY version " + quote_token(w[2]));
        have_format = true;
      } else if (w[0] == "element") {
        std::int64_t n = 0;
        if (w.size() != 3 || !detail::parse_int64(w[2], n) || n < 0)
          fail("expected 'element <name> <count>' with a non-negative count");
        for (const Element& e : elements_)
          if (e.name == w[1]) fail("element " + quote_token(w[1]) + " declared twice");
        Element e;
        e.name = std::string(w[1]);
        e.count = static_cast<std::uint64_t>(n);
        e.line = line;
        elements_.push_back(std::move(e));
      } else if (w[0] == "property") {
        if (elements_.empty()) fail("'property' before any 'element'");
        Property p;
        if (w.size() == 5 && w[1] == "list") {
          p.is_list = true;
          if (!parse_scalar(w[2], p.count_type) || !is_integer(p.count_type))
            fail("list count type " + quote_token(w[2]) + " is not an integer type");
          if (!parse_scalar(w[3], p.type)) fail("unknown property type " + quote_token(w[3]));
          p.name = std::string(w[4]);
        } else if (w.size() == 3) {
          if (!parse_scalar(w[1], p.type)) fail("unknown property type " + quote_token(w[1]));
          p.name = std::string(w[2]);
        } else {
          fail("expected 'property <type> <name>' or 'property list <type> <type> <name>'");
        }
        elements_.back().properties.push_back(std::move(p));
      } else if (w[0] == "end_header") {
        if (!have_format) fail("no 'format' line before 'end_header'");
        body_ = pos;
        body_line_ = line + 1;
        return;
      } else {
        fail("unknown PLY header statement " + quote_token(w[0]));
      }
    }
  }

  void find_roles_and_check_counts() {
    bool have_vertex = false;
    std::uint64_t budget = bytes_.size() - body_;
    if (format_ == Format::ascii) ++budget;  // the last line may lack its newline
    for (Element& e : elements_) {
      auto fail = [&](const std::string& message) {
        detail::throw_at_line(path_, e.line, message);
      };
      if (e.name == "vertex") {
        have_vertex = true;
        static constexpr const char* axes[3] = {"x", "y", "z"};
        for (int k = 0; k < 3; ++k) {
          for (std::size_t i = 0; i < e.properties.size(); ++i)
            if (e.properties[i].name == axes[k]) e.xyz[k] = static_cast<int>(i);
          if (e.xyz[k] < 0 || e.properties[e.xyz[k]].is_list)
            fail(std::string("element 'vertex' has no scalar property '") + axes[k] + "'");
        }
      } else if (e.name == "face") {
        for (std::size_t i = 0; i < e.properties.size() && e.indices < 0; ++i) {
          const Property& p = e.properties[i];
          if (p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index"))
            e.indices = static_cast<int>(i);
        }
        if (e.indices < 0) fail("element 'face' has no 'vertex_indices' list property");
        if (!is_integer(e.properties[e.indices].type))
          fail("face vertex indices are not of an integer type");
      }
      // An entry takes at least one byte per scalar or list count in binary, and a digit
      // plus a separator for each in text.
      const std::uint64_t min_bytes = format_ == Format::ascii
                                          ? 2 * static_cast<std::uint64_t>(e.properties.size())
                                          : e.min_binary_bytes();
      if (min_bytes == 0) continue;  // nothing to read, whatever the count
      if (e.count > budget / min_bytes)
        fail("element " + quote_token(e.name) + " declares " + std::to_string(e.count) +
             " entries of at least " + std::to_string(min_bytes) + " bytes each, but only " +
             std::to_string(bytes_.size() - body_) +
             " bytes follow the header for all elements (truncated file or corrupt count)");
      budget -= e.count * min_bytes;
      if (e.name == "vertex" &&
          e.count > static_cast<std::uint64_t>(std::numeric_limits<Index>::max()))
        fail("element 'vertex' declares " + std::to_string(e.count) +
             " vertices, more than 32-bit indices allow");
    }
    if (!have_vertex) detail::throw_in_file(path_, "no 'vertex' element in the PLY header");
  }

  // ---------------------------------------------------------------- binary
  [[noreturn]] void fail_truncated(std::size_t offset, const Element& e, std::uint64_t i) const {
    detail::throw_at_byte(path_, offset,
                          "file ends inside " + e.name + " " + std::to_string(i) + " of " +
                              std::to_string(e.count) + " (truncated file?)");
  }

  void read_binary_body() {
    const bool big = format_ == Format::binary_big_endian;
    const char* data = bytes_.data();
    const std::size_t size = bytes_.size();
    std::size_t off = body_;
    for (const Element& e : elements_) {
      if (e.properties.empty()) continue;
      const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
      if (!is_vertex && !is_face && e.all_scalar()) {
        const std::uint64_t skip = e.count * e.min_binary_bytes();  // checked against the size
        if (skip > size - off) fail_truncated(size, e, (size - off) / e.min_binary_bytes());
        off += skip;
        continue;
      }
      if (is_face) {
        const Property& list = e.properties[e.indices];
        const std::uint64_t typical = size_of(list.count_type) + 3 * size_of(list.type);
        tris_.reserve(3 * std::min<std::uint64_t>(e.count, (size - off) / typical));
      }
      for (std::uint64_t i = 0; i < e.count; ++i) {
        for (std::size_t pi = 0; pi < e.properties.size(); ++pi) {
          const Property& p = e.properties[pi];
          if (!p.is_list) {
            const std::size_t n = size_of(p.type);
            if (n > size - off) fail_truncated(off, e, i);
            if (is_vertex) {
              for (int k = 0; k < 3; ++k) {
                if (e.xyz[k] != static_cast<int>(pi)) continue;
                const double x = load_real(data + off, p.type, big);
                if (!std::isfinite(x))
                  detail::throw_at_byte(
                      path_, off,
                      "vertex " + std::to_string(i) + " has a NaN or infinite coordinate");
                mesh_.V(static_cast<Eigen::Index>(i), k) = x;
              }
            }
            off += n;
            continue;
          }
          const std::size_t count_size = size_of(p.count_type);
          if (count_size > size - off) fail_truncated(off, e, i);
          const std::int64_t n = load_integer(data + off, p.count_type, big);
          if (n < 0)
            detail::throw_at_byte(path_, off,
                                  "negative list length " + std::to_string(n) + " in " + e.name +
                                      " " + std::to_string(i));
          const std::size_t list_at = off;
          off += count_size;
          const std::size_t entry_size = size_of(p.type);
          if (static_cast<std::uint64_t>(n) > (size - off) / entry_size) fail_truncated(size, e, i);
          if (is_face && static_cast<int>(pi) == e.indices) {
            polygon_.clear();
            for (std::int64_t c = 0; c < n; ++c) {
              const std::int64_t v = load_integer(data + off, p.type, big);
              if (v < 0 || v >= mesh_.V.rows())
                detail::throw_at_byte(path_, off, out_of_range_message(i, v));
              polygon_.push_back(static_cast<Index>(v));
              off += entry_size;
            }
            if (n < 3)
              detail::throw_at_byte(path_, list_at,
                                    "face " + std::to_string(i) + " has " + std::to_string(n) +
                                        " vertices (needs at least 3)");
            fan();
          } else {
            off += static_cast<std::size_t>(n) * entry_size;
          }
        }
      }
    }
  }

  // ---------------------------------------------------------------- ascii
  void read_ascii_body() {
    detail::TextScanner s(bytes_, body_, body_line_);
    auto fail = [&](const std::string& message) {
      detail::throw_at_line(path_, s.line(), message);
    };
    for (const Element& e : elements_) {
      if (e.properties.empty()) continue;
      const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
      if (is_face) tris_.reserve(3 * std::min<std::uint64_t>(e.count, s.remaining() / 8));
      auto next = [&](std::uint64_t i) {
        const std::string_view tok = s.next();
        if (tok.empty())
          fail("file ends inside " + e.name + " " + std::to_string(i) + " of " +
               std::to_string(e.count) + " (truncated file?)");
        return tok;
      };
      auto next_integer = [&](std::uint64_t i, const char* what) {
        const std::string_view tok = next(i);
        std::int64_t n = 0;
        if (!detail::parse_int64(tok, n))
          fail(std::string("expected ") + what + " in " + e.name + " " + std::to_string(i) +
               ", found " + quote_token(tok));
        return n;
      };
      for (std::uint64_t i = 0; i < e.count; ++i) {
        for (std::size_t pi = 0; pi < e.properties.size(); ++pi) {
          const Property& p = e.properties[pi];
          if (!p.is_list) {
            const std::string_view tok = next(i);
            double x = 0;
            const detail::NumberParse r = detail::parse_double(tok, x);
            if (r == detail::NumberParse::not_a_number)
              fail("expected a number for property " + quote_token(p.name) + " of " + e.name + " " +
                   std::to_string(i) + ", found " + quote_token(tok));
            if (is_vertex) {
              for (int k = 0; k < 3; ++k) {
                if (e.xyz[k] != static_cast<int>(pi)) continue;
                if (r != detail::NumberParse::ok)
                  fail("vertex " + std::to_string(i) + " has a NaN or infinite coordinate " +
                       quote_token(tok));
                mesh_.V(static_cast<Eigen::Index>(i), k) = x;
              }
            }
            continue;
          }
          const std::int64_t n = next_integer(i, "a list length");
          if (n < 0 || static_cast<std::uint64_t>(n) > s.remaining())
            fail("list length " + std::to_string(n) + " in " + e.name + " " + std::to_string(i) +
                 (n < 0 ? " is negative" : " runs past the end of the file"));
          if (is_face && static_cast<int>(pi) == e.indices) {
            polygon_.clear();
            for (std::int64_t c = 0; c < n; ++c) {
              const std::int64_t v = next_integer(i, "a vertex index");
              if (v < 0 || v >= mesh_.V.rows()) fail(out_of_range_message(i, v));
              polygon_.push_back(static_cast<Index>(v));
            }
            if (n < 3)
              fail("face " + std::to_string(i) + " has " + std::to_string(n) +
                   " vertices (needs at least 3)");
            fan();
          } else {
            for (std::int64_t c = 0; c < n; ++c) next(i);
          }
        }
      }
    }
  }

  // ---------------------------------------------------------------- shared
  std::string out_of_range_message(std::uint64_t face, std::int64_t v) const {
    return "face " + std::to_string(face) + " refers to vertex " + std::to_string(v) +
           " but there are " + std::to_string(mesh_.V.rows()) + " vertices";
  }

  void fan() {
    for (std::size_t k = 1; k + 1 < polygon_.size(); ++k)
      tris_.insert(tris_.end(), {polygon_[0], polygon_[k], polygon_[k + 1]});
  }

  const std::filesystem::path& path_;
  std::string_view bytes_;
  Format format_ = Format::ascii;
  std::vector<Element> elements_;
  std::size_t body_ = 0;
  std::int64_t body_line_ = 0;
  TriangleMesh mesh_;
  std::vector<Index> tris_;
  std::vector<Index> polygon_;
};

}  // namespace

TriangleMesh read_ply(const std::filesystem::path& path) {
  const std::string bytes = detail::read_whole_file(path);
  return PlyReader(path, bytes).read();
}

}  // namespace octometric::surface
