#include "hexmesh/vertex_hexes.hpp"

namespace octometric::hexmesh {

VertexHexes vertex_hexes(const HexMesh& mesh) {
  VertexHexes vh{std::vector<size_t>(size_t(mesh.vertices()) + 1, 0), {}};
  for (Index h = 0; h < mesh.hexes(); ++h)
    for (int c = 0; c < 8; ++c) ++vh.start[size_t(mesh.H(h, c)) + 1];
  for (size_t v = 0; v < size_t(mesh.vertices()); ++v) vh.start[v + 1] += vh.start[v];
  vh.hex.resize(vh.start.back());
  std::vector<size_t> next(vh.start.begin(), vh.start.end() - 1);
  for (Index h = 0; h < mesh.hexes(); ++h)
    for (int c = 0; c < 8; ++c) vh.hex[next[size_t(mesh.H(h, c))]++] = h;
  return vh;
}

}  // namespace octometric::hexmesh
