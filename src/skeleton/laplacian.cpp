#include "skeleton/laplacian.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>

#include "core/error.hpp"

namespace octometric::skeleton {
namespace {

// Fixed-size blocks summed in block order: the same bits for any thread count.
constexpr std::ptrdiff_t kBlock = 4096;
// Below this many rows the loops run on one thread: an iteration is then a few
// milliseconds, and on a loaded machine every barrier can cost a scheduler time slice.
constexpr std::ptrdiff_t kParallelRows = std::ptrdiff_t(1) << 19;

template <typename F>
double block_sum(std::ptrdiff_t n, F&& term) {
  const std::ptrdiff_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<double> partial(size_t(blocks), 0.0);
#pragma omp parallel for schedule(static) if (n >= kParallelRows)
  for (std::ptrdiff_t b = 0; b < blocks; ++b) {
    double s = 0;
    for (std::ptrdiff_t i = b * kBlock; i < std::min(n, (b + 1) * kBlock); ++i) s += term(i);
    partial[size_t(b)] = s;
  }
  double s = 0;
  for (const double p : partial) s += p;
  return s;
}

// r = b − A u, row by row in parallel.
void residual_of(const Laplacian& a, const Eigen::VectorXd& b, const Eigen::VectorXd& u,
                 Eigen::VectorXd& r) {
  const std::ptrdiff_t rows = a.rows;
#pragma omp parallel for schedule(static) if (rows >= kParallelRows)
  for (std::ptrdiff_t i = 0; i < rows; ++i) {
    double sum = b[i] - a.diagonal[size_t(i)] * u[i];
    for (auto e = a.offsets[size_t(i)]; e < a.offsets[size_t(i) + 1]; ++e)
      sum += a.weight[size_t(e)] * u[a.column[size_t(e)]];
    r[i] = sum;
  }
}

void measure(const Laplacian& a, const Eigen::VectorXd& b, const Eigen::VectorXd& r,
             const Eigen::VectorXd& scale, SolveReport& report) {
  double worst = 0;
  for (Index i = 0; i < a.rows; ++i)
    worst = std::max(worst, std::abs(r[i]) / a.diagonal[size_t(i)] / scale[i]);
  report.residual = worst;
  const double r2 = block_sum(a.rows, [&](std::ptrdiff_t i) { return r[i] * r[i]; });
  const double b2 = block_sum(a.rows, [&](std::ptrdiff_t i) { return b[i] * b[i]; });
  report.l2_residual = b2 > 0 ? std::sqrt(r2 / b2) : std::sqrt(r2);
}

}  // namespace

Laplacian assemble_laplacian(const octree::Octree& octree, const CellGraph& graph,
                             const std::vector<char>& fixed) {
  const auto& tree = octree.tree;
  Laplacian a;
  a.unknown.assign(size_t(graph.size()), -1);
  for (Index n = 0; n < graph.size(); ++n)
    if (!fixed[size_t(n)]) {
      a.unknown[size_t(n)] = a.rows++;
      a.node.push_back(n);
    }
  a.offsets.assign(1, 0);
  a.fixed_offsets.assign(1, 0);
  a.diagonal.assign(size_t(a.rows), 0.0);
  for (Index r = 0; r < a.rows; ++r) {
    const Index n = a.node[size_t(r)];
    const auto& o = tree.leaf(graph.leaf[size_t(n)]);
    const Vec3 c = octree.frame.cell_centre(o);
    for (const Index m : graph.of(n)) {
      const auto& om = tree.leaf(graph.leaf[size_t(m)]);
      if (!shares_face(o, om)) continue;
      const double w = 1.0 / (octree.frame.cell_centre(om) - c).norm();
      a.diagonal[size_t(r)] += w;
      if (const Index rm = a.unknown[size_t(m)]; rm >= 0) {
        a.column.push_back(rm);
        a.weight.push_back(w);
      } else {
        a.fixed_node.push_back(m);
        a.fixed_weight.push_back(w);
      }
    }
    a.offsets.push_back(std::int64_t(a.column.size()));
    a.fixed_offsets.push_back(std::int64_t(a.fixed_node.size()));
  }
  return a;
}

Eigen::VectorXd laplacian_rhs(const Laplacian& a, const std::vector<double>& value) {
  Eigen::VectorXd b(a.rows);
  const std::ptrdiff_t rows = a.rows;
#pragma omp parallel for schedule(static) if (rows >= kParallelRows)
  for (std::ptrdiff_t r = 0; r < rows; ++r) {
    double sum = 0;
    for (auto e = a.fixed_offsets[size_t(r)]; e < a.fixed_offsets[size_t(r) + 1]; ++e)
      sum += a.fixed_weight[size_t(e)] * value[size_t(a.fixed_node[size_t(e)])];
    b[r] = sum;
  }
  return b;
}

Eigen::VectorXd laplacian_start(const Laplacian& a, const std::vector<double>& value,
                                double fallback) {
  Eigen::VectorXd u(a.rows);
  std::vector<char> reached(size_t(a.rows), 0);
  std::vector<Index> layer, next;
  for (Index r = 0; r < a.rows; ++r) {
    double sum = 0, weight = 0;
    for (auto e = a.fixed_offsets[size_t(r)]; e < a.fixed_offsets[size_t(r) + 1]; ++e) {
      sum += a.fixed_weight[size_t(e)] * value[size_t(a.fixed_node[size_t(e)])];
      weight += a.fixed_weight[size_t(e)];
    }
    if (weight > 0) {
      u[r] = sum / weight;
      reached[size_t(r)] = 1;
      layer.push_back(r);
    }
  }
  while (!layer.empty()) {
    next.clear();
    for (const Index r : layer)
      for (auto e = a.offsets[size_t(r)]; e < a.offsets[size_t(r) + 1]; ++e) {
        const Index c = a.column[size_t(e)];
        if (!reached[size_t(c)]) {
          reached[size_t(c)] = 2;  // in this layer; its value below
          next.push_back(c);
        }
      }
    std::sort(next.begin(), next.end());
    for (const Index c : next) {
      double sum = 0, weight = 0;
      for (auto e = a.offsets[size_t(c)]; e < a.offsets[size_t(c) + 1]; ++e)
        if (reached[size_t(a.column[size_t(e)])] == 1) {
          sum += a.weight[size_t(e)] * u[a.column[size_t(e)]];
          weight += a.weight[size_t(e)];
        }
      u[c] = sum / weight;
    }
    for (const Index c : next) reached[size_t(c)] = 1;
    layer.swap(next);
  }
  for (Index r = 0; r < a.rows; ++r)
    if (!reached[size_t(r)]) u[r] = fallback;
  return u;
}

struct LaplacianSolver::Factor {
  Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::NaturalOrdering<int>> ic;
};

LaplacianSolver::LaplacianSolver(const Laplacian& a)
    : laplacian_(a), factor_(std::make_unique<Factor>()) {
  using Matrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  if (a.rows == 0) return;
  // The lower triangle column by column: A is symmetric, so row r's entries right of
  // the diagonal are column r's entries below it.
  Matrix lower(a.rows, a.rows);
  std::vector<int> count(size_t(a.rows), 1);
  for (Index r = 0; r < a.rows; ++r)
    for (auto e = a.offsets[size_t(r)]; e < a.offsets[size_t(r) + 1]; ++e)
      if (a.column[size_t(e)] > r) ++count[size_t(r)];
  lower.reserve(count);
  for (Index r = 0; r < a.rows; ++r) {
    lower.insert(r, r) = a.diagonal[size_t(r)];
    for (auto e = a.offsets[size_t(r)]; e < a.offsets[size_t(r) + 1]; ++e)
      if (a.column[size_t(e)] > r) lower.insert(a.column[size_t(e)], r) = -a.weight[size_t(e)];
  }
  lower.makeCompressed();
  factor_->ic.compute(lower);
  if (factor_->ic.info() != Eigen::Success)
    throw NumericalFailure("Laplacian: the incomplete Cholesky factorisation failed");
}

LaplacianSolver::~LaplacianSolver() = default;

void LaplacianSolver::solve(const Eigen::VectorXd& b, Eigen::VectorXd& u,
                            const Eigen::VectorXd& scale, double tolerance,
                            SolveReport& report) const {
  const Laplacian& a = laplacian_;
  report = {};
  const std::ptrdiff_t n = a.rows;
  if (n == 0) {
    report.converged = true;
    return;
  }
  Eigen::VectorXd r(n), z(n), p(n), q(n);
  residual_of(a, b, u, r);
  measure(a, b, r, scale, report);
  const int max_iterations = int(std::max<Index>(1000, std::min<Index>(a.rows, 100000)));
  z = factor_->ic.solve(r);
  p = z;
  double rz = block_sum(n, [&](std::ptrdiff_t i) { return r[i] * z[i]; });
  while (report.residual > tolerance && report.iterations < max_iterations) {
#pragma omp parallel for schedule(static) if (n >= kParallelRows)
    for (std::ptrdiff_t i = 0; i < n; ++i) {  // q = A p
      double sum = a.diagonal[size_t(i)] * p[i];
      for (auto e = a.offsets[size_t(i)]; e < a.offsets[size_t(i) + 1]; ++e)
        sum -= a.weight[size_t(e)] * p[a.column[size_t(e)]];
      q[i] = sum;
    }
    const double pq = block_sum(n, [&](std::ptrdiff_t i) { return p[i] * q[i]; });
    if (!(pq > 0)) break;  // p = 0: converged to rounding
    const double alpha = rz / pq;
#pragma omp parallel for schedule(static) if (n >= kParallelRows)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      u[i] += alpha * p[i];
      r[i] -= alpha * q[i];
    }
    ++report.iterations;
    measure(a, b, r, scale, report);
    if (report.residual <= tolerance) break;
    z = factor_->ic.solve(r);
    const double rz_next = block_sum(n, [&](std::ptrdiff_t i) { return r[i] * z[i]; });
    const double beta = rz_next / rz;
    rz = rz_next;
#pragma omp parallel for schedule(static) if (n >= kParallelRows)
    for (std::ptrdiff_t i = 0; i < n; ++i) p[i] = z[i] + beta * p[i];
  }
  // The recurrence's r drifts from b − Au by rounding: report the true residual.
  residual_of(a, b, u, r);
  measure(a, b, r, scale, report);
  report.converged = report.residual <= tolerance;
  if (!report.converged)
    throw NumericalFailure("Laplacian: conjugate gradients reached a residual of " +
                           std::to_string(report.residual) + " (tolerance " +
                           std::to_string(tolerance) + ") after " +
                           std::to_string(report.iterations) + " iterations");
}

void iterate_laplacian(const Laplacian& a, const Eigen::VectorXd& b, Eigen::VectorXd& u,
                       const Eigen::VectorXd& scale, double tolerance, int max_sweeps,
                       SolveReport& report) {
  report = {};
  Eigen::VectorXd r(a.rows);
  const std::ptrdiff_t rows = a.rows;
  for (;;) {
    residual_of(a, b, u, r);
    measure(a, b, r, scale, report);
    if (report.residual <= tolerance || report.iterations >= max_sweeps) break;
      // Eq. 2: u_i += Σ_j (u_j − u_i) / l_ij / Σ_j 1 / l_ij, i.e. u += D⁻¹ (b − A u).
#pragma omp parallel for schedule(static) if (rows >= kParallelRows)
    for (std::ptrdiff_t i = 0; i < rows; ++i) u[i] += r[i] / a.diagonal[size_t(i)];
    ++report.iterations;
  }
  report.converged = report.residual <= tolerance;
}

}  // namespace octometric::skeleton
