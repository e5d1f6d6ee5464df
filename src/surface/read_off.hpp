#pragma once
// OFF reader (OFF header, counts, vertices, faces of any arity fanned into triangles,
// '#' comments). Counts are checked against the file size before any allocation.
// Throws BadInput naming the file and line.
#include <filesystem>

#include "surface/triangle_mesh.hpp"

namespace octometric::surface {

TriangleMesh read_off(const std::filesystem::path& path);

}  // namespace octometric::surface
