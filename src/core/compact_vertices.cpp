#include "core/compact_vertices.hpp"

namespace octometric::detail {

Index number_marked_vertices(std::vector<Index>& old2new) {
  Index next = 0;
  for (Index& id : old2new)
    if (id >= 0) id = next++;
  return next;
}

}  // namespace octometric::detail
