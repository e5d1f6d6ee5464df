#include "hexmesh/overlay_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace octometric::hexmesh {
namespace {

bool finite(const Box3& b) {
  return b.min.allFinite() && b.max.allFinite();
}

// The metric lengths of the lines along axis a through `solid` on a lines × lines lattice
// of the other two axes (walked leaf by leaf: exact for the cell-constant metric).
std::vector<double> line_lengths(const metric::MetricField& field, const Box3& solid, int a,
                                 Index lines) {
  const auto& frame = field.frame();
  const auto& tree = field.tree();
  const double unit = frame.unit();
  const int b = (a + 1) % 3, c = (a + 2) % 3;
  std::vector<double> length(size_t(lines) * size_t(lines), 0.0);
#pragma omp parallel for schedule(dynamic, 16)
  for (std::ptrdiff_t q = 0; q < std::ptrdiff_t(length.size()); ++q) {
    Vec3 p = solid.min;
    p[b] += solid.extent()[b] * (double(q % lines) + 0.5) / double(lines);
    p[c] += solid.extent()[c] * (double(q / lines) + 0.5) / double(lines);
    // Walked in index space: the leaf at integer coordinate x along a, then on from its
    // far face, so no rounding can stall the walk. The solid lies inside the root.
    p[a] = solid.min[a];
    std::uint32_t ix[3];
    double sum = 0;
    if (frame.to_index(p, ix[0], ix[1], ix[2])) {
      const double end = solid.max[a];
      double t = solid.min[a];
      while (t < end) {
        const Index leaf = tree.find_leaf(ix[0], ix[1], ix[2]);
        const octree::Octant& o = tree.leaf(leaf);
        const std::uint32_t lo[3] = {o.x, o.y, o.z};
        const std::uint64_t next = std::uint64_t(lo[a]) + o.length();
        const double far = std::min(end, frame.origin[a] + double(next) * unit);
        sum += std::sqrt(field.metrics()[size_t(leaf)].m[size_t(a)]) * (far - t);
        if (next >= octree::kRootLength) break;
        ix[a] = std::uint32_t(next);
        t = far;
      }
    }
    length[size_t(q)] = sum;
  }
  return length;
}

}  // namespace

HexMesh overlay_grid(const Box3& box, Index nx, Index ny, Index nz) {
  if (nx < 1 || ny < 1 || nz < 1)
    throw BadOption("overlay grid: " + std::to_string(nx) + " x " + std::to_string(ny) + " x " +
                    std::to_string(nz) + " cells: each count must be >= 1");
  if (box.empty() || !finite(box) || !(box.extent().array() > 0).all())
    throw BadInput("overlay grid: the box is empty, flat or not finite");
  const std::int64_t sx = std::int64_t(nx) + 1, sy = std::int64_t(ny) + 1,
                     sz = std::int64_t(nz) + 1;
  if (sx * sy * sz > std::numeric_limits<Index>::max())
    throw ResourceLimit("overlay grid: " + std::to_string(sx * sy * sz) +
                        " vertices do not fit a 32-bit index");
  HexMesh mesh;
  mesh.box = box;
  mesh.V.resize(std::ptrdiff_t(sx * sy * sz), 3);
  mesh.on_box.assign(size_t(sx * sy * sz), 0);
  const Index n[3] = {nx, ny, nz};
  auto coordinate = [&](int a, std::int64_t i) {
    if (i == n[a]) return box.max[a];  // exact on the high faces
    const double t = double(i) / double(n[a]);
    return (1 - t) * box.min[a] + t * box.max[a];
  };
#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < sz; ++k)
    for (std::int64_t j = 0; j < sy; ++j)
      for (std::int64_t i = 0; i < sx; ++i) {
        const std::int64_t v = i + sx * (j + sy * k);
        mesh.V(v, 0) = coordinate(0, i);
        mesh.V(v, 1) = coordinate(1, j);
        mesh.V(v, 2) = coordinate(2, k);
        std::uint8_t bits = 0;
        if (i == 0) bits |= low_x;
        if (i == nx) bits |= high_x;
        if (j == 0) bits |= low_y;
        if (j == ny) bits |= high_y;
        if (k == 0) bits |= low_z;
        if (k == nz) bits |= high_z;
        mesh.on_box[size_t(v)] = bits;
      }
  const std::int64_t nh = std::int64_t(nx) * ny * nz;
  mesh.H.resize(std::ptrdiff_t(nh), 8);
  mesh.level.assign(size_t(nh), 0);
#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < nz; ++k)
    for (std::int64_t j = 0; j < ny; ++j)
      for (std::int64_t i = 0; i < nx; ++i) {
        const std::int64_t h = i + nx * (j + std::int64_t(ny) * k);
        const std::int64_t v = i + sx * (j + sy * k);
        const std::int64_t up = sx * sy;
        const std::int64_t corner[8] = {v,      v + 1,      v + 1 + sx,      v + sx,
                                        v + up, v + 1 + up, v + 1 + sx + up, v + sx + up};
        for (int c = 0; c < 8; ++c) mesh.H(h, c) = Index(corner[c]);
      }
  return mesh;
}

HexMesh overlay_grid(const Box3& box, Index n) {
  return overlay_grid(box, n, n, n);
}

Box3 padded_box(const Box3& solid, Index n, double margin_cells) {
  if (!(std::isfinite(margin_cells) && margin_cells >= 0 && 2 * margin_cells < double(n)))
    throw BadOption("overlay grid: margin of " + std::to_string(margin_cells) +
                    " cells: must be >= 0 and below half of " + std::to_string(n) + " cells");
  if (solid.empty() || !finite(solid))
    throw BadInput("overlay grid: the box is empty or not finite");
  const Vec3 pad = solid.extent() * (margin_cells / (double(n) - 2 * margin_cells));
  Box3 b;
  b.min = solid.min - pad;
  b.max = solid.max + pad;
  return b;
}

Box3 padded_box(const Box3& solid, const std::array<Index, 3>& n, double margin_cells) {
  Box3 b;
  for (int a = 0; a < 3; ++a) {
    const Box3 one = padded_box(solid, n[size_t(a)], margin_cells);
    b.min[a] = one.min[a];
    b.max[a] = one.max[a];
  }
  return b;
}

std::array<double, 3> grid_line_lengths(const metric::MetricField& field, const Box3& solid,
                                        double quantile, Index lines) {
  if (!(quantile >= 0 && quantile <= 1))
    throw BadOption("overlay grid: quantile " + std::to_string(quantile) + " not in [0, 1]");
  if (solid.empty() || !finite(solid))
    throw BadInput("overlay grid: the box is empty or not finite");
  std::array<double, 3> out{};
  for (int a = 0; a < 3; ++a) {
    std::vector<double> length = line_lengths(field, solid, a, lines);
    std::sort(length.begin(), length.end());
    out[size_t(a)] = length[std::min(length.size() - 1, size_t(quantile * double(length.size())))];
  }
  return out;
}

namespace {

// n cells on an axis (the margins included) clamped to [2 × margin + 2, max_cells]: at
// least two cells across the solid's span.
Index clamped_cells(double n, double margin_cells, Index max_cells) {
  const Index low = Index(std::ceil(2 * margin_cells)) + 2;
  return Index(std::clamp(n, double(low), double(std::max(low, max_cells))));
}

}  // namespace

std::array<Index, 3> resized_axes(const std::array<Index, 3>& cells,
                                  const std::array<std::vector<double>, 3>& lengths,
                                  double margin_cells, Index max_cells) {
  std::array<Index, 3> out = cells;
  for (int a = 0; a < 3; ++a) {
    std::vector<double> l = lengths[size_t(a)];
    if (l.empty()) continue;
    const size_t k = std::min(l.size() - 1, size_t(kAxisLengthQuantile * double(l.size())));
    std::nth_element(l.begin(), l.begin() + std::ptrdiff_t(k), l.end());
    const double span = double(cells[size_t(a)]) - 2 * margin_cells;
    out[size_t(a)] = clamped_cells(std::round(span * l[k] / std::numbers::sqrt2) + 2 * margin_cells,
                                   margin_cells, max_cells);
  }
  return out;
}

std::array<Index, 3> grid_cells_from_field(const metric::MetricField& field, const Box3& solid,
                                           double quantile, double margin_cells, Index max_cells,
                                           Index lines) {
  const std::array<double, 3> l = grid_line_lengths(field, solid, quantile, lines);
  std::array<Index, 3> out{};
  for (int a = 0; a < 3; ++a)  // (1 − 1e-12): not up for rounding
    out[size_t(a)] = clamped_cells(std::ceil(l[size_t(a)] * (1 - 1e-12)) + 2 * margin_cells,
                                   margin_cells, max_cells);
  return out;
}

}  // namespace octometric::hexmesh
