#include "hexmesh/lattice_multigrid.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "core/assert.hpp"

namespace octometric::hexmesh {
namespace {

using Level = LatticeMultigrid::Level;

// The coarsest lattice's size, and the Jacobi sweeps' damping.
constexpr std::int64_t kCoarsestVertices = 256;
constexpr double kJacobiDamping = 0.6;
// Passes over fewer vertices run on one thread (the coarse levels: a parallel region
// costs more than the pass).
constexpr std::int64_t kParallelVertices = 32768;

std::int64_t vertex_count(const std::array<Index, 3>& n) {
  return std::int64_t(n[0]) * n[1] * n[2];
}

// Id of lattice vertex (i, j, k).
std::int64_t id(const std::array<Index, 3>& n, std::int64_t i, std::int64_t j, std::int64_t k) {
  return i + n[0] * (j + std::int64_t(n[1]) * k);
}

// The fine lattice from the adjacency: the weight k_ij m_i m_j per system of each edge
// along an axis (found by the id step 1, nx, nx·ny of its upper neighbour), the diagonals.
Level fine_level(const Cells& cells, const Adjacency& adj, const std::vector<double>& stiffness,
                 const std::vector<Vec3>& mask, const std::vector<double>& diagonal) {
  Level l;
  l.n = {cells[0] + 1, cells[1] + 1, cells[2] + 1};
  const std::int64_t nv = vertex_count(l.n);
  OM_ASSERT(size_t(nv) == mask.size(), "lattice multigrid: the adjacency is not the lattice's");
  const std::int64_t step[3] = {1, l.n[0], std::int64_t(l.n[0]) * l.n[1]};
  for (auto& w : l.weight) w.assign(size_t(nv), Vec3::Zero());
  l.mask = mask;
  l.diagonal.resize(size_t(nv));
#pragma omp parallel for schedule(static) if (nv > kParallelVertices)
  for (std::int64_t i = 0; i < nv; ++i) {
    const Vec3& mi = mask[size_t(i)];
    l.diagonal[size_t(i)] = (mi * diagonal[size_t(i)]).array() + (1 - mi.array());
    for (size_t slot = adj.start[size_t(i)]; slot < adj.start[size_t(i) + 1]; ++slot) {
      const std::int64_t j = adj.neighbour[slot];
      for (int b = 0; b < 3; ++b)
        if (j - i == step[b])
          l.weight[size_t(b)][size_t(i)] =
              stiffness[size_t(adj.edge[slot])] * mi.cwiseProduct(mask[size_t(j)]);
    }
  }
  return l;
}

// The aggregate of a fine index along an axis with n fine vertices, and the coarse count.
Index coarse_count(Index n) {
  return n > 2 ? (n + 1) / 2 : n;
}
Index aggregate(Index i, Index n) {
  return n > 2 ? i / 2 : i;
}
// The fine indices of aggregate I along an axis with n fine vertices.
struct Range {
  Index lo, hi;
};
Range members(Index I, Index n) {
  return n > 2 ? Range{2 * I, std::min(2 * I + 1, n - 1)} : Range{I, I};
}

// The Galerkin product PᵀAP for 2 × 2 × 2 aggregates: each coarse diagonal the members'
// diagonals less twice their internal edges, each coarse edge the sum of the fine edges
// between its two aggregates, a system solved on an aggregate with any member solved.
Level coarse_level(const Level& f) {
  Level c;
  for (int a = 0; a < 3; ++a) c.n[size_t(a)] = coarse_count(f.n[size_t(a)]);
  const std::int64_t nc = vertex_count(c.n);
  for (auto& w : c.weight) w.assign(size_t(nc), Vec3::Zero());
  c.diagonal.assign(size_t(nc), Vec3::Zero());
  c.mask.assign(size_t(nc), Vec3::Zero());
#pragma omp parallel for schedule(static) if (vertex_count(c.n) * 8 > kParallelVertices)
  for (std::int64_t K = 0; K < c.n[2]; ++K)
    for (Index J = 0; J < c.n[1]; ++J)
      for (Index I = 0; I < c.n[0]; ++I) {
        const std::int64_t C = id(c.n, I, J, K);
        Vec3 d = Vec3::Zero(), m = Vec3::Zero();
        std::array<Vec3, 3> out{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
        const Index C3[3] = {I, J, Index(K)};
        const Range rk = members(Index(K), f.n[2]), rj = members(J, f.n[1]),
                    ri = members(I, f.n[0]);
        for (Index k = rk.lo; k <= rk.hi; ++k)
          for (Index j = rj.lo; j <= rj.hi; ++j)
            for (Index i = ri.lo; i <= ri.hi; ++i) {
              const std::int64_t v = id(f.n, i, j, k);
              const Vec3& mv = f.mask[size_t(v)];
              d += mv.cwiseProduct(f.diagonal[size_t(v)]);
              m = m.cwiseMax(mv);
              const Index v3[3] = {i, j, k};
              for (int b = 0; b < 3; ++b) {
                if (v3[b] + 1 >= f.n[size_t(b)]) continue;
                const Vec3& w = f.weight[size_t(b)][size_t(v)];
                if (aggregate(v3[b] + 1, f.n[size_t(b)]) == C3[b])
                  d -= 2 * w;  // an edge inside the aggregate
                else
                  out[size_t(b)] += w;
              }
            }
        c.diagonal[size_t(C)] = (m.cwiseProduct(d)).array() + (1 - m.array());
        c.mask[size_t(C)] = m;
        for (int b = 0; b < 3; ++b) c.weight[size_t(b)][size_t(C)] = out[size_t(b)];
      }
  return c;
}

// r − A x on a level: A x = D x − Σ_b (w_b(v) x_{v+e_b} + w_b(v − e_b) x_{v−e_b}).
void residual(const Level& l, const std::vector<Vec3>& r, const std::vector<Vec3>& x,
              std::vector<Vec3>& out) {
  const std::int64_t step[3] = {1, l.n[0], std::int64_t(l.n[0]) * l.n[1]};
#pragma omp parallel for schedule(static) if (vertex_count(l.n) > kParallelVertices)
  for (std::int64_t k = 0; k < l.n[2]; ++k)
    for (Index j = 0; j < l.n[1]; ++j)
      for (Index i = 0; i < l.n[0]; ++i) {
        const std::int64_t v = id(l.n, i, j, k);
        const Index v3[3] = {i, j, Index(k)};
        Vec3 ax = l.diagonal[size_t(v)].cwiseProduct(x[size_t(v)]);
        for (int b = 0; b < 3; ++b) {
          if (v3[b] + 1 < l.n[size_t(b)])
            ax -= l.weight[size_t(b)][size_t(v)].cwiseProduct(x[size_t(v + step[b])]);
          if (v3[b] > 0)
            ax -= l.weight[size_t(b)][size_t(v - step[b])].cwiseProduct(x[size_t(v - step[b])]);
        }
        out[size_t(v)] = (r[size_t(v)] - ax).cwiseProduct(l.mask[size_t(v)]);
      }
}

// x += ω res / D.
void jacobi_sweep(const Level& l, const std::vector<Vec3>& res, std::vector<Vec3>& x) {
  const std::ptrdiff_t n = std::ptrdiff_t(x.size());
#pragma omp parallel for schedule(static) if (n > kParallelVertices)
  for (std::ptrdiff_t v = 0; v < n; ++v)
    x[size_t(v)] += kJacobiDamping * res[size_t(v)].cwiseQuotient(l.diagonal[size_t(v)]);
}

// Pᵀ res: each aggregate's members summed in lattice order.
void restrict_to(const Level& f, const Level& c, const std::vector<Vec3>& res,
                 std::vector<Vec3>& rc) {
#pragma omp parallel for schedule(static) if (vertex_count(c.n) * 8 > kParallelVertices)
  for (std::int64_t K = 0; K < c.n[2]; ++K)
    for (Index J = 0; J < c.n[1]; ++J)
      for (Index I = 0; I < c.n[0]; ++I) {
        Vec3 s = Vec3::Zero();
        const Range rk = members(Index(K), f.n[2]), rj = members(J, f.n[1]),
                    ri = members(I, f.n[0]);
        for (Index k = rk.lo; k <= rk.hi; ++k)
          for (Index j = rj.lo; j <= rj.hi; ++j)
            for (Index i = ri.lo; i <= ri.hi; ++i) s += res[size_t(id(f.n, i, j, k))];
        rc[size_t(id(c.n, I, J, K))] = s.cwiseProduct(c.mask[size_t(id(c.n, I, J, K))]);
      }
}

// x += P xc on the fine level's solved systems.
void prolong_add(const Level& f, const Level& c, const std::vector<Vec3>& xc,
                 std::vector<Vec3>& x) {
#pragma omp parallel for schedule(static) if (vertex_count(f.n) > kParallelVertices)
  for (std::int64_t k = 0; k < f.n[2]; ++k)
    for (Index j = 0; j < f.n[1]; ++j)
      for (Index i = 0; i < f.n[0]; ++i) {
        const std::int64_t v = id(f.n, i, j, k);
        const std::int64_t C =
            id(c.n, aggregate(i, f.n[0]), aggregate(j, f.n[1]), aggregate(Index(k), f.n[2]));
        x[size_t(v)] += xc[size_t(C)].cwiseProduct(f.mask[size_t(v)]);
      }
}

}  // namespace

LatticeMultigrid::LatticeMultigrid(const Cells& cells, const Adjacency& adj,
                                   const std::vector<double>& stiffness,
                                   const std::vector<Vec3>& mask,
                                   const std::vector<double>& diagonal) {
  levels_.push_back(fine_level(cells, adj, stiffness, mask, diagonal));
  while (vertex_count(levels_.back().n) > kCoarsestVertices &&
         (levels_.back().n[0] > 2 || levels_.back().n[1] > 2 || levels_.back().n[2] > 2))
    levels_.push_back(coarse_level(levels_.back()));
  work_.resize(levels_.size());
  for (size_t l = 0; l < levels_.size(); ++l) {
    const size_t n = size_t(vertex_count(levels_[l].n));
    work_[l].residual.resize(n);
    if (l > 0) work_[l].rhs.resize(n), work_[l].solution.resize(n);
  }
  const Level& c = levels_.back();
  const std::int64_t n = vertex_count(c.n);
  const std::int64_t step[3] = {1, c.n[0], std::int64_t(c.n[0]) * c.n[1]};
  for (int a = 0; a < 3; ++a) {
    std::vector<Index> row(size_t(n), -1);
    auto& rows = coarsest_rows_[size_t(a)];
    for (std::int64_t v = 0; v < n; ++v)
      if (c.mask[size_t(v)][a] > 0) {
        row[size_t(v)] = Index(rows.size());
        rows.push_back(Index(v));
      }
    Eigen::MatrixXd A =
        Eigen::MatrixXd::Zero(std::ptrdiff_t(rows.size()), std::ptrdiff_t(rows.size()));
    for (const Index v : rows) {
      A(row[size_t(v)], row[size_t(v)]) = c.diagonal[size_t(v)][a];
      for (int b = 0; b < 3; ++b) {
        const std::int64_t u = v + step[b];
        const Index coordinate = Index((v / step[b]) % c.n[size_t(b)]);
        if (coordinate + 1 >= c.n[size_t(b)] || row[size_t(u)] < 0) continue;
        const double w = c.weight[size_t(b)][size_t(v)][a];
        A(row[size_t(v)], row[size_t(u)]) = A(row[size_t(u)], row[size_t(v)]) = -w;
      }
    }
    coarsest_factor_[size_t(a)].compute(A);
  }
}

void LatticeMultigrid::coarsest_solve(const std::vector<Vec3>& r, std::vector<Vec3>& x) const {
  std::fill(x.begin(), x.end(), Vec3::Zero());
  for (int a = 0; a < 3; ++a) {
    const auto& rows = coarsest_rows_[size_t(a)];
    if (rows.empty()) continue;
    Eigen::VectorXd b(std::ptrdiff_t(rows.size()));
    for (size_t i = 0; i < rows.size(); ++i) b[std::ptrdiff_t(i)] = r[size_t(rows[i])][a];
    const Eigen::VectorXd y = coarsest_factor_[size_t(a)].solve(b);
    for (size_t i = 0; i < rows.size(); ++i) x[size_t(rows[i])][a] = y[std::ptrdiff_t(i)];
  }
}

void LatticeMultigrid::cycle(size_t level, const std::vector<Vec3>& r, std::vector<Vec3>& x) const {
  if (level + 1 == levels_.size()) return coarsest_solve(r, x);
  const Level& f = levels_[level];
  const Level& c = levels_[level + 1];
  std::vector<Vec3>& res = work_[level].residual;
  std::vector<Vec3>& rc = work_[level + 1].rhs;
  std::vector<Vec3>& xc = work_[level + 1].solution;
  std::fill(x.begin(), x.end(), Vec3::Zero());
  jacobi_sweep(f, r, x);  // from x = 0 the residual is r
  residual(f, r, x, res);
  restrict_to(f, c, res, rc);
  cycle(level + 1, rc, xc);
  prolong_add(f, c, xc, x);
  residual(f, r, x, res);
  jacobi_sweep(f, res, x);
}

void LatticeMultigrid::apply(const std::vector<Vec3>& r, std::vector<Vec3>& z) const {
  z.resize(r.size());
  cycle(0, r, z);
}

}  // namespace octometric::hexmesh
