#include "hexmesh/lattice.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace octometric::hexmesh {
namespace {

// The vertices on the box line along axis a through the low corner: n_a + 1 on a lattice.
Index line_vertices(const HexMesh& mesh, int a) {
  const std::uint8_t others =
      std::uint8_t((1u << (2 * ((a + 1) % 3))) | (1u << (2 * ((a + 2) % 3))));
  return Index(std::count_if(mesh.on_box.begin(), mesh.on_box.end(),
                             [&](std::uint8_t b) { return (b & others) == others; }));
}

// overlay_grid's on_box bits of vertex (i, j, k).
std::uint8_t lattice_bits(const Cells& n, const Index (&ijk)[3]) {
  std::uint8_t bits = 0;
  for (int a = 0; a < 3; ++a) {
    if (ijk[a] == 0) bits |= std::uint8_t(1u << (2 * a));
    if (ijk[a] == n[size_t(a)]) bits |= std::uint8_t(1u << (2 * a + 1));
  }
  return bits;
}

// Every hex has overlay_grid's corners, every vertex its on_box bits.
bool has_lattice_topology(const HexMesh& mesh, const Cells& n) {
  const std::int64_t sx = n[0] + 1, sy = n[1] + 1;
  for (Index k = 0, v = 0; k <= n[2]; ++k)
    for (Index j = 0; j <= n[1]; ++j)
      for (Index i = 0; i <= n[0]; ++i, ++v)
        if (mesh.on_box[size_t(v)] != lattice_bits(n, {i, j, k})) return false;
  for (Index k = 0, h = 0; k < n[2]; ++k)
    for (Index j = 0; j < n[1]; ++j)
      for (Index i = 0; i < n[0]; ++i, ++h) {
        const std::int64_t v = i + sx * (j + sy * k), up = sx * sy;
        const std::int64_t corner[8] = {v,      v + 1,      v + 1 + sx,      v + sx,
                                        v + up, v + 1 + up, v + 1 + sx + up, v + sx + up};
        for (int c = 0; c < 8; ++c)
          if (mesh.H(h, c) != corner[c]) return false;
      }
  return true;
}

// Where vertex i of a `to` lattice falls in a `from` lattice along one axis: the cell
// below it and the weight of the cell's upper vertex.
struct Sample {
  Index cell;
  double t;
};
std::vector<Sample> samples(Index from, Index to) {
  std::vector<Sample> s(size_t(to) + 1);
  for (Index i = 0; i <= to; ++i) {
    const double u = double(i) * double(from) / double(to);
    const Index c = std::min(Index(std::floor(u)), from - 1);
    s[size_t(i)] = {c, u - double(c)};
  }
  return s;
}

// Trilinear resampling of vertex values from one lattice onto another.
template <class T>
std::vector<T> resample(const std::vector<T>& values, const Cells& from, const Cells& to) {
  const std::vector<Sample> sx = samples(from[0], to[0]), sy = samples(from[1], to[1]),
                            sz = samples(from[2], to[2]);
  const std::int64_t fx = from[0] + 1, fy = from[1] + 1;
  const std::int64_t tx = to[0] + 1, ty = to[1] + 1, tz = to[2] + 1;
  std::vector<T> out(size_t(tx * ty * tz));
#pragma omp parallel for schedule(static)
  for (std::int64_t k = 0; k < tz; ++k)
    for (std::int64_t j = 0; j < ty; ++j)
      for (std::int64_t i = 0; i < tx; ++i) {
        const Sample a = sx[size_t(i)], b = sy[size_t(j)], c = sz[size_t(k)];
        const std::int64_t base = a.cell + fx * (b.cell + fy * c.cell);
        auto at = [&](int di, int dj, int dk) -> const T& {
          return values[size_t(base + di + fx * (dj + fy * dk))];
        };
        auto along_x = [&](int dj, int dk) -> T {
          return (1 - a.t) * at(0, dj, dk) + a.t * at(1, dj, dk);
        };
        const T low = (1 - b.t) * along_x(0, 0) + b.t * along_x(1, 0);
        const T high = (1 - b.t) * along_x(0, 1) + b.t * along_x(1, 1);
        out[size_t(i + tx * (j + ty * k))] = (1 - c.t) * low + c.t * high;
      }
  return out;
}

}  // namespace

std::optional<Cells> lattice_cells(const HexMesh& mesh) {
  if (mesh.on_box.size() != size_t(mesh.vertices())) return std::nullopt;
  Cells n{};
  for (int a = 0; a < 3; ++a) n[size_t(a)] = line_vertices(mesh, a) - 1;
  if (n[0] < 1 || n[1] < 1 || n[2] < 1) return std::nullopt;
  const std::int64_t nv = std::int64_t(n[0] + 1) * (n[1] + 1) * (n[2] + 1);
  const std::int64_t nh = std::int64_t(n[0]) * n[1] * n[2];
  if (nv != mesh.vertices() || nh != mesh.hexes()) return std::nullopt;
  if (!has_lattice_topology(mesh, n)) return std::nullopt;
  return n;
}

std::vector<Cells> lattice_levels(const Cells& fine, int levels, Index min_cells) {
  std::vector<Cells> out{fine};
  while (levels == 0 || int(out.size()) < levels) {
    Cells coarse{};
    for (int a = 0; a < 3; ++a) coarse[size_t(a)] = (out.back()[size_t(a)] + 1) / 2;
    if (*std::min_element(coarse.begin(), coarse.end()) < min_cells) break;
    out.push_back(coarse);
  }
  std::reverse(out.begin(), out.end());
  return out;
}

std::vector<Vec3> resample_lattice(const std::vector<Vec3>& values, const Cells& from,
                                   const Cells& to) {
  return resample(values, from, to);
}

std::vector<double> resample_lattice(const std::vector<double>& values, const Cells& from,
                                     const Cells& to) {
  return resample(values, from, to);
}

void snap_to_box(const HexMesh& mesh, std::vector<Vec3>& x) {
  for (size_t v = 0; v < x.size(); ++v) {
    const std::uint8_t bits = mesh.on_box[v];
    for (int a = 0; a < 3; ++a) {
      if (bits & (1u << (2 * a))) x[v][a] = mesh.box.min[a];
      if (bits & (1u << (2 * a + 1))) x[v][a] = mesh.box.max[a];
    }
  }
}

}  // namespace octometric::hexmesh
