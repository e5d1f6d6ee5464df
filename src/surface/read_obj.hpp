#pragma once
// Wavefront OBJ reader: `v x y z` and `f a b c ...` (a/b/c, a//c, negative relative
// indices; polygons fanned into triangles); other records are ignored.
// Throws BadInput naming the file and line for out-of-range indices, garbage, NaN/Inf.
#include <filesystem>

#include "surface/triangle_mesh.hpp"

namespace octometric::surface {

TriangleMesh read_obj(const std::filesystem::path& path);

}  // namespace octometric::surface
