#pragma once
// Vertex compaction: the vertices that a set of elements (triangles, tets, hexes) uses,
// renumbered 0, 1, ... in ascending order of their old index, so that the elements can
// be rewritten over those vertices alone and the kept vertices keep their input order.
// One pass over the element corners and one over the vertices: O(#elements · corners +
// #vertices) time, #vertices indices of memory.
#include <cstddef>
#include <vector>

#include "core/assert.hpp"
#include "core/types.hpp"

namespace octometric {

struct VertexCompaction {
  /// #vertices (the input count): the new index of each vertex, or -1 for a vertex that
  /// no element uses. Increasing over the used vertices, and old2new[v] <= v, so rows can
  /// be moved down in place in ascending v.
  std::vector<Index> old2new;
  Index kept = 0;  ///< vertices used by an element: the new indices are [0, kept)
};

namespace detail {
/// Numbers the entries of `old2new` that are not −1 in ascending order (the marking pass
/// of compact_vertices sets them to 0); returns how many there are.
Index number_marked_vertices(std::vector<Index>& old2new);
}  // namespace detail

/// The compaction of `vertices` vertices under `elements` elements of `corners` corners
/// each, `vertex_of(e, c)` (Index e in [0, elements), int c in [0, corners)) being the
/// old index of element e's corner c, in [0, vertices) (InternalError otherwise). The
/// elements may be any subset or mapping of a mesh's: e.g. only the kept hexes, or the
/// corners mapped to their weld representatives.
template <class VertexOf>
VertexCompaction compact_vertices(Index vertices, Index elements, int corners,
                                  VertexOf&& vertex_of) {
  VertexCompaction out;
  out.old2new.assign(std::size_t(vertices), -1);
  for (Index e = 0; e < elements; ++e)
    for (int c = 0; c < corners; ++c) {
      const Index v = vertex_of(e, c);
      OM_ASSERT(v >= 0 && v < vertices, "compact_vertices: element vertex index out of range");
      out.old2new[std::size_t(v)] = 0;
    }
  out.kept = detail::number_marked_vertices(out.old2new);
  return out;
}

}  // namespace octometric
