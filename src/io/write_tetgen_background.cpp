#include "io/write_tetgen_background.hpp"

#include <charconv>
#include <cmath>
#include <ostream>
#include <system_error>
#include <vector>

#include "core/error.hpp"
#include "core/output_files.hpp"
#include "io/text_buffer.hpp"

namespace octometric::io {
namespace {

using detail::append;
using detail::flush_if_full;

}  // namespace

std::filesystem::path tetgen_background_file(const std::filesystem::path& base,
                                             const std::string& suffix) {
  auto p = base;
  p += suffix;
  return p;
}

void write_tetgen_background(const std::filesystem::path& base, const octree::TetMesh& mesh,
                             std::span<const double> sizes) {
  const size_t n = mesh.nodes.size();
  if (sizes.size() != n)
    throw InternalError("write_tetgen_background: " + std::to_string(sizes.size()) + " sizes for " +
                        std::to_string(n) + " nodes");
  for (const double h : sizes)
    if (!(h > 0) || !std::isfinite(h))
      throw InternalError("write_tetgen_background: a size is not positive and finite");
  for (const auto& t : mesh.tets)
    for (const Index v : t)
      if (v < 0 || size_t(v) >= n)
        throw InternalError("write_tetgen_background: a tet node is not one of the " +
                            std::to_string(n) + " nodes");

  const auto node_path = tetgen_background_file(base, ".b.node");
  const auto ele_path = tetgen_background_file(base, ".b.ele");
  const auto mtr_path = tetgen_background_file(base, ".b.mtr");
  std::vector<std::filesystem::path> written;
  try {
    write_file_atomically(node_path, [&](std::ostream& out) {
      std::string buf;
      append(buf, (long long)n);
      buf += " 3 0 0\n";
      for (size_t i = 0; i < n; ++i) {
        append(buf, (long long)i + 1);
        for (int d = 0; d < 3; ++d) {
          buf += ' ';
          append(buf, mesh.nodes[i][d]);
        }
        buf += '\n';
        flush_if_full(buf, out);
      }
      flush_if_full(buf, out, true);
    });
    written.push_back(node_path);
    write_file_atomically(ele_path, [&](std::ostream& out) {
      std::string buf;
      append(buf, (long long)mesh.tets.size());
      buf += " 4 0\n";
      for (size_t t = 0; t < mesh.tets.size(); ++t) {
        append(buf, (long long)t + 1);
        for (const Index v : mesh.tets[t]) {
          buf += ' ';
          append(buf, (long long)v + 1);
        }
        buf += '\n';
        flush_if_full(buf, out);
      }
      flush_if_full(buf, out, true);
    });
    written.push_back(ele_path);
    write_file_atomically(mtr_path, [&](std::ostream& out) {
      std::string buf;
      append(buf, (long long)n);
      buf += " 1\n";
      for (const double h : sizes) {
        append(buf, h);
        buf += '\n';
        flush_if_full(buf, out);
      }
      flush_if_full(buf, out, true);
    });
  } catch (...) {
    std::error_code ec;
    for (const auto& p : written) std::filesystem::remove(p, ec);
    throw;
  }
}

}  // namespace octometric::io
