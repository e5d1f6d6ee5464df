#pragma once
// Reads a triangulated surface from any supported file, chosen by extension
// (.stl, .obj, .off, .ply, .vtp; case-insensitive). Throws BadInput naming the file for a
// missing file, a directory, an empty file, an unknown extension or malformed content.
#include <filesystem>

#include "surface/triangle_mesh.hpp"

namespace octometric::io {

surface::TriangleMesh read_surface(const std::filesystem::path& path);

/// VTK XML PolyData reader (triangles; polygons fanned; strips split). Strict: NaN/Inf
/// coordinates, out-of-range ids and unreadable XML are BadInput.
surface::TriangleMesh read_vtp(const std::filesystem::path& path);

/// Throws BadInput unless `path` is an existing, non-empty regular file.
void check_input_file(const std::filesystem::path& path);

}  // namespace octometric::io
