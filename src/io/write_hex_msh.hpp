#pragma once
// Writes an all-hex mesh as Gmsh MSH 4.1 ASCII ($MeshFormat 4.1 0 8), for Gmsh itself and
// for analysis codes that read Gmsh meshes, the boundary quads tagged for boundary
// conditions:
//
//   $PhysicalNames  3 1 "solid"; with a boundary also 2 2 "boundary"
//   $Entities       one volume (tag 1, physical 1), with a boundary one surface (tag 1,
//                   physical 2) bounding it; bounding boxes from the nodes
//   $Nodes          one block on the volume, node tags 1..#V in row order
//   $Elements       the hexes (type 5) as tags 1..#H on the volume, then the boundary
//                   quads (type 3) as tags #H+1..#H+#Q on the surface
//   $ElementData    one section per hex field: string tag the name, real tag time 0,
//                   integer tags time step 0, 1 component, #H values; integer fields
//                   as integers
//
// Gmsh's 8-node hexahedron orders its corners as VTK_HEXAHEDRON does (bottom face
// counter-clockwise seen from above, then the top face above it), so rows of H are
// written as they are; a 4-node quad's normal follows its node order by the right-hand
// rule, so outward quads stay outward. Numbers are written in the shortest form that
// reads back to the same double. Written atomically (temporary file renamed into place);
// O(#V + #H + #Q + fields · #H).
#include <cstdint>
#include <filesystem>

#include "io/hex_mesh_output.hpp"

namespace octometric::io {

/// Returns the size of the file written, in bytes. Throws InternalError (before anything
/// is written) for the cases of detail::check_hex_mesh_data; octometric::Error naming
/// `path` if the file cannot be written.
std::uintmax_t write_hex_msh(const std::filesystem::path& path, const HexMeshData& mesh);

}  // namespace octometric::io
