#pragma once
// Wavefront OBJ reader: `v x y z [w ...]` (values past z ignored) and `f a b c ...` with
// corners a, a/b, a//c or a/b/c; negative indices are relative to the vertices read so
// far; polygons are fanned into triangles. Other statements (vt, vn, g, o, s, usemtl,
// mtllib, l, ...) and '#' comments are ignored. A file with no faces is not an error.
// Throws BadInput naming the file and line for indices out of range (0, past the last
// vertex, or relative before the first), faces of fewer than 3 corners, garbage and
// NaN/Inf coordinates. O(file size); the file is read into memory once.
#include <filesystem>

#include "surface/triangle_mesh.hpp"

namespace octometric::surface {

TriangleMesh read_obj(const std::filesystem::path& path);

}  // namespace octometric::surface
