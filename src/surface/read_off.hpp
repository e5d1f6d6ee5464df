#pragma once
// OFF reader: optional header word ([ST][C][N]OFF: the extra per-vertex values of
// COFF/NOFF/STOFF are skipped; 4OFF, nOFF and OFF BINARY are refused), '#' comments, a
// counts line `nv nf [ne]` (also on the header line), one vertex per line, one face per
// line `k i0 .. ik-1 [colour...]` with 0-based indices, fanned into triangles. The counts
// are checked against the file size before any allocation. nf = 0 is not an error.
// Throws BadInput naming the file and line. O(file size); read into memory once.
#include <filesystem>

#include "surface/triangle_mesh.hpp"

namespace octometric::surface {

TriangleMesh read_off(const std::filesystem::path& path);

}  // namespace octometric::surface
