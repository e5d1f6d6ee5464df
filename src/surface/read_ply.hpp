#pragma once
// PLY reader: ascii, binary_little_endian and binary_big_endian; element vertex with
// float/double x, y, z (other properties skipped), element face with a vertex_indices
// (or vertex_index) list; other elements skipped. Counts are checked against the file
// size before any allocation. Throws BadInput naming the file and line or byte offset.
#include <filesystem>

#include "surface/triangle_mesh.hpp"

namespace octometric::surface {

TriangleMesh read_ply(const std::filesystem::path& path);

}  // namespace octometric::surface
