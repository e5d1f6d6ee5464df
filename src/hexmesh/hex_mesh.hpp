#pragma once
// The all-hex mesh of the overlay stage (Tchon §5; doc/design.md §8) on flat arrays:
// #V by 3 points, #H by 8 hexes in VTK_HEXAHEDRON order (corners 0–3 the bottom face
// counter-clockwise seen from above, 4–7 the top face above them), a refinement level per
// hex, and per vertex which faces of the grid's box it lies on (so relocation keeps box
// vertices on their faces, edges and corners).
#include <cstdint>
#include <vector>

#include "core/types.hpp"

namespace octometric::hexmesh {

/// Local faces of a hex, each counter-clockwise seen from outside (outward normal by the
/// right-hand rule): -z, +z, -y, +x, +y, -x for the unit cube in VTK order.
inline constexpr int kHexFace[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                       {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
/// Local edges of a hex: bottom ring, top ring, then the four verticals.
inline constexpr int kHexEdge[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                        {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};

/// Bit k of HexMesh::on_box: the vertex lies on face k of the grid's box, in the order
/// -x, +x, -y, +y, -z, +z (bit 2a for the low side of axis a, 2a+1 for the high side).
enum BoxFace : std::uint8_t {
  low_x = 1u << 0,
  high_x = 1u << 1,
  low_y = 1u << 2,
  high_y = 1u << 3,
  low_z = 1u << 4,
  high_z = 1u << 5
};

struct HexMesh {
  Points V;                          ///< #V by 3
  Hexes H;                           ///< #H by 8, VTK order, positive orientation
  std::vector<int> level;            ///< #H: refinement level (0 for the grid's hexes)
  std::vector<std::uint8_t> on_box;  ///< #V: BoxFace bits
  Box3 box;                          ///< the grid's box

  Index vertices() const { return Index(V.rows()); }
  Index hexes() const { return Index(H.rows()); }
};

/// The unique quads of a mesh. quad(q) is listed as seen from outside face2hex(q, 0)
/// (counter-clockwise, starting at its smallest vertex id); face2hex(q, 1) is the hex on
/// the other side, or -1 on the mesh's boundary. hex2face(h, f) is the quad of local face
/// f (kHexFace order). Sorted by the quad's sorted vertex ids: deterministic, O(#H log #H).
struct HexFaces {
  Quads quad;                                                         ///< #Q by 4
  Eigen::Matrix<Index, Eigen::Dynamic, 2, Eigen::RowMajor> face2hex;  ///< #Q by 2
  Eigen::Matrix<Index, Eigen::Dynamic, 6, Eigen::RowMajor> hex2face;  ///< #H by 6
};
HexFaces build_faces(const HexMesh& mesh);

/// The unique edges (a < b), sorted lexicographically: deterministic, O(#H log #H).
Edges build_edges(const HexMesh& mesh);

}  // namespace octometric::hexmesh
