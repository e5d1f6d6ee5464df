#pragma once
// TetGen background mesh (TetGen 1.5 manual, §5.2 file formats; used by `tetgen -m`,
// which reads NAME.b.node, NAME.b.ele and NAME.b.mtr beside NAME.poly / NAME.smesh):
//
//   NAME.b.node: "<#points> 3 0 0", then "<i> <x> <y> <z>" per point, i from 1
//   NAME.b.ele:  "<#tets> 4 0", then "<j> <n1> <n2> <n3> <n4>" per tet, nodes 1-based
//   NAME.b.mtr:  "<#points> 1", then one size per point, in point order
//
// Numbers in the shortest form that reads back to the same double. Each file is written
// atomically; if one fails, the ones already written by this call are removed. O(size).
#include <filesystem>
#include <span>
#include <string>

#include "octree/tetrahedralise.hpp"

namespace octometric::io {

/// The three files for `mesh` with `sizes` (#nodes, each > 0 and finite), named
/// `base` + ".b.node" / ".b.ele" / ".b.mtr" (`base` = a path without extension, e.g.
/// out/field). Throws InternalError for a size count or tet node out of range (nothing
/// written), octometric::Error naming the file if one cannot be written.
void write_tetgen_background(const std::filesystem::path& base, const octree::TetMesh& mesh,
                             std::span<const double> sizes);

/// base + suffix (".b.node", ...), the way write_tetgen_background names its files.
std::filesystem::path tetgen_background_file(const std::filesystem::path& base,
                                             const std::string& suffix);

}  // namespace octometric::io
