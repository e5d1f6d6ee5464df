#pragma once
// Writes an all-hex mesh as Exodus II (through VTK's vtkExodusIIWriter) for the analysis
// codes that read it (Sierra, MOOSE, Cubit, ParaView):
//
//   - one element block, id 1, named "solid", of HEX8 elements: the rows of H in order
//     (VTK_HEXAHEDRON's corner order is Exodus' HEX8 order); element and node numbers
//     (global ids) 1..#H and 1..#V;
//   - with boundary quads, one side set, id 1, named "boundary ID: 1" (vtkExodusIIWriter
//     reads a set's id from its name): each quad as the side of the hex it bounds, found
//     by its corners; where two hexes share it, the one whose face runs the same way
//     round, so an outward quad picks the hex inside;
//   - each hex field as an element variable of that name, in double precision; integer
//     fields too, Exodus element variables being reals.
//
// Written atomically: to a temporary file beside `path`, renamed into place.
// O(#V + #H log #H + #Q log #H + fields · #H).
#include <cstdint>
#include <filesystem>

#include "io/hex_mesh_output.hpp"

namespace octometric::io {

/// Returns the size of the file written, in bytes. Throws InternalError (before anything
/// is written) for the cases of detail::check_hex_mesh_data and for a boundary quad that
/// is no face of any hex; octometric::Error naming `path` if VTK reports an error or leaves
/// no file, or the file cannot be renamed into place (no temporary file is left behind).
std::uintmax_t write_hex_exodus(const std::filesystem::path& path, const HexMeshData& mesh);

}  // namespace octometric::io
