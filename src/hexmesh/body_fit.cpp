#include "hexmesh/body_fit.hpp"

#include <Eigen/SVD>
#include <algorithm>

#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "hexmesh/extract_hexes.hpp"
#include "hexmesh/quality.hpp"
#include "hexmesh/vertex_hexes.hpp"

namespace octometric::hexmesh {
namespace {

constexpr int kReleaseRounds = 6;       // optimisations again after releasing features, at most
constexpr double kReleaseBelow = 0.05;  // features released around hexes below this quality
constexpr int kFreeRounds = 3;    // optimisations again after freeing boundary vertices, at most
constexpr int kLocalRings = 3;    // rings of hexes optimised again around the poor ones
constexpr int kFreeRings = 6;     // the same after freeing boundary vertices (a wider untangling)
constexpr Index kFreeAtMost = 8;  // inverted hexes freeing is tried on (or 0.1 % of the hexes)
constexpr double kQualityBelow = 0.3;  // the quality rounds' hexes: below the acceptance bar

Vec3 point(const HexMesh& mesh, Index v) {
  return mesh.V.row(v).transpose();
}

HexMesh as_mesh(const HexSubmesh& sub) {
  HexMesh m;
  m.V = sub.V;
  m.H = sub.H;
  m.level.assign(size_t(sub.H.rows()), 0);
  m.on_box.assign(size_t(sub.V.rows()), 0);
  return m;
}

// After the projection: each copy of the buffer layer (a layer hex's corner k < 4) moves
// by its original's (corner k + 4) projection, so the layer keeps its thickness and the
// hexes their shape where the surface is near the core's boundary.
void follow_projection(HexMesh& mesh, const std::vector<int>& layer, const Points& before) {
  std::vector<char> moved(size_t(mesh.vertices()), 0);
  for (Index h = 0; h < mesh.hexes(); ++h)
    for (int k = 0; k < 4 && layer[size_t(h)] == 1; ++k) {
      const Index copy = mesh.H(h, k), original = mesh.H(h, k + 4);
      if (moved[size_t(copy)]) continue;
      moved[size_t(copy)] = 1;
      mesh.V.row(copy) += mesh.V.row(original) - before.row(original);
    }
}

// The hex's own axes: the rotation of the polar decomposition J = Q P of its centre
// Jacobian (identity when J is singular or folded).
Mat3 hex_frame(const HexMesh& mesh, Index h) {
  const Mat3 J = centre_jacobian(mesh, h);
  if (!(J.determinant() > 0)) return Mat3::Identity();
  const Eigen::JacobiSVD<Mat3> svd(J, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose();
}

// W = Q diag(s): the box along the frame Q whose sides have metric length 1,
// s_k = 1 / sqrt(q_kᵀ M q_k).
Mat3 box_target(const Mat3& Q, const metric::Metric& M) {
  Mat3 W;
  for (int k = 0; k < 3; ++k) W.col(k) = Q.col(k) / std::sqrt(M.quadratic(Q.col(k)));
  return W;
}

// The roles for optimising again around the hexes `poor` only: every vertex farther than
// `rings` rings of hexes from their corners is held fixed. The rest of the mesh has
// converged already, and a whole-mesh optimisation per round made a gear's rounds take
// minutes.
std::vector<VertexRole> local_roles(const HexMesh& mesh, const VertexHexes& around,
                                    const std::vector<VertexRole>& role,
                                    const std::vector<Index>& poor, int rings) {
  const std::vector<char> near = vertices_near(mesh, around, poor, rings);
  std::vector<VertexRole> out = role;
  for (size_t v = 0; v < out.size(); ++v)
    if (!near[v]) out[v] = VertexRole::fixed;
  return out;
}

// The most inverted hexes freeing is tried on: a local repair of a few places, not a way
// to turn a mesh tangled all over (a wall thinner than its core) into one off the surface.
Index local_repair_limit(const HexMesh& mesh) {
  return std::max<Index>(kFreeAtMost, mesh.hexes() / 1000);
}

// Vertex v stops keeping to its feature: its curve, if any, counts as dropped, its corner
// as no longer captured, and it takes the role `to` (surface or free).
void drop_feature(BoundaryFit& b, Index v, VertexRole to) {
  if (b.role[size_t(v)] == VertexRole::curve) b.dropped_curve[size_t(b.curve[size_t(v)])] = 1;
  if (b.corner_of[size_t(v)] >= 0) --b.corners_captured;
  b.corner_of[size_t(v)] = -1;
  b.curve[size_t(v)] = -1;
  b.role[size_t(v)] = to;
}

// Validity before the surface, the last resort: the boundary vertices of the hexes still
// inverted once no feature is left to release become free (they may leave the surface;
// the Hausdorff distance says how far). Returns how many.
Index free_boundary(const HexMesh& mesh, const std::vector<Index>& inverted, BoundaryFit& b) {
  Index freed = 0;
  for (Index h : inverted)
    for (int k = 0; k < 8; ++k) {
      const Index v = mesh.H(h, k);
      if (b.role[size_t(v)] == VertexRole::free) continue;
      drop_feature(b, v, VertexRole::free);
      ++freed;
    }
  b.freed_vertices += freed;
  return freed;
}

// The hexes sharing a vertex with one of `hexes` (these included), ascending.
std::vector<Index> hexes_touching(const HexMesh& mesh, const VertexHexes& around,
                                  const std::vector<Index>& hexes) {
  std::vector<Index> out;
  for (const Index h : hexes)
    for (int k = 0; k < 8; ++k)
      for (const Index g : around.around(mesh.H(h, k))) out.push_back(g);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// Whether a vertex freed in a round (free now, not before) moved farther from where it was
// than twice its mean distance to the other corners of its hexes (the local size).
bool freed_too_far(const HexMesh& mesh, const VertexHexes& around, const Points& before,
                   const std::vector<VertexRole>& was, const std::vector<VertexRole>& is) {
  for (Index v = 0; v < mesh.vertices(); ++v) {
    if (is[size_t(v)] != VertexRole::free || was[size_t(v)] == VertexRole::free) continue;
    double sum = 0;
    int count = 0;
    for (Index h : around.around(v))
      for (int k = 0; k < 8; ++k)
        if (const Index w = mesh.H(h, k); w != v) {
          sum += (before.row(w) - before.row(v)).norm();
          ++count;
        }
    if ((mesh.V.row(v) - before.row(v)).norm() > 2 * sum / std::max(1, count)) return true;
  }
  return false;
}

// The hexes whose min scaled Jacobian is at most `quality` (the measure the output is
// judged by; 0: the inverted and degenerate ones).
std::vector<Index> hexes_at_most(const HexMesh& mesh, double quality) {
  const std::vector<double> sj = min_scaled_jacobians(mesh);
  std::vector<Index> out;
  for (Index h = 0; h < mesh.hexes(); ++h)
    if (!(sj[size_t(h)] > quality)) out.push_back(h);
  return out;
}

// What the last resort repairs: the inverted hexes, or when there are none, the nearly
// flat ones (min scaled Jacobian ≤ kReleaseBelow, of no more use to a solver).
struct Damage {
  std::vector<Index> inverted, flat;
  const std::vector<Index>& targets() const { return inverted.empty() ? flat : inverted; }
  /// Fewer inverted, or as few and fewer flat.
  bool better_than(const Damage& d) const {
    return inverted.size() < d.inverted.size() ||
           (inverted.size() == d.inverted.size() && flat.size() < d.flat.size());
  }
};

Damage damage_of(const HexMesh& mesh) {
  return {hexes_at_most(mesh, 0), hexes_at_most(mesh, kReleaseBelow)};
}

// Validity before features: the curve and corner vertices of the hexes the optimisation
// left inverted or nearly flat (`poor`) and of the hexes sharing a vertex with them (a fold
// at a feature is often held by the feature's next vertex, one hex away) become surface
// vertices, their curves no longer captured. Returns how many.
Index release_features(const HexMesh& mesh, const VertexHexes& around,
                       const std::vector<Index>& poor, BoundaryFit& b) {
  std::vector<char> near(size_t(mesh.vertices()), 0);
  for (Index h : poor)
    for (int k = 0; k < 8; ++k)
      for (Index g : around.around(mesh.H(h, k)))
        for (int j = 0; j < 8; ++j) near[size_t(mesh.H(g, j))] = 1;
  Index released = 0;
  for (Index v = 0; v < mesh.vertices(); ++v) {
    const VertexRole r = b.role[size_t(v)];
    if (!near[size_t(v)] || (r != VertexRole::curve && r != VertexRole::fixed)) continue;
    drop_feature(b, v, VertexRole::surface);
    ++released;
  }
  b.released_vertices += released;
  return released;
}

// Validity before features, then before the surface (body_fit.hpp, step 4): rounds of
// releasing features around the poor hexes, then of freeing the boundary vertices of the
// few still inverted, each followed by `optimize(around, poor, rings)` near them
// (kLocalRings rings of hexes; kFreeRings after freeing, as a fold the freed vertices
// alone cannot undo may need its neighbours' room: pump_bottom's one buffer hex at
// scaled Jacobian -0.0003); a free round that leaves no fewer inverted or lets a vertex
// wander off is undone.
template <typename Optimize>
void validity_rounds(BodyFit& fit, Optimize&& optimize) {
  const VertexHexes around = vertex_hexes(fit.mesh);
  const auto again = [&](const std::vector<Index>& poor, int rings) {
    const OptimizeReport r = optimize(around, poor, rings);
    fit.optimize.vertex_updates += r.vertex_updates;
    fit.optimize.still_inverted = r.still_inverted;
    fit.optimize.inverted_after = r.inverted_after;
    fit.optimize.converged = r.converged;
  };
  for (int round = 0; round < kReleaseRounds; ++round) {
    const std::vector<Index> poor = hexes_at_most(fit.mesh, kReleaseBelow);
    if (poor.empty() || release_features(fit.mesh, around, poor, fit.boundary) == 0) break;
    again(poor, kLocalRings);
  }
  Damage damage = damage_of(fit.mesh);
  for (int round = 0; round < kFreeRounds; ++round) {
    const std::vector<Index>& target = damage.targets();
    if (target.empty() || Index(target.size()) > local_repair_limit(fit.mesh)) break;
    const Points kept = fit.mesh.V;
    const BoundaryFit kept_boundary = fit.boundary;
    if (free_boundary(fit.mesh, target, fit.boundary) == 0 &&
        free_boundary(fit.mesh, hexes_touching(fit.mesh, around, target), fit.boundary) == 0)
      break;
    again(target, kFreeRings);
    Damage after = damage_of(fit.mesh);
    if (after.better_than(damage) &&
        !freed_too_far(fit.mesh, around, kept, kept_boundary.role, fit.boundary.role)) {
      damage = std::move(after);
      continue;
    }
    fit.mesh.V = kept;  // no better, or a vertex wandered off: the round is undone
    fit.boundary = kept_boundary;
    break;
  }
}

// A later polish's report folded into the first's: its quality, the work of both.
void absorb(OptimizeReport& report, const OptimizeReport& more) {
  report.worst_iterations += more.worst_iterations;
  report.vertex_updates += more.vertex_updates;
  report.vertex_moves += more.vertex_moves;
  report.min_sj_after = more.min_sj_after;
  report.mean_sj_after = more.mean_sj_after;
  report.seconds += more.seconds;
}

// Quality before features and the surface, guarded (body_fit.hpp, step 4): rounds on the
// hexes still below kQualityBelow after the polishes. The features around them are
// released, or when none is left there, the boundary vertices of a few of them freed; the
// vertices within kFreeRings rings are optimised again (`optimize`) and the mesh polished
// (`polish`), `rounds` times at most. A round is kept only when the worst hex rose, no hex is
// inverted and no freed vertex wandered off; otherwise it is undone and the rounds end. Returns the
// rounds kept.
template <typename Optimize, typename Polish>
int quality_rounds(BodyFit& fit, int rounds, Optimize&& optimize, Polish&& polish) {
  double worst = fit.polish.min_sj_after;
  if (!(worst > 0)) return 0;  // hexes left inverted: the fit fails, nothing to raise
  const VertexHexes around = vertex_hexes(fit.mesh);
  int kept_rounds = 0;
  for (int round = 0; round < rounds; ++round) {
    const std::vector<Index> poor = hexes_at_most(fit.mesh, kQualityBelow);
    if (poor.empty()) break;
    const Points kept = fit.mesh.V;
    const BoundaryFit kept_boundary = fit.boundary;
    if (release_features(fit.mesh, around, poor, fit.boundary) == 0 &&
        (Index(poor.size()) > local_repair_limit(fit.mesh) ||
         free_boundary(fit.mesh, poor, fit.boundary) == 0))
      break;
    const OptimizeReport r = optimize(around, poor, kFreeRings);
    fit.optimize.vertex_updates += r.vertex_updates;
    const OptimizeReport p = polish();
    if (r.inverted_after == 0 && p.min_sj_after > worst &&
        !freed_too_far(fit.mesh, around, kept, kept_boundary.role, fit.boundary.role)) {
      worst = p.min_sj_after;
      absorb(fit.polish, p);
      ++kept_rounds;
      continue;
    }
    fit.mesh.V = kept;  // the worst hex did not rise, or the round broke something: undone
    fit.boundary = kept_boundary;
    break;
  }
  return kept_rounds;
}

}  // namespace

std::vector<Mat3> metric_targets(const HexMesh& mesh, const metric::MetricField& field,
                                 metric::Interpolation how) {
  std::vector<Vec3> centroids(size_t(mesh.hexes()));
  for (Index h = 0; h < mesh.hexes(); ++h) {
    Vec3 c = Vec3::Zero();
    for (int k = 0; k < 8; ++k) c += point(mesh, mesh.H(h, k));
    centroids[size_t(h)] = c / 8;
  }
  std::vector<metric::Metric> M(centroids.size());
  field.metrics_at(centroids, M, how);
  std::vector<Mat3> W(M.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t h = 0; h < std::ptrdiff_t(M.size()); ++h)
    W[size_t(h)] = box_target(hex_frame(mesh, Index(h)), M[size_t(h)]);
  return W;
}

namespace {

// polish_worst_hexes at the optimisation's goal, then at goals raised by kGoalStep up to
// options.quality_goal (0.3, 0.5, 0.65 for 0.65): a polish never lowers the worst hex, so
// a higher goal's ladder, which holds a lower one's, never ends below it. One report
// (the first's min_sj_before, the last's quality, the moves of all).
OptimizeReport polish(BodyFit& fit, const VertexProjector& projector, const FitOptions& options) {
  constexpr double kGoalStep = 0.2;
  OptimizeOptions step = options.optimize;
  OptimizeReport report = polish_worst_hexes(fit.mesh, fit.boundary.role, &projector, step);
  // With hexes left inverted the fit fails: the higher goals would only spend time (every
  // hex of a tangled mesh is below them).
  while (report.min_sj_after > 0 && options.quality_goal > step.quality_goal) {
    step.quality_goal = std::min(step.quality_goal + kGoalStep, options.quality_goal);
    absorb(report, polish_worst_hexes(fit.mesh, fit.boundary.role, &projector, step));
  }
  return report;
}

}  // namespace

BodyFit fit_body(const HexMesh& mesh, const std::vector<std::uint8_t>& inside,
                 const metric::MetricField& field, const spatial::TriangleBVH& bvh,
                 const FeatureSet& features, const PatchSurfaces* patches,
                 const FitOptions& options) {
  BodyFit fit;
  Stopwatch clock;
  std::vector<std::uint8_t> core(inside.size());
  std::transform(inside.begin(), inside.end(), core.begin(), [](auto f) { return f ? 1 : 0; });
  const Index notches = fill_notches(mesh, bvh, core);
  fit.core = repair_core(mesh, core);
  fit.core.notches = notches;
  fit.core.given -= notches;  // the inside hexes, as flagged before the notches
  if (fit.core.hexes == 0) throw BadInput("the body-fitted mesh: no hex is inside the solid");
  fit.core_s = clock.seconds();

  // The buffer: the core pillowed as it is; hexes the copies fold (an S-shaped fan on a
  // staircase, a layer thinner than its quad's warp) are left to the untangling, as the
  // projection's are.
  clock.restart();
  fit.mesh = as_mesh(extract_hexes(mesh, core));
  fit.mesh.box = mesh.box;
  const Index core_hexes = fit.mesh.hexes();
  fit.buffer = pillow(fit.mesh, std::vector<char>(size_t(core_hexes), 1), options.buffer_fraction,
                      nullptr, false);
  fit.layer.assign(size_t(fit.mesh.hexes()), 1);
  std::fill(fit.layer.begin(), fit.layer.begin() + core_hexes, 0);
  fit.buffer_s = clock.seconds();

  clock.restart();
  const Points before = fit.mesh.V;
  const std::vector<Mat3> targets = metric_targets(fit.mesh, field, options.interpolation);
  fit.boundary = fit_boundary(fit.mesh, bvh, features, patches);
  follow_projection(fit.mesh, fit.layer, before);
  fit.projection_s = clock.seconds();

  clock.restart();
  const SurfaceProjector projector(bvh, features, fit.boundary, patches);
  fit.optimize = optimize_hexes(fit.mesh, fit.boundary.role, &projector, targets, options.optimize);
  const auto optimize_near = [&](const VertexHexes& around, const std::vector<Index>& poor,
                                 int rings) {
    return optimize_hexes(fit.mesh, local_roles(fit.mesh, around, fit.boundary.role, poor, rings),
                          &projector, targets, options.optimize);
  };
  validity_rounds(fit, optimize_near);
  fit.polish = polish(fit, projector, options);
  fit.quality_rounds = quality_rounds(fit, options.quality_rounds, optimize_near,
                                      [&] { return polish(fit, projector, options); });
  for (size_t c = 0; c < features.curves.size(); ++c)
    if (fit.boundary.captured[c] && fit.boundary.dropped_curve[c]) {
      --fit.boundary.curves_captured;
      fit.boundary.missed_length += features.curves[c].length();
    }
  fit.optimize_s = clock.seconds();
  fit.scaled_jacobian = min_scaled_jacobians(fit.mesh);
  return fit;
}

}  // namespace octometric::hexmesh
