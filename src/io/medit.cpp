#include "io/medit.hpp"

#include <charconv>
#include <cstdint>
#include <fstream>
#include <functional>
#include <iterator>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>

#include "core/error.hpp"
#include "core/output_files.hpp"
#include "io/text_buffer.hpp"
#include "surface/text_scanner.hpp"

namespace octometric::io {
namespace {

using surface::detail::NumberParse;
using surface::detail::TextScanner;

using detail::append;
using detail::flush_if_full;

const char* const kHeader = "MeshVersionFormatted 2\nDimension 3\n";

void write_sol(const std::filesystem::path& path, size_t n, int type,
               const std::function<void(std::string&, size_t)>& row) {
  write_file_atomically(path, [&](std::ostream& out) {
    std::string buf(kHeader);
    buf += "SolAtVertices\n";
    append(buf, (long long)n);
    buf += "\n1 ";
    append(buf, (long long)type);
    buf += '\n';
    for (size_t i = 0; i < n; ++i) {
      row(buf, i);
      buf += '\n';
      flush_if_full(buf, out);
    }
    buf += "End\n";
    flush_if_full(buf, out, true);
  });
}

// Token reader over a whole Medit file, with messages naming the file and the line.
class Reader {
 public:
  explicit Reader(const std::filesystem::path& path) : name_(path.string()) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw BadInput(name_ + ": cannot open file");
    text_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    scanner_.emplace(text_, 0, 1, '#');
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw BadInput(name_ + ":" + std::to_string(scanner_->line()) + ": " + what);
  }

  /// Next token; empty at the end of the file.
  std::string_view word() { return scanner_->next(); }

  std::int64_t integer(const char* what) {
    const auto t = scanner_->next();
    std::int64_t v = 0;
    if (t.empty()) fail(std::string("unexpected end of file, expected ") + what);
    if (!surface::detail::parse_int64(t, v))
      fail(std::string("expected ") + what + ", found '" + std::string(t) + "'");
    return v;
  }

  double real(const char* what) {
    const auto t = scanner_->next();
    double v = 0;
    if (t.empty()) fail(std::string("unexpected end of file, expected ") + what);
    const auto r = surface::detail::parse_double(t, v);
    if (r == NumberParse::not_finite)
      fail(std::string(what) + " is not finite ('" + std::string(t) + "')");
    if (r != NumberParse::ok)
      fail(std::string("expected ") + what + ", found '" + std::string(t) + "'");
    return v;
  }

  /// A count of entries of at least `min_bytes` each, checked against the bytes left, so a
  /// corrupt count cannot make the reader allocate.
  size_t count(const char* what, size_t min_bytes) {
    const std::int64_t n = integer(what);
    if (n < 0) fail(std::string(what) + " is negative");
    check_fits(size_t(n), min_bytes, what);
    return size_t(n);
  }

  void check_fits(size_t n, size_t min_bytes, const char* what) const {
    if (n > scanner_->remaining() / min_bytes + 1)
      fail(std::string(what) + " " + std::to_string(n) + " is more than the file can hold");
  }

  /// The header: MeshVersionFormatted (1 to 4) and Dimension 3, in that order.
  void header() {
    if (word() != "MeshVersionFormatted") fail("expected 'MeshVersionFormatted'");
    const auto version = integer("a format version");
    if (version < 1 || version > 4) fail("unknown format version " + std::to_string(version));
  }

  void dimension() {
    const auto d = integer("a dimension");
    if (d != 3) fail("dimension " + std::to_string(d) + " (only 3 is read)");
  }

 private:
  std::string name_;
  std::string text_;
  std::optional<TextScanner> scanner_;
};

// Sections of a .mesh skipped: numbers per entry.
int skipped_arity(std::string_view k) {
  struct Entry {
    std::string_view keyword;
    int numbers;
  };
  static constexpr Entry kSkipped[] = {
      {"Edges", 3},
      {"Triangles", 4},
      {"Quadrilaterals", 5},
      {"Hexahedra", 9},
      {"Prisms", 7},
      {"Corners", 1},
      {"Ridges", 1},
      {"RequiredVertices", 1},
      {"RequiredEdges", 1},
      {"RequiredTriangles", 1},
      {"RequiredQuadrilaterals", 1},
      {"RequiredTetrahedra", 1},
      {"Normals", 3},
      {"NormalAtVertices", 2},
      {"Tangents", 3},
      {"TangentAtVertices", 2},
      {"TangentAtEdges", 3},
      {"NormalAtTriangleVertices", 3},
  };
  for (const auto& e : kSkipped)
    if (e.keyword == k) return e.numbers;
  return 0;
}

}  // namespace

void write_medit_mesh(const std::filesystem::path& path, std::span<const Vec3> vertices,
                      std::span<const std::array<Index, 4>> tets, std::span<const int> tet_refs) {
  if (!tet_refs.empty() && tet_refs.size() != tets.size())
    throw InternalError("write_medit_mesh: " + std::to_string(tet_refs.size()) +
                        " references for " + std::to_string(tets.size()) + " tets");
  for (const auto& t : tets)
    for (const Index v : t)
      if (v < 0 || size_t(v) >= vertices.size())
        throw InternalError("write_medit_mesh: a tet vertex is not one of the " +
                            std::to_string(vertices.size()) + " vertices");
  write_file_atomically(path, [&](std::ostream& out) {
    std::string buf(kHeader);
    buf += "Vertices\n";
    append(buf, (long long)vertices.size());
    buf += '\n';
    for (const auto& p : vertices) {
      for (int d = 0; d < 3; ++d) {
        append(buf, p[d]);
        buf += ' ';
      }
      buf += "0\n";
      flush_if_full(buf, out);
    }
    buf += "Tetrahedra\n";
    append(buf, (long long)tets.size());
    buf += '\n';
    for (size_t t = 0; t < tets.size(); ++t) {
      for (const Index v : tets[t]) {
        append(buf, (long long)v + 1);
        buf += ' ';
      }
      append(buf, (long long)(tet_refs.empty() ? 0 : tet_refs[t]));
      buf += '\n';
      flush_if_full(buf, out);
    }
    buf += "End\n";
    flush_if_full(buf, out, true);
  });
}

void write_medit_sol(const std::filesystem::path& path, std::span<const double> sizes) {
  write_sol(path, sizes.size(), 1, [&](std::string& buf, size_t i) { append(buf, sizes[i]); });
}

void write_medit_sol(const std::filesystem::path& path, std::span<const metric::Metric> metrics) {
  write_sol(path, metrics.size(), 3, [&](std::string& buf, size_t i) {
    double c[6];
    metrics[i].to_mmg6(c);
    for (int k = 0; k < 6; ++k) {
      if (k > 0) buf += ' ';
      append(buf, c[k]);
    }
  });
}

MeditMesh read_medit_mesh(const std::filesystem::path& path) {
  Reader in(path);
  MeditMesh mesh;
  in.header();
  bool have_dimension = false, have_vertices = false, have_tets = false;
  for (;;) {
    const auto k = in.word();
    if (k.empty() || k == "End") break;
    if (k == "Dimension") {
      in.dimension();
      have_dimension = true;
      continue;
    }
    if (!have_dimension) in.fail("expected 'Dimension' before '" + std::string(k) + "'");
    if (k == "Vertices") {
      if (have_vertices) in.fail("a second 'Vertices' section");
      const size_t n = in.count("a vertex count", 8);
      mesh.vertices.resize(n);
      mesh.vertex_refs.resize(n);
      for (size_t i = 0; i < n; ++i) {
        for (int d = 0; d < 3; ++d) mesh.vertices[i][d] = in.real("a coordinate");
        mesh.vertex_refs[i] = int(in.integer("a vertex reference"));
      }
      have_vertices = true;
    } else if (k == "Tetrahedra") {
      if (have_tets) in.fail("a second 'Tetrahedra' section");
      if (!have_vertices) in.fail("'Tetrahedra' before 'Vertices'");
      const size_t m = in.count("a tetrahedron count", 10);
      mesh.tets.resize(m);
      mesh.tet_refs.resize(m);
      for (size_t t = 0; t < m; ++t) {
        for (int c = 0; c < 4; ++c) {
          const auto v = in.integer("a vertex index");
          if (v < 1 || size_t(v) > mesh.vertices.size())
            in.fail("vertex index " + std::to_string(v) + " is not in 1.." +
                    std::to_string(mesh.vertices.size()));
          mesh.tets[t][size_t(c)] = Index(v - 1);
        }
        mesh.tet_refs[t] = int(in.integer("a tetrahedron reference"));
      }
      have_tets = true;
    } else if (const int arity = skipped_arity(k); arity > 0) {
      const size_t n = in.count("an entry count", size_t(2 * arity));
      for (size_t i = 0; i < n * size_t(arity); ++i) in.real("a number");
    } else {
      in.fail("unknown keyword '" + std::string(k) + "'");
    }
  }
  if (!have_vertices) in.fail("no 'Vertices' section");
  return mesh;
}

MeditSolution read_medit_sol(const std::filesystem::path& path) {
  Reader in(path);
  in.header();
  if (in.word() != "Dimension") in.fail("expected 'Dimension'");
  in.dimension();
  if (in.word() != "SolAtVertices") in.fail("expected 'SolAtVertices'");
  const size_t n = in.count("a vertex count", 2);
  const auto fields = in.integer("a field count");
  if (fields != 1) in.fail(std::to_string(fields) + " fields per vertex (only 1 is read)");
  const auto type = in.integer("a field type");
  MeditSolution sol;
  if (type == 1) {
    sol.sizes.resize(n);
    for (auto& s : sol.sizes) s = in.real("a size");
  } else if (type == 3) {
    in.check_fits(n, 12, "a tensor count");
    sol.metrics.resize(n);
    for (auto& m : sol.metrics) {
      double c[6];
      for (double& v : c) v = in.real("a tensor component");
      m = metric::Metric::from_mmg6(c);
    }
  } else {
    in.fail("field type " + std::to_string(type) +
            " (only 1, a scalar, and 3, a tensor, are read)");
  }
  const auto end = in.word();
  if (!end.empty() && end != "End") in.fail("expected 'End', found '" + std::string(end) + "'");
  return sol;
}

}  // namespace octometric::io
