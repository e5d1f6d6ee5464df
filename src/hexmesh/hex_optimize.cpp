#include "hexmesh/hex_optimize.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>

#include "core/error.hpp"
#include "core/option_error.hpp"
#include "core/stopwatch.hpp"
#include "hexmesh/quality.hpp"
#include "hexmesh/tmop_energy.hpp"
#include "hexmesh/vertex_hexes.hpp"

namespace octometric::hexmesh {
namespace {

constexpr OptionError bad{"optimize"};
constexpr double kInf = std::numeric_limits<double>::infinity();

// The three neighbours of each corner along the hex's edges, right-handed for a
// positively oriented hex (the order of quality.cpp).
constexpr int kCornerNeighbours[8][3] = {{1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7},
                                         {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3}};
// Sample 8 is the hex centre; 4 ∂N_i/∂(ξ, η, ζ) there for the trilinear map with corner 0
// at the reference origin, ξ toward corner 1, η toward 3, ζ toward 4.
constexpr int kCentre = 8;
constexpr int kCentreSign[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                   {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
// A colour's vertices are updated in parallel only from this many (thread start-up and the
// barrier cost more than a few dozen steps).
constexpr std::ptrdiff_t kParallelVertices = 64;
// Mean μ per sample below which a mesh counts as at its target: the floor of the energy
// that the convergence test's relative decrease is measured against (an energy tending
// to 0 decreases by a fixed fraction per sweep for ever).
constexpr double kEnergyFloor = 1e-4;
// Soft-min sharpness of phase 3's ascent direction (scaled Jacobians lie in [−1, 1]).
constexpr double kSoftMinBeta = 40;
// Phase 1's relaxed sweeps: the rings of hexes around the inverted ones whose vertices
// move, and the sweeps without a new fewest inverted before the phase stops.
constexpr int kRelaxedRings = 2;
constexpr int kRelaxedPatience = 10;

using HexPoints = std::array<Vec3, 8>;
// Orthonormal tangent directions: the first `dims` columns of u, the others zero.
struct Basis {
  Mat3 u;
  int dims;
};
using Colouring = std::vector<std::vector<Index>>;

struct Problem {
  HexMesh& mesh;
  const VertexHexes& around;
  const std::vector<VertexRole>& role;
  const VertexProjector* projector;
  const OptimizeOptions& options;
  std::vector<Mat3> target_inverse;  ///< #H: W_h⁻¹
  std::vector<double> delta;         ///< #H: δ of h_δ for the hex's samples
  std::vector<char> movable;         ///< #H: has a vertex that is not fixed
  bool strict = true;                ///< steps may not invert a valid hex
};

// The corners of hex h, its local corner `moved` (−1: none) at p instead.
HexPoints hex_points(const HexMesh& mesh, Index h, int moved, const Vec3& p) {
  HexPoints x;
  for (int c = 0; c < 8; ++c) x[size_t(c)] = c == moved ? p : Vec3(mesh.V.row(mesh.H(h, c)));
  return x;
}

int local_corner(const HexMesh& mesh, Index h, Index v) {
  for (int c = 0; c < 8; ++c)
    if (mesh.H(h, c) == v) return c;
  return -1;
}

// A_s: at corner s the edge vectors x_n − x_s to its neighbours (columns), at the centre
// ∂x/∂(ξ, η, ζ) = Σ_i x_i ∇N_i of the trilinear map.
Mat3 sample_jacobian(const HexPoints& x, int s) {
  Mat3 a;
  if (s == kCentre) {
    a.setZero();
    for (int i = 0; i < 8; ++i)
      for (int j = 0; j < 3; ++j) a.col(j) += (0.25 * kCentreSign[i][j]) * x[size_t(i)];
  } else {
    for (int j = 0; j < 3; ++j) a.col(j) = x[size_t(kCornerNeighbours[s][j])] - x[size_t(s)];
  }
  return a;
}

// b_{s,k} with A_s = x_k b_{s,k}ᵀ + (terms free of x_k), so ∂μ/∂x_k = (∂μ/∂A_s) b_{s,k}.
Vec3 sample_coefficient(int s, int k) {
  if (s == kCentre) return 0.25 * Vec3(kCentreSign[k][0], kCentreSign[k][1], kCentreSign[k][2]);
  if (s == k) return Vec3::Constant(-1);
  Vec3 b = Vec3::Zero();
  for (int j = 0; j < 3; ++j)
    if (kCornerNeighbours[s][j] == k) b[j] = 1;
  return b;
}

// The samples that corner k's position enters: corner k, its edge neighbours, the centre.
std::array<int, 5> samples_moved_by(int k) {
  return {k, kCornerNeighbours[k][0], kCornerNeighbours[k][1], kCornerNeighbours[k][2], kCentre};
}

// E_v(p) = Σ over the hexes around v of μ(W_h⁻¹ A_s) at the samples v moves, v at p; +∞
// outside the energy's domain. With `gradient` (and `hessian`), also ∂E_v/∂p (and
// ∂²E_v/∂p²), exactly (tmop_corner_energy).
double local_energy(const Problem& pb, Index v, const Vec3& p, Vec3* gradient,
                    Mat3* hessian = nullptr) {
  double e = 0;
  if (gradient) gradient->setZero();
  if (hessian) hessian->setZero();
  for (const Index h : pb.around.around(v)) {
    const int k = local_corner(pb.mesh, h, v);
    const HexPoints x = hex_points(pb.mesh, h, k, p);
    const Mat3& w_inv = pb.target_inverse[size_t(h)];
    const double delta = pb.delta[size_t(h)];
    for (const int s : samples_moved_by(k)) {
      const Mat3 t = w_inv * sample_jacobian(x, s);
      if (!gradient) {
        const double mu = tmop_energy(t, delta, pb.options.size_weight, nullptr);
        if (!std::isfinite(mu)) return kInf;
        e += mu;
        continue;
      }
      const CornerEnergy c =
          tmop_corner_energy(t, w_inv, sample_coefficient(s, k), delta, pb.options.size_weight);
      if (!std::isfinite(c.value)) return kInf;
      e += c.value;
      *gradient += c.gradient;
      if (hessian) *hessian += c.hessian;
    }
  }
  return e;
}

// A hex is valid when the Jacobian determinants at its 8 corners and its centre are > 0.
bool hex_valid(const HexPoints& x) {
  for (int s = 0; s <= kCentre; ++s)
    if (!(sample_jacobian(x, s).determinant() > 0)) return false;
  return true;
}

// No hex around v that is valid with v where it is becomes inverted with v at p.
bool keeps_valid(const Problem& pb, Index v, const Vec3& p) {
  const Vec3 now = pb.mesh.V.row(v);
  for (const Index h : pb.around.around(v)) {
    const int k = local_corner(pb.mesh, h, v);
    if (!hex_valid(hex_points(pb.mesh, h, k, p)) && hex_valid(hex_points(pb.mesh, h, k, now)))
      return false;
  }
  return true;
}

// ℓ_v: the mean length of the edges at v over its hexes (the step scale).
double mean_edge_length(const Problem& pb, Index v, const Vec3& p) {
  double sum = 0;
  int count = 0;
  for (const Index h : pb.around.around(v)) {
    const int k = local_corner(pb.mesh, h, v);
    for (const int n : kCornerNeighbours[k])
      sum += (pb.mesh.V.row(pb.mesh.H(h, n)).transpose() - p).norm();
    count += 3;
  }
  return count > 0 ? sum / count : 0.0;
}

// Orthonormal directions v may move in at p: R³ when free, else its projector's tangents.
Basis tangent_basis(const Problem& pb, Index v, const Vec3& p, double step) {
  const VertexRole role = pb.role[size_t(v)];
  if (role == VertexRole::free) return {Mat3::Identity(), 3};
  const int dims = role == VertexRole::surface ? 2 : 1;
  return {pb.projector->tangents(v, p, dims, step), dims};
}

// The step in the span of U: Newton, −U (UᵀHU)⁻¹ Uᵀg, when UᵀHU is positive definite
// (the unused directions padded with the identity); otherwise steepest descent −U Uᵀg
// scaled by the curvature |Uᵀg|²/(gᵀUUᵀHUUᵀg), or to length ℓ where that is not
// positive. Clipped to length ℓ.
Vec3 step_direction(const Basis& b, const Vec3& g, const Mat3* hessian, double length) {
  const Vec3 g_r = b.u.transpose() * g;
  Vec3 d = Vec3::Zero();
  if (hessian) {
    Mat3 h_r = b.u.transpose() * (*hessian) * b.u;
    for (int j = b.dims; j < 3; ++j) h_r(j, j) = 1;
    const Eigen::LLT<Mat3> llt(h_r);
    if (llt.info() == Eigen::Success) d = -b.u * llt.solve(g_r);
  }
  if (!(d.allFinite() && d.dot(g) < 0)) {
    const Vec3 descent = -b.u * g_r;
    const double curvature = hessian ? descent.dot(*hessian * descent) : 0.0;
    d = curvature > 0 ? Vec3((descent.squaredNorm() / curvature) * descent)
                      : Vec3(length / descent.norm() * descent);
  }
  const double n = d.norm();
  return n > length ? Vec3(d * (length / n)) : d;
}

// The point tried for v: p + d, projected onto v's constraint.
Vec3 constrained(const Problem& pb, Index v, const Vec3& q) {
  return pb.role[size_t(v)] == VertexRole::free ? q : pb.projector->project(v, q);
}

// One energy step of v (phases 1 and 2): direction from step_direction, halved until E_v
// decreases and (when strict) keeps_valid holds, or given up after line_search_halvings.
bool lower_energy(Problem& pb, Index v) {
  const Vec3 p = pb.mesh.V.row(v);
  const double length = mean_edge_length(pb, v, p);
  Vec3 g;
  Mat3 hessian;
  const double e0 = local_energy(pb, v, p, &g, &hessian);
  if (!(length > 0 && std::isfinite(e0) && g.allFinite())) return false;
  const Basis u = tangent_basis(pb, v, p, 1e-4 * length);
  if (!((u.u.transpose() * g).norm() * length > 1e-13 * std::max(1.0, e0))) return false;
  const Vec3 d = step_direction(u, g, hessian.allFinite() ? &hessian : nullptr, length);
  double t = 1;
  for (int i = 0; i <= pb.options.line_search_halvings; ++i, t *= 0.5) {
    const Vec3 q = constrained(pb, v, p + t * d);
    if (local_energy(pb, v, q, nullptr) < e0 && (!pb.strict || keeps_valid(pb, v, q))) {
      pb.mesh.V.row(v) = q.transpose();
      return true;
    }
  }
  return false;
}

// Scaled Jacobian of corner c: det of its three unit edge vectors (quality.hpp), 0 with a
// zero edge.
double corner_scaled_jacobian(const HexPoints& x, int c) {
  Mat3 a = sample_jacobian(x, c);
  for (int j = 0; j < 3; ++j) {
    const double n = a.col(j).norm();
    if (!(n > 0)) return 0;
    a.col(j) /= n;
  }
  return a.determinant();
}

// Scaled Jacobians q added one at a time: their minimum, and their soft-min
// −log(Σ e^(−β(q − shift)))/β + shift (shift near the minimum keeps the sum finite).
class SoftMin {
 public:
  explicit SoftMin(double shift) : shift_(shift) {}
  void add(double q) {
    worst_ = std::min(worst_, q);
    sum_ += std::exp(-kSoftMinBeta * (q - shift_));
  }
  std::array<double, 2> result() const { return {worst_, shift_ - std::log(sum_) / kSoftMinBeta}; }

 private:
  double shift_, worst_ = kInf, sum_ = 0;
};

// The scaled Jacobians of the corners v moves (itself and its edge neighbours in each of
// its hexes), v at p: their minimum and soft-min (SoftMin).
std::array<double, 2> local_scaled_jacobians(const Problem& pb, Index v, const Vec3& p,
                                             double shift) {
  SoftMin q(shift);
  for (const Index h : pb.around.around(v)) {
    const int k = local_corner(pb.mesh, h, v);
    const HexPoints x = hex_points(pb.mesh, h, k, p);
    for (const int s : samples_moved_by(k))
      if (s != kCentre) q.add(corner_scaled_jacobian(x, s));
  }
  return q.result();
}

// The smallest corner scaled Jacobian of a hex.
double hex_min_scaled_jacobian(const HexPoints& x) {
  double worst = kInf;
  for (int c = 0; c < 8; ++c) worst = std::min(worst, corner_scaled_jacobian(x, c));
  return worst;
}

// Phase 3's guard for v moving from p to q, whose corners' smallest scaled Jacobian is
// then `worst`: every hex around v keeps its min scaled Jacobian, or stays at least at
// min(worst, quality_goal), and none that was valid is inverted: a max–min step, in which
// a better hex may give up quality to the worst one, down to the worst's new value. (A
// floor at the goal alone held a worst hex beside neighbours at exactly the goal.)
bool no_hex_spoiled(const Problem& pb, Index v, const Vec3& p, const Vec3& q, double worst) {
  const double floor = std::min(worst, pb.options.quality_goal);
  for (const Index h : pb.around.around(v)) {
    const int k = local_corner(pb.mesh, h, v);
    const double before = hex_min_scaled_jacobian(hex_points(pb.mesh, h, k, p));
    const double after = hex_min_scaled_jacobian(hex_points(pb.mesh, h, k, q));
    if (after < std::min(before, floor)) return false;
  }
  return keeps_valid(pb, v, q);
}

// One max–min step of v (phase 3): up the soft-min's gradient (central differences in
// the span of U) from a quarter of ℓ_v, halved until the local minimum rises and
// no_hex_spoiled holds.
bool raise_worst(Problem& pb, Index v) {
  const Vec3 p = pb.mesh.V.row(v);
  const double length = mean_edge_length(pb, v, p);
  if (!(length > 0)) return false;
  const double m0 = local_scaled_jacobians(pb, v, p, 0)[0];
  const Basis u = tangent_basis(pb, v, p, 1e-4 * length);
  const double step = 1e-6 * length;
  Vec3 ascent = Vec3::Zero();
  for (int j = 0; j < u.dims; ++j) {
    const Vec3 e = step * u.u.col(j);
    const double up = local_scaled_jacobians(pb, v, p + e, m0)[1];
    const double down = local_scaled_jacobians(pb, v, p - e, m0)[1];
    ascent += (up - down) / (2 * step) * u.u.col(j);
  }
  if (!(ascent.norm() > 0 && ascent.allFinite())) return false;
  ascent *= 0.25 * length / ascent.norm();
  double t = 1;
  for (int i = 0; i <= pb.options.line_search_halvings; ++i, t *= 0.5) {
    const Vec3 q = constrained(pb, v, p + t * ascent);
    const double m1 = local_scaled_jacobians(pb, v, q, m0)[0];
    if (m1 > m0 && no_hex_spoiled(pb, v, p, q, m1)) {
      pb.mesh.V.row(v) = q.transpose();
      return true;
    }
  }
  return false;
}

// Greedy colouring of the movable vertices by ascending id: each takes the smallest colour
// of no movable vertex sharing a hex with it. The vertices of each colour, ascending.
Colouring colour_vertices(const HexMesh& mesh, const VertexHexes& around,
                          const std::vector<VertexRole>& role) {
  std::vector<int> colour(size_t(mesh.vertices()), -1);
  std::vector<char> used;
  Colouring by_colour;
  for (Index v = 0; v < mesh.vertices(); ++v) {
    if (role[size_t(v)] == VertexRole::fixed) continue;
    used.assign(by_colour.size() + 1, 0);
    for (const Index h : around.around(v))
      for (int c = 0; c < 8; ++c)
        if (const int other = colour[size_t(mesh.H(h, c))]; other >= 0) used[size_t(other)] = 1;
    const int mine = int(std::find(used.begin(), used.end(), 0) - used.begin());
    colour[size_t(v)] = mine;
    if (size_t(mine) == by_colour.size()) by_colour.emplace_back();
    by_colour[size_t(mine)].push_back(v);
  }
  return by_colour;
}

// One Gauss–Seidel sweep: the colours in order, the (active) vertices of one colour in
// parallel — they share no hex, so no step reads a position another step writes.
// Returns the steps taken; adds the steps tried to `tried`.
template <typename Step>
std::int64_t sweep(Problem& pb, const Colouring& colours, const std::vector<char>* active,
                   Step step, std::int64_t& tried) {
  std::int64_t moved = 0, visits = 0;
  for (const std::vector<Index>& vertices : colours) {
    const std::ptrdiff_t n = std::ptrdiff_t(vertices.size());
#pragma omp parallel for schedule(dynamic, 16) reduction(+ : moved, visits) \
    if (n >= kParallelVertices)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      const Index v = vertices[size_t(i)];
      if (active && !(*active)[size_t(v)]) continue;
      ++visits;
      if (step(pb, v)) ++moved;
    }
  }
  tried += visits;
  return moved;
}

// Per hex, det T at its worst sample (the hex is inverted where ≤ 0).
std::vector<double> worst_sample_dets(const Problem& pb) {
  std::vector<double> worst(size_t(pb.mesh.hexes()));
#pragma omp parallel for schedule(static) if (worst.size() >= 4096)
  for (std::ptrdiff_t h = 0; h < std::ptrdiff_t(worst.size()); ++h) {
    const HexPoints x = hex_points(pb.mesh, Index(h), -1, Vec3::Zero());
    double w = kInf;
    for (int s = 0; s <= kCentre; ++s)
      w = std::min(w, (pb.target_inverse[size_t(h)] * sample_jacobian(x, s)).determinant());
    worst[size_t(h)] = w;
  }
  return worst;
}

// Σ over the hexes and their 9 samples of μ with the hexes' δ, per hex in parallel and
// summed in hex order (the same sum for any thread count).
double mesh_energy(const Problem& pb) {
  std::vector<double> per_hex(size_t(pb.mesh.hexes()));
#pragma omp parallel for schedule(static) if (per_hex.size() >= 4096)
  for (std::ptrdiff_t h = 0; h < std::ptrdiff_t(per_hex.size()); ++h) {
    const HexPoints x = hex_points(pb.mesh, Index(h), -1, Vec3::Zero());
    double e = 0;
    for (int s = 0; s <= kCentre; ++s)
      e += tmop_energy(pb.target_inverse[size_t(h)] * sample_jacobian(x, s), pb.delta[size_t(h)],
                       pb.options.size_weight, nullptr);
    per_hex[size_t(h)] = e;
  }
  double sum = 0;
  for (const double e : per_hex) sum += e;
  return sum;
}

// Escobar's δ = sqrt(ε(ε − σ_min)) for the worst sample det σ_min (≤ 0) of the mesh.
double regularisation(double sigma_min, double eps) {
  return std::sqrt(eps * (eps - std::min(sigma_min, 0.0)));
}

// The vertices within `rings` rings of hexes of the movable hexes with worst[h] ≤ 0: where
// the relaxed rule may move vertices.
std::vector<char> near_inverted(const Problem& pb, const std::vector<double>& worst, int rings) {
  std::vector<Index> inverted;
  for (Index h = 0; h < pb.mesh.hexes(); ++h)
    if (pb.movable[size_t(h)] && !(worst[size_t(h)] > 0)) inverted.push_back(h);
  return vertices_near(pb.mesh, pb.around, inverted, rings);
}

// The movable hexes with worst[h] ≤ 0, and the smallest worst[h] over the movable ones.
std::pair<Index, double> inverted_movable(const Problem& pb, const std::vector<double>& worst) {
  Index count = 0;
  double sigma_min = kInf;
  for (size_t h = 0; h < worst.size(); ++h)
    if (pb.movable[h]) {
      sigma_min = std::min(sigma_min, worst[h]);
      count += !(worst[h] > 0);
    }
  return {count, sigma_min};
}

// Phase 1: sweeps with δ = regularisation(σ_min) for every hex, σ_min over the hexes that
// can change, until none of them is inverted or max_iterations. When a sweep lowers the
// energy (at its δ) by less than the tolerance with hexes still inverted, the strict rule
// gave up: continue without it (Escobar's own acceptance, energy only;
// relaxed_untangling) or stop. The relaxed sweeps move only the vertices within
// kRelaxedRings of the inverted hexes (elsewhere valid hexes would fold for a lower
// energy: on wj-narrow 24 inverted became 2,364), and stop after kRelaxedPatience sweeps
// without fewer inverted hexes than the best so far; the phase ends at its best positions.
void untangle(Problem& pb, const Colouring& colours, OptimizeReport& report) {
  Index best = std::numeric_limits<Index>::max();
  Points best_positions;
  int since_best = 0;
  for (int it = 0; it < pb.options.max_iterations; ++it) {
    const std::vector<double> worst = worst_sample_dets(pb);
    const auto [inverted, sigma_min] = inverted_movable(pb, worst);
    if (inverted < best) {
      best = inverted;
      best_positions = pb.mesh.V;
      since_best = 0;
    } else if (!pb.strict && ++since_best >= kRelaxedPatience) {
      break;
    }
    if (inverted == 0) break;
    std::fill(pb.delta.begin(), pb.delta.end(),
              regularisation(sigma_min, pb.options.untangle_margin));
    const double before = mesh_energy(pb);
    const std::vector<char> active =
        pb.strict ? std::vector<char>() : near_inverted(pb, worst, kRelaxedRings);
    report.vertex_moves +=
        sweep(pb, colours, pb.strict ? nullptr : &active, lower_energy, report.vertex_updates);
    ++report.untangle_iterations;
    if (!pb.strict) ++report.relaxed_iterations;
    if (before - mesh_energy(pb) > pb.options.tolerance * std::abs(before)) continue;
    if (!pb.strict || !pb.options.relaxed_untangling) break;
    pb.strict = false;
  }
  if (inverted_movable(pb, worst_sample_dets(pb)).first > best) pb.mesh.V = best_positions;
  pb.strict = true;
}

// Phase 2: sweeps with δ = 0 on the valid hexes (regularisation(σ_min) on any still
// inverted, so that the energy stays finite), until the energy's decrease over a sweep is
// below the tolerance times max(E, kEnergyFloor · 9#H). Returns whether it was.
bool smooth(Problem& pb, const Colouring& colours, OptimizeReport& report) {
  for (int it = 0; it < pb.options.max_iterations; ++it) {
    const std::vector<double> worst = worst_sample_dets(pb);
    const double delta =
        regularisation(*std::min_element(worst.begin(), worst.end()), pb.options.untangle_margin);
    for (size_t h = 0; h < worst.size(); ++h) pb.delta[h] = worst[h] > 0 ? 0 : delta;
    const double before = mesh_energy(pb);
    if (it == 0) report.energy_before = before;
    report.vertex_moves += sweep(pb, colours, nullptr, lower_energy, report.vertex_updates);
    ++report.smooth_iterations;
    report.energy_after = mesh_energy(pb);
    const double scale = std::max(before, kEnergyFloor * 9 * double(pb.mesh.hexes()));
    if (!(before - report.energy_after > pb.options.tolerance * scale)) return true;
  }
  return false;
}

// Phase 3: max–min sweeps over the movable vertices of the hexes whose min scaled
// Jacobian is below quality_goal, until no such vertex moves or worst_iterations.
void raise_worst_hexes(Problem& pb, const Colouring& colours, OptimizeReport& report) {
  std::vector<char> active(size_t(pb.mesh.vertices()));
  for (int it = 0; it < pb.options.worst_iterations; ++it) {
    const std::vector<double> quality = min_scaled_jacobians(pb.mesh);
    std::fill(active.begin(), active.end(), 0);
    bool any = false;
    for (Index h = 0; h < pb.mesh.hexes(); ++h) {
      if (!(quality[size_t(h)] < pb.options.quality_goal)) continue;
      for (int c = 0; c < 8; ++c) active[size_t(pb.mesh.H(h, c))] = 1;
      any = true;
    }
    if (!any) return;
    const std::int64_t moved = sweep(pb, colours, &active, raise_worst, report.vertex_updates);
    report.vertex_moves += moved;
    ++report.worst_iterations;
    if (moved == 0) return;
  }
}

// The hexes around the vertices `moved` (ascending, once each).
std::vector<Index> hexes_around(const Problem& pb, const std::vector<Index>& moved) {
  std::vector<Index> hexes;
  for (const Index v : moved)
    for (const Index g : pb.around.around(v)) hexes.push_back(g);
  std::sort(hexes.begin(), hexes.end());
  hexes.erase(std::unique(hexes.begin(), hexes.end()), hexes.end());
  return hexes;
}

// The corner scaled Jacobians of `hexes` at the mesh's positions: their minimum and
// soft-min (SoftMin).
std::array<double, 2> hexes_scaled_jacobians(const Problem& pb, const std::vector<Index>& hexes,
                                             double shift) {
  SoftMin q(shift);
  for (const Index g : hexes) {
    const HexPoints x = hex_points(pb.mesh, g, -1, Vec3::Zero());
    for (int c = 0; c < 8; ++c) q.add(corner_scaled_jacobian(x, c));
  }
  return q.result();
}

// One joint max–min step of the movable corners of hex h (phase 3, after the single-vertex
// steps stall: a worst hex whose quality no one corner's move raises, as a thin buffer hex
// under wide faces): up the soft-min's gradient over all of them at once (central
// differences in each corner's tangent space), the largest corner's step a quarter of its
// ℓ_v, halved until the hexes' smallest corner scaled Jacobian rises with no hex around
// them spoiled (no_hex_spoiled's rule) or inverted; else the corners are put back.
bool raise_hex_jointly(Problem& pb, Index h) {
  std::vector<Index> moved;
  for (int c = 0; c < 8; ++c)
    if (pb.role[size_t(pb.mesh.H(h, c))] != VertexRole::fixed) moved.push_back(pb.mesh.H(h, c));
  if (moved.empty()) return false;
  const std::vector<Index> hexes = hexes_around(pb, moved);
  std::vector<double> before(hexes.size());
  std::vector<char> valid(hexes.size());
  for (size_t i = 0; i < hexes.size(); ++i) {
    const HexPoints x = hex_points(pb.mesh, hexes[i], -1, Vec3::Zero());
    before[i] = hex_min_scaled_jacobian(x);
    valid[i] = hex_valid(x);
  }
  const double m0 = hexes_scaled_jacobians(pb, hexes, 0)[0];
  std::vector<Vec3> p(moved.size()), ascent(moved.size(), Vec3::Zero());
  double reach = kInf;  // the smallest ℓ_v / |ascent_v|
  for (size_t i = 0; i < moved.size(); ++i) {
    const Index v = moved[i];
    p[i] = pb.mesh.V.row(v);
    const double length = mean_edge_length(pb, v, p[i]);
    if (!(length > 0)) return false;
    const Basis u = tangent_basis(pb, v, p[i], 1e-4 * length);
    const double step = 1e-6 * length;
    for (int j = 0; j < u.dims; ++j) {
      pb.mesh.V.row(v) = (p[i] + step * u.u.col(j)).transpose();
      const double up = hexes_scaled_jacobians(pb, hexes, m0)[1];
      pb.mesh.V.row(v) = (p[i] - step * u.u.col(j)).transpose();
      const double down = hexes_scaled_jacobians(pb, hexes, m0)[1];
      ascent[i] += (up - down) / (2 * step) * u.u.col(j);
    }
    pb.mesh.V.row(v) = p[i].transpose();
    if (!ascent[i].allFinite()) return false;
    if (ascent[i].norm() > 0) reach = std::min(reach, length / ascent[i].norm());
  }
  if (!std::isfinite(reach)) return false;
  double t = 0.25 * reach;
  for (int k = 0; k <= pb.options.line_search_halvings; ++k, t *= 0.5) {
    for (size_t i = 0; i < moved.size(); ++i)
      pb.mesh.V.row(moved[i]) = constrained(pb, moved[i], p[i] + t * ascent[i]).transpose();
    const double m1 = hexes_scaled_jacobians(pb, hexes, m0)[0];
    bool ok = m1 > m0;
    const double floor = std::min(m1, pb.options.quality_goal);
    for (size_t i = 0; ok && i < hexes.size(); ++i) {
      const HexPoints x = hex_points(pb.mesh, hexes[i], -1, Vec3::Zero());
      ok = hex_min_scaled_jacobian(x) >= std::min(before[i], floor) && (!valid[i] || hex_valid(x));
    }
    if (ok) return true;
  }
  for (size_t i = 0; i < moved.size(); ++i) pb.mesh.V.row(moved[i]) = p[i].transpose();
  return false;
}

// Phase 3's last part: joint steps of the hexes still below quality_goal, worst first
// (ties by id), one at a time, until none rises or worst_iterations rounds.
void raise_worst_jointly(Problem& pb, OptimizeReport& report) {
  for (int it = 0; it < pb.options.worst_iterations; ++it) {
    const std::vector<double> quality = min_scaled_jacobians(pb.mesh);
    std::vector<Index> poor;
    for (Index h = 0; h < pb.mesh.hexes(); ++h)
      if (pb.movable[size_t(h)] && quality[size_t(h)] < pb.options.quality_goal) poor.push_back(h);
    std::sort(poor.begin(), poor.end(), [&](Index a, Index b) {
      return quality[size_t(a)] != quality[size_t(b)] ? quality[size_t(a)] < quality[size_t(b)]
                                                      : a < b;
    });
    std::int64_t moved = 0;
    for (const Index h : poor) {
      ++report.vertex_updates;
      if (raise_hex_jointly(pb, h)) ++moved;
    }
    report.vertex_moves += moved;
    if (moved == 0) return;
  }
}

// Per hex, whether any of its vertices may move.
std::vector<char> movable_hexes(const HexMesh& mesh, const std::vector<VertexRole>& role) {
  std::vector<char> movable(size_t(mesh.hexes()), 0);
  for (Index h = 0; h < mesh.hexes(); ++h)
    for (int c = 0; c < 8; ++c)
      if (role[size_t(mesh.H(h, c))] != VertexRole::fixed) movable[size_t(h)] = 1;
  return movable;
}

// W_h⁻¹ per hex: of target[h], or (1/ℓ_h) I with ℓ_h the hex's mean edge length.
std::vector<Mat3> target_inverses(const HexMesh& mesh, const std::vector<Mat3>& target) {
  std::vector<Mat3> inverse(size_t(mesh.hexes()));
  for (Index h = 0; h < mesh.hexes(); ++h) {
    if (!target.empty()) {
      const Mat3& w = target[size_t(h)];
      if (!(w.allFinite() && w.determinant() > 0))
        throw BadInput("optimize_hexes: target of hex " + std::to_string(h) +
                       " has det <= 0 or is not finite");
      inverse[size_t(h)] = w.inverse();
      continue;
    }
    double sum = 0;
    for (const auto& e : kHexEdge)
      sum += (mesh.V.row(mesh.H(h, e[0])) - mesh.V.row(mesh.H(h, e[1]))).norm();
    if (!(sum > 0 && std::isfinite(sum)))
      throw BadInput("optimize_hexes: hex " + std::to_string(h) + " has no size");
    inverse[size_t(h)] = Mat3::Identity() * (12 / sum);
  }
  return inverse;
}

void check_inputs(const HexMesh& mesh, const std::vector<VertexRole>& role,
                  const VertexProjector* projector, const std::vector<Mat3>& target) {
  if (role.size() != size_t(mesh.vertices()))
    throw BadOption("optimize_hexes: " + std::to_string(role.size()) + " roles for " +
                    std::to_string(mesh.vertices()) + " vertices");
  if (!target.empty() && target.size() != size_t(mesh.hexes()))
    throw BadOption("optimize_hexes: " + std::to_string(target.size()) + " targets for " +
                    std::to_string(mesh.hexes()) + " hexes");
  const bool constrained = std::any_of(role.begin(), role.end(), [](VertexRole r) {
    return r == VertexRole::surface || r == VertexRole::curve;
  });
  if (constrained && !projector)
    throw BadOption("optimize_hexes: surface or curve vertices need a projector");
}

// The problem over `mesh` (its vertex-hex table `around`) with per-hex δ 0.
Problem problem_of(HexMesh& mesh, const VertexHexes& around, const std::vector<VertexRole>& role,
                   const VertexProjector* projector, const std::vector<Mat3>& target,
                   const OptimizeOptions& options) {
  return {mesh,
          around,
          role,
          projector,
          options,
          target_inverses(mesh, target),
          std::vector<double>(size_t(mesh.hexes()), 0.0),
          movable_hexes(mesh, role)};
}

// The min and the mean over hexes of min_scaled_jacobian.
std::array<double, 2> quality_summary(const HexMesh& mesh) {
  const std::vector<double> q = min_scaled_jacobians(mesh);
  if (q.empty()) return {1, 1};
  double sum = 0;
  for (const double x : q) sum += x;
  return {*std::min_element(q.begin(), q.end()), sum / double(q.size())};
}

}  // namespace

Mat3 VertexProjector::tangents(Index vertex, const Vec3& p, int dims, double step) const {
  Mat3 jac;
  for (int j = 0; j < 3; ++j) {
    const Vec3 e = step * Vec3::Unit(j);
    jac.col(j) = (project(vertex, p + e) - project(vertex, p - e)) / (2 * step);
  }
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(0.5 * (jac + jac.transpose()));
  Mat3 u = Mat3::Zero();
  for (int j = 0; j < dims; ++j) u.col(j) = eig.eigenvectors().col(2 - j);
  return u;
}

void OptimizeOptions::validate() const {
  if (max_iterations < 1) bad("max-iterations", max_iterations, ">= 1");
  if (!(tolerance >= 0 && tolerance < 1)) bad("tolerance", tolerance, "in [0, 1)");
  if (!(untangle_margin > 0 && std::isfinite(untangle_margin)))
    bad("untangle-margin", untangle_margin, "> 0");
  if (!(size_weight >= 0 && std::isfinite(size_weight))) bad("size-weight", size_weight, ">= 0");
  if (!(quality_goal > -1 && quality_goal <= 1)) bad("quality-goal", quality_goal, "in (-1, 1]");
  if (worst_iterations < 0) bad("worst-iterations", worst_iterations, ">= 0");
  if (!(line_search_halvings >= 0 && line_search_halvings <= 60))
    bad("line-search-halvings", line_search_halvings, "in [0, 60]");
}

OptimizeReport optimize_hexes(HexMesh& mesh, const std::vector<VertexRole>& role,
                              const VertexProjector* projector, const std::vector<Mat3>& target,
                              const OptimizeOptions& options) {
  const Stopwatch clock;
  options.validate();
  check_inputs(mesh, role, projector, target);
  OptimizeReport report;
  if (mesh.hexes() == 0) {
    report.converged = true;
    return report;
  }
  const VertexHexes around = vertex_hexes(mesh);
  Problem pb = problem_of(mesh, around, role, projector, target, options);
  const Colouring colours = colour_vertices(mesh, around, role);

  std::vector<double> worst = worst_sample_dets(pb);
  report.inverted_before =
      Index(std::count_if(worst.begin(), worst.end(), [](double w) { return !(w > 0); }));
  report.min_sj_before = quality_summary(mesh)[0];

  untangle(pb, colours, report);
  const bool smoothed = smooth(pb, colours, report);
  report.min_sj_smoothed = quality_summary(mesh)[0];
  raise_worst_hexes(pb, colours, report);

  worst = worst_sample_dets(pb);
  for (Index h = 0; h < mesh.hexes(); ++h)
    if (!(worst[size_t(h)] > 0)) report.still_inverted.push_back(h);
  report.inverted_after = Index(report.still_inverted.size());
  const auto [min_sj, mean_sj] = quality_summary(mesh);
  report.min_sj_after = min_sj;
  report.mean_sj_after = mean_sj;
  report.converged = smoothed && report.inverted_after == 0;
  report.seconds = clock.seconds();
  return report;
}

OptimizeReport polish_worst_hexes(HexMesh& mesh, const std::vector<VertexRole>& role,
                                  const VertexProjector* projector,
                                  const OptimizeOptions& options) {
  Stopwatch clock;
  options.validate();
  check_inputs(mesh, role, projector, {});
  OptimizeReport report;
  if (mesh.hexes() == 0) return report;
  const VertexHexes around = vertex_hexes(mesh);
  Problem pb = problem_of(mesh, around, role, projector, {}, options);
  const Colouring colours = colour_vertices(mesh, around, role);
  report.min_sj_before = quality_summary(mesh)[0];
  raise_worst_hexes(pb, colours, report);
  raise_worst_jointly(pb, report);
  const auto [min_sj, mean_sj] = quality_summary(mesh);
  report.min_sj_after = min_sj;
  report.mean_sj_after = mean_sj;
  report.seconds = clock.seconds();
  return report;
}

}  // namespace octometric::hexmesh
