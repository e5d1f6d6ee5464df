#pragma once
// Writes an all-hex mesh (the overlay mesh of the hex stage, doc/design.md §8) as a VTK
// XML unstructured grid for ParaView: #V points, one VTK_HEXAHEDRON per row of H (corners
// in VTK order, as hexmesh::HexMesh keeps them), and any number of per-hex cell arrays
// (scaled Jacobian, inside flag, refinement level, ...). Written atomically (temporary
// file renamed into place).
#include <filesystem>
#include <vector>

#include "core/types.hpp"
#include "io/write_octree_vtu.hpp"

namespace octometric::io {

/// `V` #V by 3, `H` #H by 8 with ids in [0, #V); every field #H × components values.
/// Throws InternalError for an id out of range or a field of the wrong size (before
/// anything is written), octometric::Error naming `path` if the file cannot be written.
void write_hex_vtu(const std::filesystem::path& path, const Points& V, const Hexes& H,
                   const std::vector<CellField>& fields);

}  // namespace octometric::io
