#pragma once
// Some hexes of a HexMesh as a mesh of their own (the inside ones, for hex_interior.vtu).
#include <cstdint>
#include <vector>

#include "hexmesh/hex_mesh.hpp"

namespace octometric::hexmesh {

struct HexSubmesh {
  Points V;                             ///< #v by 3: the vertices the kept hexes use
  Hexes H;                              ///< #h by 8, VTK order, into V
  std::vector<Index> hex2old;           ///< #h: each kept hex's id in the whole mesh
  std::vector<double> scaled_jacobian;  ///< #h: smallest corner value (filled on request)
  std::vector<int> level;               ///< #h: refinement level (filled on request)
};

/// The hexes h with keep[h] != 0 (keep: #H) and the vertices they use, renumbered in
/// ascending order of their old ids; hexes in ascending order. With `quality`, also each
/// kept hex's smallest corner scaled Jacobian and level. O(#V + #H).
HexSubmesh extract_hexes(const HexMesh& mesh, const std::vector<std::uint8_t>& keep,
                         bool quality = false);

}  // namespace octometric::hexmesh
