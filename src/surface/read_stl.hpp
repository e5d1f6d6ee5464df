#pragma once
// STL reader, ASCII and binary. The format is told by content and size, not by the
// word "solid" (binary files often start with it): a file whose size equals
// 84 + 50 * count (count = the uint32 at byte 80) is binary, any other must parse as ASCII.
// Every triangle gets three fresh vertices (STL shares none); weld afterwards.
// Throws BadInput naming the file and the line (ASCII) or byte offset (binary) for a
// truncated file, a count that disagrees with the size, garbage tokens, NaN/Inf.
#include <filesystem>

#include "surface/triangle_mesh.hpp"

namespace octometric::surface {

TriangleMesh read_stl(const std::filesystem::path& path);

/// Writes a binary STL (little-endian, normals from the triangles' orientation).
void write_stl_binary(const std::filesystem::path& path, const TriangleMesh& mesh);

}  // namespace octometric::surface
