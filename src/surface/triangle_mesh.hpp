#pragma once
// The triangulated surface every stage reads: flat vertex and triangle arrays.
#include "core/types.hpp"

namespace octometric::surface {

struct TriangleMesh {
  Points V;     ///< #V by 3 vertex positions
  Triangles F;  ///< #F by 3 vertex indices, counter-clockwise seen from outside

  Index num_vertices() const { return static_cast<Index>(V.rows()); }
  Index num_triangles() const { return static_cast<Index>(F.rows()); }
  Vec3 vertex(Index v) const { return V.row(v).transpose(); }
  Vec3 corner(Index f, int c) const { return V.row(F(f, c)).transpose(); }
};

}  // namespace octometric::surface
