#pragma once
// PLY reader: ascii, binary_little_endian and binary_big_endian. Element vertex needs
// scalar x, y, z of any numeric type (float/double usually); other properties, lists
// included, are skipped. Element face needs a list vertex_indices (or vertex_index) of
// integer count and index types; polygons are fanned. Other elements are skipped. Every
// element count is checked against the file size before any allocation. A file without
// faces is not an error. Throws BadInput naming the file and the line (header, ascii
// body) or byte offset (binary body). O(file size); read into memory once.
#include <filesystem>

#include "surface/triangle_mesh.hpp"

namespace octometric::surface {

TriangleMesh read_ply(const std::filesystem::path& path);

}  // namespace octometric::surface
