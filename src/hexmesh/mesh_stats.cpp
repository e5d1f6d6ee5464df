#include "hexmesh/mesh_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <vector>

#include "core/assert.hpp"
#include "hexmesh/build_edges.hpp"
#include "hexmesh/quality.hpp"

namespace octometric::hexmesh {

namespace {

// Whether hex h is in the subset (all hexes when keep is empty).
bool kept(std::span<const std::uint8_t> keep, std::ptrdiff_t h) {
  return keep.empty() || keep[size_t(h)] != 0;
}

// The subset's hex count and scaled-Jacobian figures (hexmesh/quality.hpp).
void quality_stats(const HexMesh& mesh, std::span<const std::uint8_t> keep, MeshStats& s) {
  const std::ptrdiff_t nh = mesh.hexes();
  s.min_scaled_jacobian = 1;
  const std::vector<double> sj = min_scaled_jacobians(mesh);
  double sum = 0;
  for (std::ptrdiff_t h = 0; h < nh; ++h) {
    if (!kept(keep, h)) continue;
    const double q = sj[size_t(h)];
    ++s.hexes;
    sum += q;
    s.min_scaled_jacobian = std::min(s.min_scaled_jacobian, q);
    if (q <= 0) ++s.inverted;
  }
  s.mean_scaled_jacobian = s.hexes > 0 ? sum / double(s.hexes) : 0;
}

// The unique edges of the subset's `count` hexes.
Edges subset_edges(const HexMesh& mesh, std::span<const std::uint8_t> keep, Index count) {
  const std::ptrdiff_t nh = mesh.hexes();
  Hexes subset(count, 8);
  for (std::ptrdiff_t h = 0, row = 0; h < nh; ++h)
    if (kept(keep, h)) subset.row(row++) = mesh.H.row(h);
  return build_edges(subset, mesh.vertices());
}

// The vertices the edges use, in vertex order, and their metrics.
struct VertexMetrics {
  std::vector<Index> slot;  ///< per mesh vertex: its index in points, or -1
  std::vector<Vec3> points;
  std::vector<metric::Metric> M;
};

// The metrics at the vertices the edges use, one query each.
VertexMetrics vertex_metrics(const HexMesh& mesh, const Edges& edges,
                             const metric::MetricField& field, metric::Interpolation how) {
  std::vector<std::uint8_t> used(size_t(mesh.vertices()), 0);
  for (std::ptrdiff_t e = 0; e < edges.rows(); ++e)
    used[size_t(edges(e, 0))] = used[size_t(edges(e, 1))] = 1;
  VertexMetrics vm;
  vm.slot.assign(size_t(mesh.vertices()), -1);
  for (Index v = 0; v < mesh.vertices(); ++v)
    if (used[size_t(v)]) {
      vm.slot[size_t(v)] = Index(vm.points.size());
      vm.points.push_back(mesh.V.row(v).transpose());
    }
  vm.M.resize(vm.points.size());
  field.metrics_at(vm.points, vm.M, how);
  return vm;
}

// The metric length of every edge (Tchon Eq. 6, trapezoidal rule, length_intervals).
std::vector<double> edge_lengths(const Edges& edges, const VertexMetrics& vm,
                                 const metric::MetricField& field, metric::Interpolation how,
                                 int length_intervals) {
  const std::vector<Index>& slot = vm.slot;
  const std::vector<Vec3>& points = vm.points;
  const std::vector<metric::Metric>& M = vm.M;
  const std::ptrdiff_t ne = edges.rows();
  std::vector<double> length(static_cast<size_t>(ne));
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t e = 0; e < ne; ++e) {
    const Index a = slot[size_t(edges(e, 0))], b = slot[size_t(edges(e, 1))];
    const Vec3 d = points[size_t(b)] - points[size_t(a)];
    double l =
        0.5 * (metric::metric_length(M[size_t(a)], d) + metric::metric_length(M[size_t(b)], d));
    for (int k = 1; k < length_intervals; ++k)
      l += metric::metric_length(
          field.metric_at(Vec3(points[size_t(a)] + (double(k) / length_intervals) * d), how), d);
    length[size_t(e)] = l / length_intervals;
  }
  return length;
}

// The edge-length figures: min, max, mean and the shares below, in and above [1/√2, √2].
void length_stats(const std::vector<double>& length, MeshStats& s) {
  const std::ptrdiff_t ne = std::ptrdiff_t(length.size());
  const double lo = std::numbers::sqrt2 / 2, hi = std::numbers::sqrt2;
  double total = 0;
  Index in_range = 0, shorter = 0, longer = 0;
  s.min_metric_length = std::numeric_limits<double>::infinity();
  s.max_metric_length = 0;
  for (const double l : length) {
    total += l;
    s.min_metric_length = std::min(s.min_metric_length, l);
    s.max_metric_length = std::max(s.max_metric_length, l);
    if (l < lo)
      ++shorter;
    else if (l > hi)
      ++longer;
    else
      ++in_range;
  }
  s.edges = Index(ne);
  if (ne > 0) {
    s.mean_metric_length = total / double(ne);
    s.fraction_in_range = double(in_range) / double(ne);
    s.fraction_short = double(shorter) / double(ne);
    s.fraction_long = double(longer) / double(ne);
  } else {
    s.min_metric_length = 0;
  }
}

}  // namespace

MeshStats mesh_stats(const HexMesh& mesh, std::span<const std::uint8_t> keep,
                     const metric::MetricField* field, metric::Interpolation how,
                     int length_intervals) {
  OM_ASSERT(keep.empty() || keep.size() == size_t(mesh.hexes()),
            "mesh_stats: the subset must have one flag per hex");
  OM_ASSERT(length_intervals >= 1, "mesh_stats: length_intervals must be >= 1");
  MeshStats s;
  quality_stats(mesh, keep, s);
  if (!field || s.hexes == 0) return s;
  const Edges edges = subset_edges(mesh, keep, s.hexes);
  const VertexMetrics vm = vertex_metrics(mesh, edges, *field, how);
  length_stats(edge_lengths(edges, vm, *field, how, length_intervals), s);
  return s;
}

std::array<std::vector<double>, 3> lattice_axis_lengths(
    const HexMesh& mesh, const std::array<Index, 3>& cells, std::span<const std::uint8_t> keep,
    const metric::MetricField& field, metric::Interpolation how, int length_intervals) {
  OM_ASSERT(keep.size() == size_t(mesh.hexes()),
            "lattice_axis_lengths: the subset must have one flag per hex");
  std::array<std::vector<double>, 3> out;
  const Index count = Index(std::count_if(keep.begin(), keep.end(), [](auto k) { return k; }));
  if (count == 0) return out;
  const Edges edges = subset_edges(mesh, keep, count);
  const std::vector<double> length =
      edge_lengths(edges, vertex_metrics(mesh, edges, field, how), field, how, length_intervals);
  const std::int64_t step_y = std::int64_t(cells[0]) + 1;
  const std::int64_t step_z = step_y * (std::int64_t(cells[1]) + 1);
  for (std::ptrdiff_t e = 0; e < edges.rows(); ++e) {
    const std::int64_t d = std::abs(std::int64_t(edges(e, 1)) - std::int64_t(edges(e, 0)));
    OM_ASSERT(d == 1 || d == step_y || d == step_z,
              "lattice_axis_lengths: the mesh is not the lattice of these cells");
    out[d == 1 ? 0 : d == step_y ? 1 : 2].push_back(length[size_t(e)]);
  }
  return out;
}

}  // namespace octometric::hexmesh
