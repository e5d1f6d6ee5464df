#include "hexmesh/frozen_springs.hpp"

#include <algorithm>
#include <cstddef>
#include <optional>

#include "hexmesh/lattice_multigrid.hpp"

namespace octometric::hexmesh {
namespace {

// Rows per chunk of a dot product: the partial sums are per chunk, whatever the threads.
constexpr std::ptrdiff_t kChunk = 4096;

// The per-vertex constants of the systems: the diagonal D_i = Σ_j k_ij, a mask of the
// axes solved for (free and D_i, h_i > 0), and 1 / (D_i h_i) for the residual test.
struct Rows {
  std::vector<double> diagonal;
  std::vector<Vec3> mask;  ///< 1 on the solved axes, 0 on the held ones
  std::vector<double> test_scale;
};

Rows rows_of(const Adjacency& adj, const std::vector<double>& stiffness,
             const std::vector<std::uint8_t>& free_axes, const std::vector<double>& mean_length) {
  const std::ptrdiff_t n = std::ptrdiff_t(free_axes.size());
  Rows rows{std::vector<double>(size_t(n)), std::vector<Vec3>(size_t(n)),
            std::vector<double>(size_t(n))};
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    double d = 0;
    for (size_t slot = adj.start[size_t(i)]; slot < adj.start[size_t(i) + 1]; ++slot)
      d += stiffness[size_t(adj.edge[slot])];
    const double h = mean_length[size_t(i)];
    const bool solved = d > 0 && h > 0;
    Vec3 m;
    for (int a = 0; a < 3; ++a) m[a] = solved && (free_axes[size_t(i)] & (1u << a)) ? 1.0 : 0.0;
    rows.diagonal[size_t(i)] = solved ? d : 1.0;
    rows.mask[size_t(i)] = m;
    rows.test_scale[size_t(i)] = solved ? 1.0 / (d * h) : 0.0;
  }
  return rows;
}

// Σ_j k_ij (v_j − v_i) on vertex i's solved axes: minus the Laplacian applied to v.
Vec3 minus_laplacian(const Adjacency& adj, const std::vector<double>& stiffness, const Rows& rows,
                     const std::vector<Vec3>& v, std::ptrdiff_t i) {
  Vec3 s = Vec3::Zero();
  const Vec3& vi = v[size_t(i)];
  for (size_t slot = adj.start[size_t(i)]; slot < adj.start[size_t(i) + 1]; ++slot)
    s += stiffness[size_t(adj.edge[slot])] * (v[size_t(adj.neighbour[slot])] - vi);
  return s.cwiseProduct(rows.mask[size_t(i)]);
}

// Per-axis Σ_i a_i ∘ b_i over fixed chunks, the chunks' sums added in order.
Vec3 chunked_dot(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  const std::ptrdiff_t n = std::ptrdiff_t(a.size());
  const std::ptrdiff_t chunks = (n + kChunk - 1) / kChunk;
  std::vector<Vec3> partial(size_t(chunks), Vec3::Zero());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t c = 0; c < chunks; ++c) {
    Vec3 s = Vec3::Zero();
    for (std::ptrdiff_t i = c * kChunk; i < std::min(n, (c + 1) * kChunk); ++i)
      s += a[size_t(i)].cwiseProduct(b[size_t(i)]);
    partial[size_t(c)] = s;
  }
  Vec3 sum = Vec3::Zero();
  for (const Vec3& s : partial) sum += s;
  return sum;
}

// Per axis num / den, 0 where den is 0 (an axis with nothing left to solve).
Vec3 safe_ratio(const Vec3& num, const Vec3& den) {
  Vec3 r;
  for (int a = 0; a < 3; ++a) r[a] = den[a] != 0 ? num[a] / den[a] : 0.0;
  return r;
}

// The CG vectors: residual r, preconditioned z = r / D, direction p, q = A p.
struct Krylov {
  std::vector<Vec3> r, z, p, q;
};

// y += α p, r −= α q; returns max_i |r_i| / (D_i h_i).
double update_iterate(const Rows& rows, const Vec3& alpha, Krylov& k, std::vector<Vec3>& y) {
  const std::ptrdiff_t n = std::ptrdiff_t(y.size());
  double worst = 0;
#pragma omp parallel for schedule(static) reduction(max : worst)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    y[size_t(i)] += alpha.cwiseProduct(k.p[size_t(i)]);
    k.r[size_t(i)] -= alpha.cwiseProduct(k.q[size_t(i)]);
    worst = std::max(worst, k.r[size_t(i)].norm() * rows.test_scale[size_t(i)]);
  }
  return worst;
}

// z = B r: the lattice's V-cycle, or r / D.
void precondition(const Rows& rows, const LatticeMultigrid* multigrid, Krylov& k) {
  if (multigrid) return multigrid->apply(k.r, k.z);
  const std::ptrdiff_t n = std::ptrdiff_t(k.r.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) k.z[size_t(i)] = k.r[size_t(i)] / rows.diagonal[size_t(i)];
}

}  // namespace

FrozenSolveReport solve_frozen_springs(const Adjacency& adj, const std::vector<double>& stiffness,
                                       const std::vector<std::uint8_t>& free_axes,
                                       const std::vector<double>& mean_length, double tolerance,
                                       int max_iterations, std::vector<Vec3>& y,
                                       const Cells* lattice) {
  const Rows rows = rows_of(adj, stiffness, free_axes, mean_length);
  std::optional<LatticeMultigrid> multigrid;
  if (lattice) multigrid.emplace(*lattice, adj, stiffness, rows.mask, rows.diagonal);
  const LatticeMultigrid* mg = multigrid ? &*multigrid : nullptr;
  const std::ptrdiff_t n = std::ptrdiff_t(y.size());
  Krylov k{std::vector<Vec3>(size_t(n)), std::vector<Vec3>(size_t(n)), std::vector<Vec3>(size_t(n)),
           std::vector<Vec3>(size_t(n))};
  FrozenSolveReport report;
  double worst = 0;
#pragma omp parallel for schedule(static) reduction(max : worst)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    k.r[size_t(i)] = minus_laplacian(adj, stiffness, rows, y, i);
    worst = std::max(worst, k.r[size_t(i)].norm() * rows.test_scale[size_t(i)]);
  }
  precondition(rows, mg, k);
  k.p = k.z;
  Vec3 rz = chunked_dot(k.r, k.z);
  while (worst > tolerance && report.iterations < max_iterations) {
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < n; ++i)
      k.q[size_t(i)] = -minus_laplacian(adj, stiffness, rows, k.p, i);
    const Vec3 alpha = safe_ratio(rz, chunked_dot(k.p, k.q));
    worst = update_iterate(rows, alpha, k, y);
    precondition(rows, mg, k);
    const Vec3 rz_next = chunked_dot(k.r, k.z);
    const Vec3 beta = safe_ratio(rz_next, rz);
    rz = rz_next;
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < n; ++i)
      k.p[size_t(i)] = k.z[size_t(i)] + beta.cwiseProduct(k.p[size_t(i)]);
    ++report.iterations;
  }
  report.converged = worst <= tolerance;
  report.residual = worst;
  return report;
}

}  // namespace octometric::hexmesh
