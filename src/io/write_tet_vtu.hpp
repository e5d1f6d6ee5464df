#pragma once
// Writes a tetrahedral mesh (the TetGen stage's, `octometric tet`) as a VTK XML
// unstructured grid for ParaView: #V points, one VTK_TETRA per row of T, per-tet cell
// arrays (quality, dihedral angles, ...) and per-point arrays (the target size). Written
// atomically (temporary file renamed into place).
#include <filesystem>
#include <vector>

#include "core/types.hpp"
#include "io/write_octree_vtu.hpp"

namespace octometric::io {

/// #T by 4 node ids (the layout of tetmesh::Tets).
using TetCorners = Eigen::Matrix<Index, Eigen::Dynamic, 4, Eigen::RowMajor>;

/// `V` #V by 3, `T` #T by 4 with ids in [0, #V); every cell field #T × components values,
/// every point field #V × components values (same CellField type: name, components,
/// values, Int32 or Float64). Throws InternalError for an id out of range or a field of
/// the wrong size (before anything is written), octometric::Error naming `path` if the file
/// cannot be written.
void write_tet_vtu(const std::filesystem::path& path, const Points& V, const TetCorners& T,
                   const std::vector<CellField>& cell_fields,
                   const std::vector<CellField>& point_fields);

}  // namespace octometric::io
