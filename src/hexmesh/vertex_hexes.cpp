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

std::vector<char> vertices_near(const HexMesh& mesh, const VertexHexes& around,
                                const std::vector<Index>& hexes, int rings) {
  std::vector<char> near(size_t(mesh.vertices()), 0);
  std::vector<Index> front;
  const auto reach = [&](Index v) {
    if (near[size_t(v)]) return;
    near[size_t(v)] = 1;
    front.push_back(v);
  };
  for (const Index h : hexes)
    for (int c = 0; c < 8; ++c) reach(mesh.H(h, c));
  for (int ring = 0; ring < rings; ++ring) {
    const std::vector<Index> ring_front = std::move(front);
    front.clear();
    for (const Index v : ring_front)
      for (const Index h : around.around(v))
        for (int c = 0; c < 8; ++c) reach(mesh.H(h, c));
  }
  return near;
}

}  // namespace octometric::hexmesh
