#pragma once
// The all-hex mesh handed to the analysis-code writers (write_hex_msh, write_hex_exodus):
// nodes, hexes in VTK order, optionally the boundary quads, and per-hex scalar fields.
// Borrowed, not owned: the writers read it during the call only.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/types.hpp"
#include "io/write_octree_vtu.hpp"

namespace octometric::io {

struct HexMeshData {
  const Points* V = nullptr;  ///< #V by 3
  const Hexes* H = nullptr;   ///< #H by 8 ids into V, VTK order, positively oriented
  /// Optional #Q by 4 ids into V: the boundary faces, outward (counter-clockwise seen
  /// from outside). Null: no boundary is written.
  const Quads* boundary = nullptr;
  /// Per-hex scalars (1 component, #H values each), e.g. "scaled_jacobian"; distinct
  /// non-empty names without '"' or line ends. `integer` fields are written as integers
  /// where the format has them.
  std::vector<CellField> hex_fields;
};

namespace detail {

/// Throws InternalError "<who>: ..." for a missing V or H, an id out of range, or a field
/// of the wrong size, component count or name; O(#H + #Q + fields).
void check_hex_mesh_data(const HexMeshData& mesh, const char* who);

/// The size in bytes of `file`, the file just written for `target` (the same or its
/// temporary sibling). Throws octometric::Error naming `target` if `file` is missing or
/// empty: some writers (VTK's Exodus writer) report failure no other way.
std::uintmax_t written_size(const std::filesystem::path& file, const std::filesystem::path& target);
inline std::uintmax_t written_size(const std::filesystem::path& file) {
  return written_size(file, file);
}

}  // namespace detail

}  // namespace octometric::io
