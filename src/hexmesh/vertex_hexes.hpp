#pragma once
// Per vertex of a hex mesh, the hexes it is a corner of (CSR, hexes ascending).
#include <span>
#include <vector>

#include "hexmesh/hex_mesh.hpp"

namespace octometric::hexmesh {

struct VertexHexes {
  std::vector<size_t> start;  ///< #V + 1
  std::vector<Index> hex;     ///< the hexes of vertex v at [start[v], start[v + 1])

  std::span<const Index> around(Index v) const {
    return {hex.data() + start[size_t(v)], hex.data() + start[size_t(v) + 1]};
  }
};

/// O(#V + #H), deterministic.
VertexHexes vertex_hexes(const HexMesh& mesh);

/// Per vertex, whether it is a corner of one of `hexes` or of a hex within `rings` rings
/// of hexes (sharing a vertex) around them.
std::vector<char> vertices_near(const HexMesh& mesh, const VertexHexes& around,
                                const std::vector<Index>& hexes, int rings);

}  // namespace octometric::hexmesh
