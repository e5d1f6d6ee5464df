#include "hexmesh/relocate.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <string>

#include "core/assert.hpp"
#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "hexmesh/build_edges.hpp"

namespace octometric::hexmesh {
namespace {

// Vertex → vertex adjacency (CSR): the slots of vertex v are [start[v], start[v + 1]),
// each with the neighbour and the edge's row in the sorted edge list.
struct Adjacency {
  std::vector<size_t> start;
  std::vector<Index> neighbour;
  std::vector<Index> edge;
};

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

// The state of the Eq. 5 iteration carried from one step to the next, per vertex: its
// last move and its own ω, halved whenever its move turns back (a vertex rocking between
// two leaves' metrics) and regrown by 1/4 while it does not.
struct StepState {
  std::vector<Vec3> last_move;
  std::vector<double> own_omega;
};

// What one step did: the largest move relative to the vertex's mean edge length, and
// the vertices left in place (Σ k = 0 or a non-finite move).
struct StepResult {
  double worst = 0;
  std::int64_t frozen = 0;
};

// One Jacobi step of Tchon Eq. 5, next_i = x_i + ω_i Σ_j k_ij (x_j − x_i) / Σ_j k_ij,
// each vertex from the previous positions, neighbours in ascending order, the move
// zeroed along the axes the vertex may not leave.
StepResult spring_step(const Adjacency& adj, const std::vector<double>& stiffness,
                       const std::vector<std::uint8_t>& free_axes, double omega,
                       const std::vector<Vec3>& x, StepState& state, std::vector<Vec3>& next) {
  const std::ptrdiff_t n = std::ptrdiff_t(x.size());
  double worst = 0;
  std::int64_t frozen = 0;
#pragma omp parallel for schedule(static) reduction(max : worst) reduction(+ : frozen)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const Vec3& xi = x[size_t(i)];
    Vec3 pull = Vec3::Zero();
    double k_sum = 0, length_sum = 0;
    const size_t first = adj.start[size_t(i)], last = adj.start[size_t(i) + 1];
    for (size_t slot = first; slot < last; ++slot) {
      const Vec3 d = x[size_t(adj.neighbour[slot])] - xi;
      const double k = stiffness[size_t(adj.edge[slot])];
      pull += k * d;
      k_sum += k;
      length_sum += d.norm();
    }
    Vec3 towards = pull / k_sum;  // to the k-weighted mean of the neighbours
    const std::uint8_t f = free_axes[size_t(i)];
    for (int a = 0; a < 3; ++a)
      if (!(f & (1u << a))) towards[a] = 0;
    if (!(k_sum > 0) || !towards.allFinite()) {
      next[size_t(i)] = xi;
      ++frozen;
      continue;
    }
    double& w = state.own_omega[size_t(i)];
    w = towards.dot(state.last_move[size_t(i)]) < 0 ? std::max(w / 2, omega / 64)
                                                    : std::min(omega, w * 1.25);
    const Vec3 move = w * towards;
    state.last_move[size_t(i)] = move;
    next[size_t(i)] = xi + move;
    const double mean_length = length_sum / double(last - first);
    if (mean_length > 0) worst = std::max(worst, move.norm() / mean_length);
  }
  return {worst, frozen};
}

}  // namespace

RelocationReport relocate(HexMesh& mesh, const metric::MetricField& field, const Options& options) {
  options.validate();
  Stopwatch total;
  RelocationReport report;
  const Index nv = mesh.vertices();
  OM_ASSERT(mesh.on_box.size() == size_t(nv), "relocate: on_box must have one entry per vertex");
  OM_ASSERT(mesh.V.allFinite(), "relocate: non-finite vertex coordinates");
  if (options.max_iterations == 0 || nv == 0 || mesh.hexes() == 0) {
    report.seconds = total.seconds();
    return report;
  }

  const Edges edges = build_edges(mesh);
  if (edges.rows() > std::ptrdiff_t(std::numeric_limits<Index>::max()))
    throw ResourceLimit("relocate: " + std::to_string(edges.rows()) +
                        " edges do not fit a 32-bit index");
  const Adjacency adj = vertex_adjacency(edges, nv);
  report.setup_seconds = total.seconds();

  const std::ptrdiff_t n = nv, ne = edges.rows();
  std::vector<Vec3> x(static_cast<size_t>(nv)), next(static_cast<size_t>(nv));
  for (std::ptrdiff_t i = 0; i < n; ++i) x[size_t(i)] = mesh.V.row(i).transpose();
  const std::vector<std::uint8_t> free_axes = free_axes_of(mesh);
  std::vector<metric::Metric> M(static_cast<size_t>(nv));
  std::vector<double> stiffness(static_cast<size_t>(ne));
  const double omega = options.relax;
  StepState state{std::vector<Vec3>(static_cast<size_t>(nv), Vec3::Zero()),
                  std::vector<double>(static_cast<size_t>(nv), omega)};
  const int intervals = options.length_intervals;
  const auto how = options.interpolation;

  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    Stopwatch query;
    field.metrics_at(std::span<const Vec3>(x), std::span<metric::Metric>(M), how);
    report.query_seconds += query.seconds();
    report.metric_queries += nv;

    query.restart();
    const std::int64_t degenerate = edge_stiffness(edges, x, M, field, how, intervals, stiffness);
    if (intervals > 1) {
      report.query_seconds += query.seconds();
      report.metric_queries += std::int64_t(ne) * (intervals - 1);
    }
    report.degenerate_edges += degenerate;

    const StepResult step = spring_step(adj, stiffness, free_axes, omega, x, state, next);
    x.swap(next);
    report.frozen_updates += step.frozen;
    report.vertex_updates += nv;
    report.iterations = iteration + 1;
    report.max_relative_move = step.worst;
    report.history.push_back(step.worst);
    if (step.worst <= options.tolerance) {
      report.converged = true;
      break;
    }
  }
  for (std::ptrdiff_t i = 0; i < n; ++i) mesh.V.row(i) = x[size_t(i)].transpose();
  report.seconds = total.seconds();
  return report;
}

}  // namespace octometric::hexmesh
