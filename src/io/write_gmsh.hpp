#pragma once
// Gmsh exports of a field carried on a tetrahedral background mesh (doc/design.md §9),
// usable as a Gmsh background field:
//
//   Merge "field.msh";     // or "field.pos"
//   NewModel;              // keep the background mesh out of the model being meshed (for
//                          // a .msh, Gmsh 4.8 refuses a view on the current mesh as a
//                          // background field)
//   ... geometry ...
//   Field[1] = PostView; Field[1].ViewIndex = 0; Background Field = 1;
//
// - write_gmsh_pos: the parsed post-processing format, one `View "name" { ... };` per
//   field, each tet an SS (scalar tetrahedron: 12 coordinates, 4 values) or a TS (tensor
//   tetrahedron: 12 coordinates, 36 values). Values go node by node, and within a node
//   component by component; a tensor's 9 components are the full 3×3 matrix row by row
//   (xx xy xz yx yy yz zx zy zz). Per-tet values here: each node of a tet gets the tet's
//   value, so a view is constant per tet (Tchon: the metric is constant per cell).
// - write_gmsh_msh: MSH 4.1 ASCII ($MeshFormat 4.1 0 8), one volume entity (tag 1) whose
//   bounding box is the nodes', one node block and one element block of 4-node tets
//   (type 4), tags 1-based in order; then a $NodeData section per node field and an
//   $ElementData section per tet field (string tag: the name; real tag: time 0; integer
//   tags: time step 0, components, entity count). Gmsh numbers views in file order:
//   ViewIndex 0 is the first node field.
//
// Numbers are written in the shortest form that reads back to the same double
// (std::to_chars), so a file reproduces the values exactly. Files are written atomically
// (temporary file renamed into place). O(#tets · components) time.
#include <filesystem>
#include <string>
#include <vector>

#include "octree/tetrahedralise.hpp"

namespace octometric::io {

/// A named field of `components` (1: scalar, 9: tensor row-major) values per entity
/// (per tet or per node, as the writer says), entity-major: values.size() = #entities ×
/// components.
struct GmshField {
  std::string name;
  int components = 1;
  std::vector<double> values;
};

/// One view per entry of `tet_fields`, each with #tets × components values (components
/// 1 or 9). Throws InternalError (before anything is written) for a bad size, component
/// count, name with a '"' or a tet node out of range; octometric::Error naming `path` if
/// the file cannot be written.
void write_gmsh_pos(const std::filesystem::path& path, const octree::TetMesh& mesh,
                    const std::vector<GmshField>& tet_fields);

/// The mesh with `node_fields` (#nodes × components values each) as $NodeData and
/// `tet_fields` (#tets × components) as $ElementData, node fields first; components 1, 3
/// or 9. Every node of `mesh` is written, used by a tet or not. Same errors as
/// write_gmsh_pos.
void write_gmsh_msh(const std::filesystem::path& path, const octree::TetMesh& mesh,
                    const std::vector<GmshField>& node_fields,
                    const std::vector<GmshField>& tet_fields = {});

}  // namespace octometric::io
