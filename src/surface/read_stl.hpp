#pragma once
// STL reader, ASCII and binary. The format is told by content and size, not by the
// word "solid" (binary files often start with it): a file whose size equals
// 84 + 50 * count (count = the little-endian uint32 at byte 80) is binary, any other must
// parse as ASCII (keywords in any case, several solids, polygons fanned).
// Every triangle gets three fresh vertices (STL shares none): #V = 3 #F, F(t) = 3t..3t+2;
// weld afterwards. A file with no facets gives an empty mesh, not an error.
// Throws BadInput naming the file and the line (ASCII) or byte offset (binary) for an
// empty or truncated file, a count that disagrees with the size, garbage tokens, NaN/Inf
// coordinates. O(file size) time; the file is read into memory once.
#include <filesystem>

#include "surface/triangle_mesh.hpp"

namespace octometric::surface {

TriangleMesh read_stl(const std::filesystem::path& path);

/// Writes a binary STL (little-endian floats, unit normals from the triangles'
/// orientation, header not starting with "solid"), atomically (see write_file_atomically).
/// Precondition: every index of mesh.F is a valid vertex (checked by OM_ASSERT).
void write_stl_binary(const std::filesystem::path& path, const TriangleMesh& mesh);

}  // namespace octometric::surface
