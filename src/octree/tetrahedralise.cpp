#include "octree/tetrahedralise.hpp"

#include <algorithm>
#include <compare>
#include <cstdint>

#include "core/assert.hpp"

namespace octometric::octree {
namespace {

// Index-space points at twice the resolution (so leaf and face centres are integers).
struct Key {
  std::uint32_t x = 0, y = 0, z = 0;
  auto operator<=>(const Key&) const = default;
};

Key make_key(std::uint32_t a0, std::uint32_t a1, std::uint32_t a2) {
  return {a0, a1, a2};
}

Key add(const Key& k, int axis, std::uint32_t d) {
  Key r = k;
  (axis == 0 ? r.x : axis == 1 ? r.y : r.z) += d;
  return r;
}

Key midpoint(const Key& a, const Key& b) {
  return {(a.x + b.x) / 2, (a.y + b.y) / 2, (a.z + b.z) / 2};
}

bool is_even(const Key& k) {
  return ((k.x | k.y | k.z) & 1u) == 0;
}

class SortedKeys {
 public:
  explicit SortedKeys(std::vector<Key> keys) : keys_(std::move(keys)) {
    std::sort(keys_.begin(), keys_.end());
    keys_.erase(std::unique(keys_.begin(), keys_.end()), keys_.end());
  }
  Index find(const Key& k) const {
    const auto it = std::lower_bound(keys_.begin(), keys_.end(), k);
    return it != keys_.end() && *it == k ? Index(it - keys_.begin()) : -1;
  }
  bool contains(const Key& k) const { return find(k) >= 0; }
  Index id(const Key& k) const {
    const Index i = find(k);
    OM_ASSERT(i >= 0, "tetrahedralise: a node missing from its set");
    return i;
  }
  const std::vector<Key>& keys() const { return keys_; }

 private:
  std::vector<Key> keys_;
};

// A face unit: the square [lo, lo + t·(e_u + e_v)] in the plane normal to `axis`.
struct Unit {
  Key lo;
  int axis = 0;
  std::uint32_t t = 0;
  Key corner(int i) const {  // 0..3 counter-clockwise in (u, v)
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    Key k = lo;
    if (i == 1 || i == 2) k = add(k, u, t);
    if (i == 2 || i == 3) k = add(k, v, t);
    return k;
  }
  Key centre() const {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    return add(add(lo, u, t / 2), v, t / 2);
  }
};

// The units on the six faces of a leaf (anchor a, edge s, both doubled).
template <typename F>
void for_each_unit(const Key& a, std::uint32_t s, const SortedKeys& corners, F&& f) {
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const Key lo = side ? add(a, axis, s) : a;
      const Unit face{lo, axis, s};
      // A face centre that is an octree corner means four finer leaves across.
      if (s >= 4 && corners.contains(face.centre())) {
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        for (int q = 0; q < 4; ++q) {
          Key k = lo;
          if (q & 1) k = add(k, u, s / 2);
          if (q & 2) k = add(k, v, s / 2);
          f(Unit{k, axis, s / 2});
        }
      } else {
        f(face);
      }
    }
}

// The octree corners strictly inside segment a–b, in order from a (they sit at dyadic
// points: a corner at a quarter implies one at the middle).
void hanging(const Key& a, const Key& b, const SortedKeys& corners, std::vector<Key>& out) {
  const Key m = midpoint(a, b);
  if (!is_even(m) || !corners.contains(m)) return;
  hanging(a, m, corners, out);
  out.push_back(m);
  hanging(m, b, corners, out);
}

// The boundary of a unit, counter-clockwise in (u, v): corners and hanging nodes.
void unit_boundary(const Unit& unit, const SortedKeys& corners, std::vector<Key>& out) {
  out.clear();
  for (int i = 0; i < 4; ++i) {
    const Key a = unit.corner(i), b = unit.corner((i + 1) % 4);
    out.push_back(a);
    hanging(a, b, corners, out);
  }
}

Vec3 world(const Frame& frame, const Key& k) {
  return frame.origin + 0.5 * frame.unit() * Vec3(double(k.x), double(k.y), double(k.z));
}

bool kept(const std::vector<char>& keep, Index i) {
  return keep.empty() || keep[size_t(i)];
}

void check_keep(const LinearOctree& tree, const std::vector<char>& keep) {
  OM_ASSERT(keep.empty() || keep.size() == size_t(tree.size()),
            "tetrahedralise: keep must have one flag per leaf");
}

Key anchor(const Octant& o) {
  return make_key(2 * o.x, 2 * o.y, 2 * o.z);
}

double signed_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return (b - a).dot((c - a).cross(d - a));
}

std::array<Index, 4> oriented(std::array<Index, 4> t, const std::vector<Vec3>& nodes) {
  if (signed_volume(nodes[size_t(t[0])], nodes[size_t(t[1])], nodes[size_t(t[2])],
                    nodes[size_t(t[3])]) < 0)
    std::swap(t[2], t[3]);
  return t;
}

// The octree corners of all leaves, in doubled index coordinates.
SortedKeys all_leaf_corners(const LinearOctree& tree) {
  std::vector<Key> keys;
  keys.reserve(size_t(tree.size()) * 8);
  for (const auto& o : tree.leaves()) {
    const Key a = anchor(o);
    const std::uint32_t s = 2 * o.length();
    for (int c = 0; c < 8; ++c)
      keys.push_back(make_key(a.x + (c & 1 ? s : 0), a.y + (c & 2 ? s : 0), a.z + (c & 4 ? s : 0)));
  }
  return SortedKeys(std::move(keys));
}

// Pass 1: the tet count per kept leaf, as offsets (#leaves + 1: leaf i's tets are
// [offset[i], offset[i + 1])), and the centres of the fanned units (a unit with hanging
// nodes: one tet per boundary edge; otherwise 2).
SortedKeys count_tets(const LinearOctree& tree, const std::vector<char>& keep,
                      const SortedKeys& corners, std::vector<std::int64_t>& offset) {
  const Index n = tree.size();
  offset.assign(size_t(n) + 1, 0);
  std::vector<std::vector<Key>> centres_per_thread;
#pragma omp parallel
  {
    std::vector<Key> boundary, centres;
#pragma omp for schedule(static)
    for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(n); ++i) {
      if (!kept(keep, Index(i))) continue;
      const auto& o = tree.leaf(Index(i));
      std::int64_t count = 0;
      for_each_unit(anchor(o), 2 * o.length(), corners, [&](const Unit& unit) {
        unit_boundary(unit, corners, boundary);
        if (boundary.size() == 4) {
          count += 2;
        } else {
          count += std::int64_t(boundary.size());
          centres.push_back(unit.centre());
        }
      });
      offset[size_t(i) + 1] = count;
    }
#pragma omp critical
    centres_per_thread.push_back(std::move(centres));
  }
  std::vector<Key> all_centres;
  for (auto& c : centres_per_thread) all_centres.insert(all_centres.end(), c.begin(), c.end());
  for (Index i = 0; i < n; ++i) offset[size_t(i) + 1] += offset[size_t(i)];
  return SortedKeys(std::move(all_centres));
}

// The nodes: the octree corners, the unit centres, then the kept leaves' centres;
// returns each leaf's centre node (-1 for a leaf not kept).
std::vector<Index> place_nodes(const LinearOctree& tree, const Frame& frame,
                               const std::vector<char>& keep, const SortedKeys& corners,
                               const SortedKeys& unit_centres, TetMesh& mesh) {
  const Index n = tree.size();
  const Index nc = Index(corners.keys().size()), nu = Index(unit_centres.keys().size());
  std::vector<Index> leaf_node(size_t(n), -1);
  Index nl = 0;
  for (Index i = 0; i < n; ++i)
    if (kept(keep, i)) leaf_node[size_t(i)] = nc + nu + nl++;
  mesh.corner_nodes = nc;
  mesh.nodes.resize(size_t(nc + nu + nl));
  for (Index k = 0; k < nc; ++k) mesh.nodes[size_t(k)] = world(frame, corners.keys()[size_t(k)]);
  for (Index k = 0; k < nu; ++k)
    mesh.nodes[size_t(nc + k)] = world(frame, unit_centres.keys()[size_t(k)]);
  for (Index i = 0; i < n; ++i)
    if (leaf_node[size_t(i)] >= 0)
      mesh.nodes[size_t(leaf_node[size_t(i)])] = frame.cell_centre(tree.leaf(i));
  return leaf_node;
}

// Pass 2: the tets of each kept leaf at its offsets, each unit's triangles joined to the
// leaf's centre node, positively oriented.
void fill_tets(const LinearOctree& tree, const std::vector<char>& keep, const SortedKeys& corners,
               const SortedKeys& unit_centres, const std::vector<std::int64_t>& offset,
               const std::vector<Index>& leaf_node, TetMesh& mesh) {
  const Index n = tree.size();
  const Index nc = Index(corners.keys().size());
  const std::int64_t total = offset[size_t(n)];
  OM_ASSERT(total < std::int64_t(1) << 31, "tetrahedralise: more tets than Index holds");
  mesh.tets.resize(size_t(total));
  mesh.tet_leaf.resize(size_t(total));
#pragma omp parallel
  {
    std::vector<Key> boundary;
#pragma omp for schedule(static)
    for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(n); ++i) {
      if (!kept(keep, Index(i))) continue;
      const auto& o = tree.leaf(Index(i));
      std::int64_t at = offset[size_t(i)];
      const Index centre = leaf_node[size_t(i)];
      auto emit = [&](Index a, Index b, Index c) {
        mesh.tets[size_t(at)] = oriented({a, b, c, centre}, mesh.nodes);
        mesh.tet_leaf[size_t(at)] = Index(i);
        ++at;
      };
      for_each_unit(anchor(o), 2 * o.length(), corners, [&](const Unit& unit) {
        unit_boundary(unit, corners, boundary);
        if (boundary.size() == 4) {
          const Index c0 = corners.id(boundary[0]), c1 = corners.id(boundary[1]),
                      c2 = corners.id(boundary[2]), c3 = corners.id(boundary[3]);
          emit(c0, c1, c2);
          emit(c0, c2, c3);
        } else {
          const Index f = nc + unit_centres.id(unit.centre());
          for (size_t k = 0; k < boundary.size(); ++k)
            emit(f, corners.id(boundary[k]), corners.id(boundary[(k + 1) % boundary.size()]));
        }
      });
      OM_ASSERT(at == offset[size_t(i) + 1], "tetrahedralise: count and fill disagree");
    }
  }
}

}  // namespace

TetMesh tetrahedralise(const LinearOctree& tree, const Frame& frame,
                       const std::vector<char>& keep) {
  check_keep(tree, keep);
  const SortedKeys corners = all_leaf_corners(tree);
  std::vector<std::int64_t> offset;
  const SortedKeys unit_centres = count_tets(tree, keep, corners, offset);
  TetMesh mesh;
  const std::vector<Index> leaf_node = place_nodes(tree, frame, keep, corners, unit_centres, mesh);
  fill_tets(tree, keep, corners, unit_centres, offset, leaf_node, mesh);
  return mesh;
}

TetMesh kuhn_tetrahedralise(const LinearOctree& tree, const Frame& frame,
                            const std::vector<char>& keep) {
  check_keep(tree, keep);
  const Index n = tree.size();
  std::vector<Key> keys;
  for (Index i = 0; i < n; ++i) {
    if (!kept(keep, i)) continue;
    const auto& o = tree.leaf(i);
    const Key a = anchor(o);
    const std::uint32_t s = 2 * o.length();
    for (int c = 0; c < 8; ++c)
      keys.push_back(make_key(a.x + (c & 1 ? s : 0), a.y + (c & 2 ? s : 0), a.z + (c & 4 ? s : 0)));
  }
  const SortedKeys corners(std::move(keys));
  TetMesh mesh;
  mesh.corner_nodes = Index(corners.keys().size());
  mesh.nodes.resize(corners.keys().size());
  for (size_t k = 0; k < corners.keys().size(); ++k)
    mesh.nodes[k] = world(frame, corners.keys()[k]);
  // The six paths from corner 0 to corner 7, one axis at a time.
  static constexpr int kPaths[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                                       {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (Index i = 0; i < n; ++i) {
    if (!kept(keep, i)) continue;
    const auto& o = tree.leaf(i);
    const Key a = anchor(o);
    const std::uint32_t s = 2 * o.length();
    for (const auto& path : kPaths) {
      std::array<Index, 4> t{};
      Key k = a;
      t[0] = corners.id(k);
      for (int step = 0; step < 3; ++step) {
        k = add(k, path[step], s);
        t[size_t(step) + 1] = corners.id(k);
      }
      mesh.tets.push_back(oriented(t, mesh.nodes));
      mesh.tet_leaf.push_back(i);
    }
  }
  return mesh;
}

}  // namespace octometric::octree
