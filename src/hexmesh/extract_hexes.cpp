#include "hexmesh/extract_hexes.hpp"

#include "core/compact_vertices.hpp"
#include "hexmesh/quality.hpp"

namespace octometric::hexmesh {

HexSubmesh extract_hexes(const HexMesh& mesh, const std::vector<std::uint8_t>& keep, bool quality) {
  HexSubmesh sub;
  for (Index h = 0; h < mesh.hexes(); ++h)
    if (keep[size_t(h)]) sub.hex2old.push_back(h);
  const size_t kept = sub.hex2old.size();
  const auto [old2new, nv] = compact_vertices(mesh.vertices(), Index(kept), 8, [&](Index i, int c) {
    return mesh.H(sub.hex2old[size_t(i)], c);
  });
  sub.V.resize(nv, 3);
  for (Index v = 0; v < mesh.vertices(); ++v)
    if (old2new[size_t(v)] >= 0) sub.V.row(old2new[size_t(v)]) = mesh.V.row(v);
  sub.H.resize(Index(kept), 8);
  for (size_t i = 0; i < kept; ++i)
    for (int c = 0; c < 8; ++c) sub.H(Index(i), c) = old2new[size_t(mesh.H(sub.hex2old[i], c))];
  if (!quality) return sub;
  sub.scaled_jacobian.resize(kept);
  sub.level.resize(kept);
  for (size_t i = 0; i < kept; ++i) {
    sub.scaled_jacobian[i] = min_scaled_jacobian(mesh, sub.hex2old[i]);
    sub.level[i] = mesh.level[size_t(sub.hex2old[i])];
  }
  return sub;
}

}  // namespace octometric::hexmesh
