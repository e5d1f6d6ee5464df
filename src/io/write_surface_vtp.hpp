#pragma once
// Writes the prepared surface as VTK XML PolyData for ParaView: the patch-split
// triangles with point data (Normals, k1, k2, t1, t2, source vertex id) and cell data
// (patch id), and the feature edges as line cells (patch -1, dihedral angle).
// Written atomically (temporary file renamed into place).
#include <filesystem>

#include "curvature/vertex_curvature.hpp"
#include "surface/features.hpp"
#include "surface/prepare_surface.hpp"

namespace octometric::io {

void write_surface_vtp(const std::filesystem::path& path, const surface::PreparedSurface& surf,
                       const surface::PatchSplit& split,
                       const curvature::VertexCurvature& curvature);

}  // namespace octometric::io
