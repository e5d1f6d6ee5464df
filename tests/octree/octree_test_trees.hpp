#pragma once
// Trees for the octree tests: random refinements from a fixed seed (std::mt19937 raw
// output mapped by hand, so every standard library gives the same trees) and brute-force
// references that test the fast algorithms against their definitions.
#include <cstdint>
#include <cstdlib>
#include <random>
#include <vector>

#include "octree/linear_octree.hpp"
#include "octree/octant.hpp"

namespace octometric::octree::test_trees {

/// Uniform-enough integer in [0, n) from raw 32-bit output (modulo bias is irrelevant here;
/// std::uniform_int_distribution is not the same across standard libraries).
inline std::uint32_t below(std::mt19937& rng, std::uint32_t n) {
  return std::uint32_t(rng() % n);
}
/// Raw 32 bits (mt19937's result_type may be wider than 32 bits).
inline std::uint32_t next32(std::mt19937& rng) {
  return std::uint32_t(rng());
}

/// `rounds` passes, each marking every leaf above `max_level` with probability percent/100.
inline LinearOctree random_tree(std::uint32_t seed, int rounds, std::uint32_t percent,
                                int max_level) {
  std::mt19937 rng(seed);
  LinearOctree t;
  for (int r = 0; r < rounds; ++r) {
    std::vector<char> mark(size_t(t.size()), 0);
    for (Index i = 0; i < t.size(); ++i)
      mark[size_t(i)] = t.leaf(i).level < max_level && below(rng, 100) < percent;
    t.refine(mark);
  }
  return t;
}

/// Refines around `points` random points, each down to a level drawn in [2, max_level]:
/// deep narrow spikes beside coarse leaves — far from balanced.
inline LinearOctree spiky_tree(std::uint32_t seed, int points, int max_level) {
  std::mt19937 rng(seed);
  LinearOctree t;
  for (int p = 0; p < points; ++p) {
    const std::uint32_t x = next32(rng) & (kRootLength - 1);
    const std::uint32_t y = next32(rng) & (kRootLength - 1);
    const std::uint32_t z = next32(rng) & (kRootLength - 1);
    const int level = 2 + int(below(rng, std::uint32_t(max_level - 1)));
    for (;;) {
      const Index j = t.find_leaf(x, y, z);
      if (t.leaf(j).level >= level) break;
      std::vector<char> mark(size_t(t.size()), 0);
      mark[size_t(j)] = 1;
      t.refine(mark);
    }
  }
  return t;
}

/// Leaves adjacent to leaf i by the definition: all pairs.
inline std::vector<Index> brute_neighbours(const LinearOctree& t, Index i, Connectivity c) {
  std::vector<Index> out;
  for (Index j = 0; j < t.size(); ++j)
    if (j != i && adjacent(t.leaf(i), t.leaf(j), c)) out.push_back(j);
  return out;
}

/// Marks the coarser leaf of every adjacent pair more than one level apart; none: balanced.
inline std::vector<char> brute_violations(const LinearOctree& t, Connectivity c, bool& any) {
  std::vector<char> mark(size_t(t.size()), 0);
  any = false;
  for (Index i = 0; i < t.size(); ++i)
    for (Index j = i + 1; j < t.size(); ++j) {
      const Octant &a = t.leaf(i), &b = t.leaf(j);
      if (std::abs(a.level - b.level) > 1 && adjacent(a, b, c)) {
        mark[size_t(a.level < b.level ? i : j)] = 1;
        any = true;
      }
    }
  return mark;
}

inline bool brute_is_balanced(const LinearOctree& t, Connectivity c) {
  bool any = false;
  brute_violations(t, c, any);
  return !any;
}

/// Reference balance: refine the coarser leaf of every violating pair until none is left.
inline LinearOctree brute_balance(LinearOctree t, Connectivity c) {
  for (;;) {
    bool any = false;
    const auto mark = brute_violations(t, c, any);
    if (!any) return t;
    t.refine(mark);
  }
}

}  // namespace octometric::octree::test_trees
