#include "hexmesh/spring_system.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace octometric::hexmesh {

// Filling in edge order lists each vertex's neighbours ascending: edges (a, v), a < v,
// precede edges (v, b) in lexicographic order, each group sorted by the other end.
Adjacency vertex_adjacency(const Edges& edges, Index vertices) {
  Adjacency adj;
  adj.start.assign(size_t(vertices) + 1, 0);
  const std::ptrdiff_t ne = edges.rows();
  for (std::ptrdiff_t e = 0; e < ne; ++e) {
    ++adj.start[size_t(edges(e, 0)) + 1];
    ++adj.start[size_t(edges(e, 1)) + 1];
  }
  for (size_t v = 0; v < size_t(vertices); ++v) adj.start[v + 1] += adj.start[v];
  adj.neighbour.resize(adj.start.back());
  adj.edge.resize(adj.start.back());
  std::vector<size_t> at(adj.start.begin(), adj.start.end() - 1);
  for (std::ptrdiff_t e = 0; e < ne; ++e)
    for (int s = 0; s < 2; ++s) {
      const size_t slot = at[size_t(edges(e, s))]++;
      adj.neighbour[slot] = edges(e, 1 - s);
      adj.edge[slot] = Index(e);
    }
  return adj;
}

// Per vertex, 1 on the axes it may move along (0 on the axis of each box face it is on).
std::vector<std::uint8_t> free_axes_of(const HexMesh& mesh) {
  const std::ptrdiff_t n = mesh.vertices();
  std::vector<std::uint8_t> free_axes(static_cast<size_t>(n));
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    std::uint8_t f = 0;
    for (int a = 0; a < 3; ++a)
      if (!(mesh.on_box[size_t(i)] & (3u << (2 * a)))) f |= std::uint8_t(1u << a);
    free_axes[size_t(i)] = f;
  }
  return free_axes;
}

// Edge stiffness k_e = l^M_e / |e| (Tchon Eq. 6 by the trapezoidal rule over
// `intervals` intervals, M at the ends from `M`, inside from the field), 0 for an edge of
// zero or non-finite length or metric length. Returns the number of those.
std::int64_t edge_stiffness(const Edges& edges, const std::vector<Vec3>& x,
                            const std::vector<metric::Metric>& M, const metric::MetricField& field,
                            metric::Interpolation how, int intervals,
                            std::vector<double>& stiffness) {
  const std::ptrdiff_t ne = edges.rows();
  std::int64_t degenerate = 0;
#pragma omp parallel for schedule(static) reduction(+ : degenerate)
  for (std::ptrdiff_t e = 0; e < ne; ++e) {
    const Index a = edges(e, 0), b = edges(e, 1);
    const Vec3 d = x[size_t(b)] - x[size_t(a)];
    const double length = d.norm();
    double sum =
        0.5 * (metric::metric_length(M[size_t(a)], d) + metric::metric_length(M[size_t(b)], d));
    for (int s = 1; s < intervals; ++s)
      sum += metric::metric_length(
          field.metric_at(Vec3(x[size_t(a)] + (double(s) / intervals) * d), how), d);
    const double k = sum / intervals / length;
    const bool ok = length > 0 && std::isfinite(k);
    stiffness[size_t(e)] = ok ? k : 0.0;
    if (!ok) ++degenerate;
  }
  return degenerate;
}

std::vector<double> mean_edge_lengths(const Adjacency& adj, const std::vector<Vec3>& x) {
  const std::ptrdiff_t n = std::ptrdiff_t(x.size());
  std::vector<double> mean(x.size(), 0.0);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const size_t first = adj.start[size_t(i)], last = adj.start[size_t(i) + 1];
    double sum = 0;
    for (size_t slot = first; slot < last; ++slot)
      sum += (x[size_t(adj.neighbour[slot])] - x[size_t(i)]).norm();
    if (last > first) mean[size_t(i)] = sum / double(last - first);
  }
  return mean;
}

double equilibrium_residual(const Adjacency& adj, const std::vector<double>& stiffness,
                            const std::vector<std::uint8_t>& free_axes,
                            const std::vector<double>& mean_length, const std::vector<Vec3>& x) {
  const std::ptrdiff_t n = std::ptrdiff_t(x.size());
  double worst = 0;
#pragma omp parallel for schedule(static) reduction(max : worst)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    Vec3 pull = Vec3::Zero();
    double k_sum = 0;
    for (size_t slot = adj.start[size_t(i)]; slot < adj.start[size_t(i) + 1]; ++slot) {
      const double k = stiffness[size_t(adj.edge[slot])];
      pull += k * (x[size_t(adj.neighbour[slot])] - x[size_t(i)]);
      k_sum += k;
    }
    for (int a = 0; a < 3; ++a)
      if (!(free_axes[size_t(i)] & (1u << a))) pull[a] = 0;
    const double h = mean_length[size_t(i)];
    if (k_sum > 0 && h > 0) worst = std::max(worst, pull.norm() / k_sum / h);
  }
  return worst;
}

}  // namespace octometric::hexmesh
