#include "hexmesh/relocate.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <string>

#include "core/assert.hpp"
#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "hexmesh/build_edges.hpp"
#include "hexmesh/frozen_springs.hpp"
#include "hexmesh/lattice.hpp"
#include "hexmesh/overlay_grid.hpp"
#include "hexmesh/quality.hpp"
#include "hexmesh/spring_blend.hpp"
#include "hexmesh/spring_system.hpp"
#include "hexmesh/vertex_hexes.hpp"

namespace octometric::hexmesh {
namespace {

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

// What both solvers share: the mesh's edges and adjacency, the positions, the held
// axes, and the metrics and stiffnesses at the current positions.
struct Springs {
  const metric::MetricField& field;
  const Options& options;
  Edges edges;
  Adjacency adj;
  std::vector<Vec3> x;
  std::vector<std::uint8_t> free_axes;
  std::vector<metric::Metric> M;
  std::vector<Index> leaf_hint;  ///< per vertex, the leaf its last metric came from
  std::vector<double> stiffness;
  std::optional<Cells> lattice;  ///< the cells when the mesh is a lattice (lattice.hpp)
  VertexHexes vertex_hexes;      ///< Picard's no-fold step
};

Springs springs_of(const HexMesh& mesh, const metric::MetricField& field, const Options& options) {
  Springs s{field, options, build_edges(mesh),   {}, {}, free_axes_of(mesh), {},
            {},    {},      lattice_cells(mesh), {}};
  if (s.edges.rows() > std::ptrdiff_t(std::numeric_limits<Index>::max()))
    throw ResourceLimit("relocate: " + std::to_string(s.edges.rows()) +
                        " edges do not fit a 32-bit index");
  const Index nv = mesh.vertices();
  s.adj = vertex_adjacency(s.edges, nv);
  s.x.resize(size_t(nv));
  for (Index i = 0; i < nv; ++i) s.x[size_t(i)] = mesh.V.row(i).transpose();
  s.M.resize(size_t(nv));
  s.leaf_hint.assign(size_t(nv), -1);
  s.stiffness.resize(size_t(s.edges.rows()));
  if (options.solver == Solver::picard && options.fold_guard) s.vertex_hexes = vertex_hexes(mesh);
  return s;
}

// M at the vertices (one batched query; a vertex still in the leaf of its last query
// skips the leaf search) and k_e of Eq. 6 at the current positions.
void update_stiffness(Springs& s, RelocationReport& report) {
  Stopwatch query;
  s.field.metrics_at(std::span<const Vec3>(s.x), std::span<metric::Metric>(s.M),
                     s.options.interpolation, std::span<Index>(s.leaf_hint));
  report.query_seconds += query.seconds();
  report.metric_queries += std::int64_t(s.x.size());
  query.restart();
  const int intervals = s.options.length_intervals;
  report.degenerate_edges +=
      edge_stiffness(s.edges, s.x, s.M, s.field, s.options.interpolation, intervals, s.stiffness);
  if (intervals > 1) {
    report.query_seconds += query.seconds();
    report.metric_queries += std::int64_t(s.edges.rows()) * (intervals - 1);
  }
}

// Tchon's iteration: Jacobi steps of Eq. 5 until the largest relative move is within
// the tolerance.
void jacobi_iterations(Springs& s, RelocationReport& report) {
  const size_t nv = s.x.size();
  const double omega = s.options.relax;
  StepState state{std::vector<Vec3>(nv, Vec3::Zero()), std::vector<double>(nv, omega)};
  std::vector<Vec3> next(nv);
  for (int iteration = 0; iteration < s.options.max_iterations; ++iteration) {
    update_stiffness(s, report);
    const StepResult step = spring_step(s.adj, s.stiffness, s.free_axes, omega, s.x, state, next);
    s.x.swap(next);
    report.frozen_updates += step.frozen;
    report.vertex_updates += std::int64_t(nv);
    report.iterations = iteration + 1;
    report.max_relative_move = step.worst;
    report.history.push_back(step.worst);
    if (step.worst <= s.options.tolerance) {
      report.converged = true;
      return;
    }
  }
}

// The CG tolerance of each frozen solve, as a fraction of hex.tolerance (the same
// relative measure), and the CG cap per solve.
constexpr double kInnerFraction = 0.1;
constexpr int kMaxLinearIterations = 20000;
// Halvings of a vertex's step that would fold a hex before the vertex is held in place.
constexpr int kMaxHalvings = 20;
// Per-vertex step factors: at most the whole displacement to the frozen solution; at
// least 2^-20 of it (no floor in practice: a vertex rocking on a kink is bisected onto
// it, where a floor such as Jacobi's ω / 64 left the largest move stuck at about
// 0.25 / 64 of an edge on wj-medium).
constexpr double kMaxFactor = 1.0;
constexpr double kMinFactor = 1.0 / (1 << 20);
// The nested start's coarse lattices: solved to this multiple of hex.tolerance (their
// equilibrium is the fine one's only to the coarse lattice's resolution), and coarsened
// while every axis keeps this many cells.
constexpr double kCoarseTolerance = 10;
constexpr Index kMinLevelCells = 8;

// The positions into mesh.V.
void put_positions(const std::vector<Vec3>& x, HexMesh& mesh) {
  for (Index i = 0; i < mesh.vertices(); ++i) mesh.V.row(i) = x[size_t(i)].transpose();
}

// Per vertex, its last step, its own step factor and the factor's ceiling. A vertex
// on a kink or jump of the metric has no equilibrium on either side: its solve's
// displacement turns back at every step. Each turn halves its factor (down to
// kMinFactor) and lowers its ceiling by 1/√2; while it does not turn, the factor regrows
// by 1/4 up to the ceiling. A vertex that keeps turning is so bisected onto the kink; one
// that turned once is slowed only a little. Also each vertex's blend α (spring_blend.hpp)
// and whether its last step was cut to keep a hex valid.
struct PicardState {
  explicit PicardState(size_t nv)
      : last_step(nv, Vec3::Zero()),
        factor(nv, kMaxFactor),
        ceiling(nv, kMaxFactor),
        blend(nv, 0.0),
        cut(nv, 0) {}
  std::vector<Vec3> last_step;
  std::vector<double> factor, ceiling;
  std::vector<double> blend;
  std::vector<std::uint8_t> cut;
  /// Each hex's smallest scaled Jacobian at the current positions (empty: not known yet).
  std::vector<double> quality;
};

// d_i = f_i (y_i − x_i), each vertex's factor f_i updated as above.
std::vector<Vec3> damped_displacements(const Springs& s, const std::vector<Vec3>& y,
                                       PicardState& state) {
  const std::ptrdiff_t n = std::ptrdiff_t(s.x.size());
  std::vector<Vec3> d(s.x.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const Vec3 full = y[size_t(i)] - s.x[size_t(i)];
    double& f = state.factor[size_t(i)];
    double& ceiling = state.ceiling[size_t(i)];
    if (full.dot(state.last_step[size_t(i)]) < 0) {
      ceiling = std::max(ceiling * M_SQRT1_2, kMinFactor);
      f = std::max(f / 2, kMinFactor);
    } else {
      f = std::min(ceiling, f * 1.25);
    }
    d[size_t(i)] = f * full;
  }
  return d;
}

// Marks the corners of the hexes valid at the start of the step (scaled Jacobian > 0 in
// `before`) that the step folds or takes below min(floor, their scaled Jacobian before);
// returns how many hexes.
Index mark_folded(const HexMesh& mesh, const std::vector<double>& before,
                  const std::vector<double>& after, double floor,
                  std::vector<std::uint8_t>& marked) {
  std::fill(marked.begin(), marked.end(), 0);
  Index folded = 0;
  for (Index h = 0; h < mesh.hexes(); ++h)
    if (before[size_t(h)] > 0 &&
        !(after[size_t(h)] > 0 && after[size_t(h)] >= std::min(floor, before[size_t(h)]))) {
      ++folded;
      for (int c = 0; c < 8; ++c) marked[size_t(mesh.H(h, c))] = 1;
    }
  return folded;
}

// after[h] again for the hexes around the marked vertices (mesh.V holds the trial).
void update_around(const HexMesh& mesh, const VertexHexes& vh,
                   const std::vector<std::uint8_t>& marked, std::vector<double>& after) {
  std::vector<Index> hexes;
  for (size_t v = 0; v < marked.size(); ++v)
    if (marked[v])
      hexes.insert(hexes.end(), vh.hex.begin() + std::ptrdiff_t(vh.start[v]),
                   vh.hex.begin() + std::ptrdiff_t(vh.start[v + 1]));
  std::sort(hexes.begin(), hexes.end());
  hexes.erase(std::unique(hexes.begin(), hexes.end()), hexes.end());
  const std::ptrdiff_t n = std::ptrdiff_t(hexes.size());
#pragma omp parallel for schedule(static) if (n >= 4096)
  for (std::ptrdiff_t i = 0; i < n; ++i)
    after[size_t(hexes[size_t(i)])] = min_scaled_jacobian(mesh, hexes[size_t(i)]);
}

// The step x_i ← x_i + d_i for every vertex (hex.fold-guard false); recorded in `state`.
// Returns 0: no vertex is held.
Index whole_step(Springs& s, const std::vector<Vec3>& d, PicardState& state) {
  for (size_t i = 0; i < s.x.size(); ++i) {
    s.x[i] += d[i];
    state.last_step[i] = d[i];
  }
  return 0;
}

// The step x_i ← x_i + t_i d_i with t_i = 1, halved on the vertices of every hex it would
// fold or take below options.quality_floor (mark_folded), kMaxHalvings times, then 0 there
// (a hex whose corners do not move is as good as before): local, so one hard place does
// not hold the whole grid back. After the first round only the hexes around the vertices
// whose t changed are measured again. Records the steps taken in `state` (a held
// vertex's factor is left alone: cutting it kept vertices that were blocked early, while
// their neighbours had not moved yet, slow for the rest of the run). Returns the
// vertices held in place.
Index fold_free_step(Springs& s, HexMesh& mesh, const std::vector<Vec3>& d, PicardState& state,
                     RelocationReport& report) {
  if (!s.options.fold_guard) return whole_step(s, d, state);
  if (state.quality.empty()) {
    put_positions(s.x, mesh);
    state.quality = min_scaled_jacobians(mesh);
  }
  const std::vector<double> before = std::move(state.quality);
  const size_t nv = s.x.size();
  std::vector<double> t(nv, 1.0);
  std::vector<std::uint8_t> marked(nv, 0);
  std::vector<Vec3> trial(nv);
  for (size_t i = 0; i < nv; ++i) trial[i] = s.x[i] + d[i];
  put_positions(trial, mesh);
  std::vector<double> after = min_scaled_jacobians(mesh);
  const double floor = s.options.quality_floor;
  for (int round = 0; mark_folded(mesh, before, after, floor, marked) > 0; ++round) {
    ++report.step_halvings;
    for (size_t i = 0; i < nv; ++i)
      if (marked[i]) {
        t[i] = round < kMaxHalvings ? t[i] / 2 : 0.0;
        trial[i] = s.x[i] + t[i] * d[i];
        mesh.V.row(Index(i)) = trial[i].transpose();
      }
    update_around(mesh, s.vertex_hexes, marked, after);
  }
  Index held = 0;
  for (size_t i = 0; i < nv; ++i) {
    state.last_step[i] = t[i] * d[i];
    state.cut[i] = t[i] < 1.0;
    held += t[i] == 0 && d[i] != Vec3::Zero();
  }
  s.x.swap(trial);
  state.quality = std::move(after);
  return held;
}

// Largest |d_i| / h_i: the damped step before the line search (a step cut short to keep
// hexes unfolded is not convergence).
double largest_relative_step(const std::vector<Vec3>& d, const std::vector<double>& h) {
  double worst = 0;
  for (size_t i = 0; i < d.size(); ++i)
    if (h[i] > 0) worst = std::max(worst, d[i].norm() / h[i]);
  return worst;
}

// The vertices whose springs are evened out (α > 0).
Index blended_vertices(const PicardState& state) {
  return Index(
      std::count_if(state.blend.begin(), state.blend.end(), [](double a) { return a > 0; }));
}

// Picard iteration on Eq. 5's fixed point: at the current positions the stiffnesses,
// evened out where earlier steps had to be cut (spring_blend.hpp), the frozen-stiffness
// systems solved (frozen_springs.hpp), a damped step towards their solution as far as no
// hex folds; until no vertex moves by more than `tolerance` (report.converged) or
// `max_iterations` solves.
void picard_iterations(Springs& s, HexMesh& mesh, PicardState& state, double tolerance,
                       int max_iterations, RelocationReport& report) {
  const size_t nv = s.x.size();
  const double inner = kInnerFraction * tolerance;
  while (report.iterations < max_iterations) {
    update_stiffness(s, report);
    const std::vector<double> h = mean_edge_lengths(s.adj, s.x);
    report.equilibrium_residual = equilibrium_residual(s.adj, s.stiffness, s.free_axes, h, s.x);
    raise_blend(s.adj, state.cut, state.blend);
    const std::vector<double> k = blended_stiffness(s.edges, s.stiffness, state.blend);
    std::vector<Vec3> y = s.x;
    const FrozenSolveReport solve =
        solve_frozen_springs(s.adj, k, s.free_axes, h, inner, kMaxLinearIterations, y,
                             s.options.multigrid && s.lattice ? &*s.lattice : nullptr);
    report.linear_iterations += solve.iterations;
    const std::vector<Vec3> d = damped_displacements(s, y, state);
    const Index held = fold_free_step(s, mesh, d, state, report);
    ++report.iterations;
    report.vertex_updates += std::int64_t(nv);
    report.max_relative_move = largest_relative_step(d, h);
    report.history.push_back(report.max_relative_move);
    report.held_vertices += held;
    report.blended_vertices = blended_vertices(state);
    if (report.max_relative_move <= tolerance) {
      report.converged = true;
      return;
    }
  }
}

// A lattice level's state handed to the next finer one: its positions and blends.
struct LevelResult {
  Cells cells{};
  std::vector<Vec3> x;
  std::vector<double> blend;
};

// Starts a lattice's iteration (s.lattice) from the coarser level's result: its positions and
// blends interpolated (lattice.hpp), the vertices moved there as far as no hex folds
// (fold_free_step; the cuts raise the blends at the first solve as any cut does).
void start_from_coarser(Springs& s, HexMesh& mesh, const LevelResult& coarser, PicardState& state,
                        RelocationReport& report) {
  const Cells& cells = *s.lattice;
  std::vector<Vec3> target = resample_lattice(coarser.x, coarser.cells, cells);
  snap_to_box(mesh, target);
  std::vector<Vec3> d(s.x.size());
  for (size_t i = 0; i < d.size(); ++i) d[i] = target[i] - s.x[i];
  fold_free_step(s, mesh, d, state, report);
  std::fill(state.last_step.begin(), state.last_step.end(), Vec3::Zero());
  state.blend = resample_lattice(coarser.blend, coarser.cells, cells);
}

// The nested start: Picard on each coarser lattice over the mesh's box (its start the
// fine start resampled, then the coarser level's result), to kCoarseTolerance × the
// tolerance; each level's solves, CG iterations and time in report.levels.
LevelResult coarse_levels(const Springs& fine, const HexMesh& mesh, const std::vector<Cells>& cells,
                          RelocationReport& report) {
  LevelResult result;
  for (size_t l = 0; l + 1 < cells.size(); ++l) {
    Stopwatch clock;
    HexMesh coarse = overlay_grid(mesh.box, cells[l][0], cells[l][1], cells[l][2]);
    Springs s = springs_of(coarse, fine.field, fine.options);
    s.x = resample_lattice(fine.x, cells.back(), cells[l]);
    snap_to_box(coarse, s.x);
    PicardState state(s.x.size());
    RelocationReport level;
    if (l > 0) start_from_coarser(s, coarse, result, state, level);
    picard_iterations(s, coarse, state, kCoarseTolerance * fine.options.tolerance,
                      fine.options.max_iterations, level);
    report.levels.push_back({cells[l], level.iterations, level.linear_iterations, level.converged,
                             level.max_relative_move, clock.seconds()});
    report.linear_iterations += level.linear_iterations;
    report.metric_queries += level.metric_queries;
    report.query_seconds += level.query_seconds;
    result = {cells[l], std::move(s.x), std::move(state.blend)};
  }
  return result;
}

// Picard on the mesh, from the nested start when the mesh is a lattice and
// options.levels allows coarser ones (lattice.hpp).
void picard_relocation(Springs& s, HexMesh& mesh, RelocationReport& report) {
  PicardState state(s.x.size());
  const std::optional<Cells>& fine = s.lattice;
  if (fine) {
    const std::vector<Cells> cells = lattice_levels(*fine, s.options.levels, kMinLevelCells);
    if (cells.size() > 1) {
      const LevelResult coarser = coarse_levels(s, mesh, cells, report);
      start_from_coarser(s, mesh, coarser, state, report);
    }
  }
  Stopwatch clock;
  const std::int64_t cg_before = report.linear_iterations;
  picard_iterations(s, mesh, state, s.options.tolerance, s.options.max_iterations, report);
  if (!report.levels.empty())
    report.levels.push_back({*fine, report.iterations, report.linear_iterations - cg_before,
                             report.converged, report.max_relative_move, clock.seconds()});
}

}  // namespace

RelocationReport relocate(HexMesh& mesh, const metric::MetricField& field, const Options& options) {
  options.validate();
  Stopwatch total;
  RelocationReport report;
  report.solver = options.solver;
  const Index nv = mesh.vertices();
  OM_ASSERT(mesh.on_box.size() == size_t(nv), "relocate: on_box must have one entry per vertex");
  OM_ASSERT(mesh.V.allFinite(), "relocate: non-finite vertex coordinates");
  if (options.max_iterations == 0 || nv == 0 || mesh.hexes() == 0) {
    report.seconds = total.seconds();
    return report;
  }
  Springs s = springs_of(mesh, field, options);
  report.setup_seconds = total.seconds();
  if (options.solver == Solver::jacobi)
    jacobi_iterations(s, report);
  else
    picard_relocation(s, mesh, report);
  for (Index i = 0; i < nv; ++i) mesh.V.row(i) = s.x[size_t(i)].transpose();
  report.seconds = total.seconds();
  return report;
}

}  // namespace octometric::hexmesh
