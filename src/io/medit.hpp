#pragma once
// Medit files, as MMG reads and writes them (doc/design.md §9): the mesh (.mesh) and a
// solution at its vertices (.sol), ASCII, MeshVersionFormatted 2 (double precision).
//
//   .mesh: MeshVersionFormatted 2 / Dimension 3 / Vertices n, then n × "x y z ref" /
//          Tetrahedra m, then m × "v1 v2 v3 v4 ref" (vertices 1-based) / End
//   .sol:  MeshVersionFormatted 2 / Dimension 3 / SolAtVertices n / 1 type, then n
//          lines: type 1 = one size per vertex (isotropic), type 3 = a symmetric tensor of
//          6 components in the Medit order m11 m12 m22 m13 m23 m33 (metric::Metric::
//          to_mmg6) / End
//
// Writers give every number in the shortest form that reads back to the same double, so
// write → read is exact. Readers take keywords and numbers as whitespace-separated tokens
// ('#' starts a comment), accept the sections MMG writes besides (Edges, Triangles,
// Corners, Ridges, Required*, Normals, Tangents, ...) and skip them, and refuse malformed
// files (unknown keyword, missing or non-numeric entry, count beyond what the file can
// hold, vertex index out of range, dimension other than 3, a .sol of another kind) with
// BadInput naming the file and line. Files are written atomically. O(size) time.
#include <array>
#include <filesystem>
#include <span>
#include <vector>

#include "core/types.hpp"
#include "metric/tensor.hpp"

namespace octometric::io {

struct MeditMesh {
  std::vector<Vec3> vertices;
  std::vector<int> vertex_refs;            ///< #vertices
  std::vector<std::array<Index, 4>> tets;  ///< 0-based vertex ids
  std::vector<int> tet_refs;               ///< #tets
};

/// A solution at the vertices: either sizes (type 1) or metrics (type 3), the other empty.
struct MeditSolution {
  std::vector<double> sizes;
  std::vector<metric::Metric> metrics;
};

/// `tets` 0-based into `vertices`; `tet_refs` empty (all 0) or one per tet; vertex
/// references 0. Throws InternalError for an id out of range or a size mismatch (nothing
/// written), octometric::Error naming `path` if it cannot be written.
void write_medit_mesh(const std::filesystem::path& path, std::span<const Vec3> vertices,
                      std::span<const std::array<Index, 4>> tets,
                      std::span<const int> tet_refs = {});
/// SolAtVertices of type 1, one size per vertex.
void write_medit_sol(const std::filesystem::path& path, std::span<const double> sizes);
/// SolAtVertices of type 3, one metric per vertex, in the Medit component order.
void write_medit_sol(const std::filesystem::path& path, std::span<const metric::Metric> metrics);

/// Vertices and tetrahedra (other sections skipped). BadInput as described above.
MeditMesh read_medit_mesh(const std::filesystem::path& path);
/// A .sol of one field per vertex, type 1 or 3 (a tensor is not checked to be SPD).
MeditSolution read_medit_sol(const std::filesystem::path& path);

}  // namespace octometric::io
