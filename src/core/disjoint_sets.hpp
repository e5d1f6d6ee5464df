#pragma once
// Union–find on a flat parent array (parent[i] == i for a root), with path halving. The
// root of a set is its lowest index, so both the partition and the roots are the same
// whatever order the unions come in: results stay deterministic.
#include <numeric>
#include <utility>
#include <vector>

#include "core/types.hpp"

namespace octometric {

/// Parent array of n singletons.
inline std::vector<Index> singleton_sets(Index n) {
  std::vector<Index> parent(static_cast<size_t>(n));
  std::iota(parent.begin(), parent.end(), Index(0));
  return parent;
}

/// Root (lowest index) of x's set.
inline Index find_root(std::vector<Index>& parent, Index x) {
  while (parent[size_t(x)] != x) {
    parent[size_t(x)] = parent[size_t(parent[size_t(x)])];
    x = parent[size_t(x)];
  }
  return x;
}

/// Joins the sets of a and b; false if they were one set already.
inline bool unite_sets(std::vector<Index>& parent, Index a, Index b) {
  a = find_root(parent, a);
  b = find_root(parent, b);
  if (a == b) return false;
  if (a < b) std::swap(a, b);
  parent[size_t(a)] = b;
  return true;
}

}  // namespace octometric
