#include "skeleton/medial_cells.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include "skeleton/distance_transform.hpp"

namespace octometric::skeleton {
namespace {

struct CornerKey {
  std::uint32_t x, y, z;
  auto operator<=>(const CornerKey&) const = default;
};

// Corner c of an octant: bit 0 → +x, bit 1 → +y, bit 2 → +z.
CornerKey corner(const octree::Octant& o, int c) {
  const std::uint32_t l = o.length();
  return {o.x + ((c & 1) ? l : 0), o.y + ((c & 2) ? l : 0), o.z + ((c & 4) ? l : 0)};
}

// The 12 edges as corner pairs differing in one bit.
constexpr std::array<std::array<int, 2>, 12> kEdges = {{{0, 1},
                                                        {2, 3},
                                                        {4, 5},
                                                        {6, 7},
                                                        {0, 2},
                                                        {1, 3},
                                                        {4, 6},
                                                        {5, 7},
                                                        {0, 4},
                                                        {1, 5},
                                                        {2, 6},
                                                        {3, 7}}};

}  // namespace

std::vector<Index> maximal_cells(const octree::Octree& octree, const CellGraph& graph,
                                 const std::vector<std::int64_t>& delta) {
  std::vector<Index> out;
  for (Index n = 0; n < graph.size(); ++n) {
    const Index leaf = graph.leaf[size_t(n)];
    if (octree.cell_class[size_t(leaf)] != octree::CellClass::interior) continue;
    const std::int64_t h = half_size(octree.tree.leaf(leaf).level);
    bool maximal = true;
    for (const Index m : graph.of(n)) {
      const std::int64_t hm = half_size(octree.tree.leaf(graph.leaf[size_t(m)]).level);
      if (!(delta[size_t(n)] > delta[size_t(m)] - hm - h)) {
        maximal = false;
        break;
      }
    }
    if (maximal) out.push_back(n);
  }
  return out;
}

std::vector<CellWitness> witness_cells(const octree::Octree& octree,
                                       const spatial::TriangleBVH& bvh,
                                       const std::vector<Index>& cells) {
  const auto& tree = octree.tree;
  const auto& frame = octree.frame;
  const std::ptrdiff_t n = std::ptrdiff_t(cells.size());
  std::vector<CornerKey> keys;
  keys.reserve(8 * cells.size());
  for (const Index leaf : cells)
    for (int c = 0; c < 8; ++c) keys.push_back(corner(tree.leaf(leaf), c));
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());

  const double unit = frame.unit();
  auto world = [&](const CornerKey& k) {
    return Vec3(frame.origin.x() + unit * double(k.x), frame.origin.y() + unit * double(k.y),
                frame.origin.z() + unit * double(k.z));
  };
  std::vector<Vec3> foot(keys.size());
  std::vector<double> dist(keys.size());
#pragma omp parallel for schedule(dynamic, 256)
  for (std::ptrdiff_t k = 0; k < std::ptrdiff_t(keys.size()); ++k) {
    const auto hit = bvh.closest_point(world(keys[size_t(k)]));
    foot[size_t(k)] = hit.point;
    dist[size_t(k)] = hit.distance;
  }

  std::vector<CellWitness> out(cells.size());
#pragma omp parallel for schedule(dynamic, 256)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const auto& o = tree.leaf(cells[size_t(i)]);
    std::array<size_t, 8> id;
    std::array<Vec3, 8> u;
    CellWitness w;
    for (int c = 0; c < 8; ++c) {
      const CornerKey key = corner(o, c);
      id[size_t(c)] = size_t(std::lower_bound(keys.begin(), keys.end(), key) - keys.begin());
      const Vec3 v = foot[id[size_t(c)]] - world(key);
      const double len = v.norm();
      u[size_t(c)] = len > 0 ? Vec3(v / len) : Vec3::Zero();
      w.max_corner_distance = std::max(w.max_corner_distance, dist[id[size_t(c)]]);
    }
    int best = -1;
    for (int e = 0; e < 12; ++e) {
      const Vec3& a = u[size_t(kEdges[size_t(e)][0])];
      const Vec3& b = u[size_t(kEdges[size_t(e)][1])];
      if (a.isZero() || b.isZero()) continue;
      const double angle = std::acos(std::clamp(a.dot(b), -1.0, 1.0));
      if (best < 0 || angle > w.angle) {
        w.angle = angle;
        best = e;
      }
    }
    if (best >= 0 && w.angle > 0) {
      const int a = kEdges[size_t(best)][0], b = kEdges[size_t(best)][1];
      const Vec3 across = u[size_t(a)] - u[size_t(b)];
      w.chord = (foot[id[size_t(a)]] - foot[id[size_t(b)]]).dot(across) / across.norm();
    }
    w.centre_distance = bvh.closest_point(frame.cell_centre(o)).distance;
    out[size_t(i)] = w;
  }
  return out;
}

}  // namespace octometric::skeleton
