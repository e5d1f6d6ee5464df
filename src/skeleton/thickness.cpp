#include "skeleton/thickness.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "core/disjoint_sets.hpp"
#include "core/error.hpp"

namespace octometric::skeleton {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<double> scatter(const CellGraph& graph, const ThicknessSystem& system,
                            const double* x) {
  std::vector<double> tau(size_t(graph.size()));
  for (Index n = 0; n < graph.size(); ++n) {
    const Index r = system.unknown[size_t(n)];
    tau[size_t(n)] = r < 0 ? system.fixed[size_t(n)] : x[r];
  }
  return tau;
}

}  // namespace

ThicknessSystem assemble_thickness(const octree::Octree& octree, const CellGraph& graph,
                                   const std::vector<double>& dirichlet,
                                   const std::vector<double>& maximal_value,
                                   const std::vector<double>& delta_world) {
  const Index n = graph.size();
  const auto& tree = octree.tree;
  auto is_face = [&](Index a, Index b) {
    return shares_face(tree.leaf(graph.leaf[size_t(a)]), tree.leaf(graph.leaf[size_t(b)]));
  };

  // Face-connected components.
  ThicknessSystem s;
  std::vector<Index> parent = singleton_sets(n);
  for (Index a = 0; a < n; ++a)
    for (const Index b : graph.of(a))
      if (b > a && is_face(a, b)) unite_sets(parent, a, b);
  std::vector<char> has_kept(size_t(n), 0), has_maximal(size_t(n), 0);
  std::vector<double> max_delta(size_t(n), 0.0);
  for (Index a = 0; a < n; ++a) {
    const Index root = find_root(parent, a);
    if (root == a) ++s.components;
    if (!std::isnan(dirichlet[size_t(a)])) has_kept[size_t(root)] = 1;
    if (!std::isnan(maximal_value[size_t(a)])) has_maximal[size_t(root)] = 1;
    max_delta[size_t(root)] = std::max(max_delta[size_t(root)], delta_world[size_t(a)]);
  }
  for (Index a = 0; a < n; ++a)
    if (find_root(parent, a) == a) {
      if (!has_kept[size_t(a)] && has_maximal[size_t(a)]) ++s.reinstated_components;
      if (!has_maximal[size_t(a)]) ++s.uniform_components;
    }

  // Fixed values, and unknown numbering in node order.
  s.fixed.assign(size_t(n), kNaN);
  s.unknown.assign(size_t(n), -1);
  for (Index a = 0; a < n; ++a) {
    const Index root = find_root(parent, a);
    if (has_kept[size_t(root)])
      s.fixed[size_t(a)] = dirichlet[size_t(a)];
    else if (has_maximal[size_t(root)])
      s.fixed[size_t(a)] = maximal_value[size_t(a)];
    else
      s.fixed[size_t(a)] = 2 * max_delta[size_t(root)];
    if (std::isnan(s.fixed[size_t(a)])) s.unknown[size_t(a)] = s.rows++;
  }

  // Rows: couplings to unknown face neighbours, fixed ones moved to the right-hand side.
  s.offsets.assign(1, 0);
  s.offsets.reserve(size_t(s.rows) + 1);
  s.diagonal.assign(size_t(s.rows), 0.0);
  s.rhs.assign(size_t(s.rows), 0.0);
  for (Index a = 0; a < n; ++a) {
    const Index r = s.unknown[size_t(a)];
    if (r < 0) continue;
    const Vec3 ca = octree.frame.cell_centre(tree.leaf(graph.leaf[size_t(a)]));
    for (const Index b : graph.of(a)) {
      if (!is_face(a, b)) continue;
      const double w =
          1.0 / (octree.frame.cell_centre(tree.leaf(graph.leaf[size_t(b)])) - ca).norm();
      s.diagonal[size_t(r)] += w;
      const Index rb = s.unknown[size_t(b)];
      if (rb < 0) {
        s.rhs[size_t(r)] += w * s.fixed[size_t(b)];
      } else {
        s.column.push_back(rb);
        s.weight.push_back(w);
      }
    }
    s.offsets.push_back(std::int64_t(s.column.size()));
  }

  // First guess: breadth-first from the fixed nodes, each row taking the weighted mean of
  // its already-reached neighbours (the fixed ones first: rhs / their weight).
  s.start.assign(size_t(s.rows), kNaN);
  std::vector<Index> layer, next;
  for (Index a = 0; a < n; ++a) {
    const Index r = s.unknown[size_t(a)];
    if (r < 0) continue;
    double fixed_weight = s.diagonal[size_t(r)];
    for (auto k = s.offsets[size_t(r)]; k < s.offsets[size_t(r) + 1]; ++k)
      fixed_weight -= s.weight[size_t(k)];
    if (fixed_weight > 1e-12 * s.diagonal[size_t(r)] && s.rhs[size_t(r)] != 0) {
      s.start[size_t(r)] = s.rhs[size_t(r)] / fixed_weight;
      layer.push_back(r);
    }
  }
  while (!layer.empty()) {
    next.clear();
    for (const Index r : layer)
      for (auto k = s.offsets[size_t(r)]; k < s.offsets[size_t(r) + 1]; ++k) {
        const Index c = s.column[size_t(k)];
        if (std::isnan(s.start[size_t(c)])) {
          s.start[size_t(c)] = -1;  // reached this layer; value below
          next.push_back(c);
        }
      }
    std::sort(next.begin(), next.end());
    for (const Index c : next) {
      double sum = 0, weight = 0;
      for (auto k = s.offsets[size_t(c)]; k < s.offsets[size_t(c) + 1]; ++k) {
        const double v = s.start[size_t(s.column[size_t(k)])];
        if (v > 0) {
          sum += s.weight[size_t(k)] * v;
          weight += s.weight[size_t(k)];
        }
      }
      s.start[size_t(c)] = weight > 0 ? sum / weight : 0.0;
    }
    layer.swap(next);
  }
  for (auto& v : s.start)
    if (std::isnan(v)) v = 0.0;
  return s;
}

namespace {

// Fixed-size blocks summed in block order: the same bits for any thread count.
constexpr std::ptrdiff_t kBlock = 4096;

template <typename F>
double block_sum(std::ptrdiff_t n, F&& term) {
  const std::ptrdiff_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<double> partial(size_t(blocks), 0.0);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t b = 0; b < blocks; ++b) {
    double s = 0;
    for (std::ptrdiff_t i = b * kBlock; i < std::min(n, (b + 1) * kBlock); ++i) s += term(i);
    partial[size_t(b)] = s;
  }
  double s = 0;
  for (const double p : partial) s += p;
  return s;
}

// r = b − A x, row by row in parallel.
void residual_of(const ThicknessSystem& s, const double* x, double* r) {
  const std::ptrdiff_t rows = s.rows;
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < rows; ++i) {
    double sum = s.rhs[size_t(i)] - s.diagonal[size_t(i)] * x[i];
    for (auto e = s.offsets[size_t(i)]; e < s.offsets[size_t(i) + 1]; ++e)
      sum += s.weight[size_t(e)] * x[s.column[size_t(e)]];
    r[i] = sum;
  }
}

// The convergence measure of SolveReport, and ‖r‖ / ‖b‖.
void measure(const ThicknessSystem& s, const double* x, const double* r, double b_norm,
             SolveReport& report) {
  double update = 0, scale = 0;
  for (Index i = 0; i < s.rows; ++i) {
    update = std::max(update, std::abs(r[i]) / s.diagonal[size_t(i)]);
    scale = std::max(scale, std::abs(x[i]));
  }
  for (const double v : s.fixed)
    if (!std::isnan(v)) scale = std::max(scale, std::abs(v));
  report.residual = scale > 0 ? update / scale : update;
  const double r2 = block_sum(s.rows, [&](std::ptrdiff_t i) { return r[i] * r[i]; });
  report.l2_residual = b_norm > 0 ? std::sqrt(r2) / b_norm : std::sqrt(r2);
}

}  // namespace

std::vector<double> solve_thickness(const CellGraph& graph, const ThicknessSystem& s,
                                    double tolerance, SolveReport& report) {
  using Matrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  report = {};
  if (s.rows == 0) {
    report.converged = true;
    return scatter(graph, s, nullptr);
  }
  // The lower triangle, column by column (the matrix is symmetric, so row r's entries
  // with column <= r are column r's entries with row >= r), for the IC factor.
  Matrix lower(s.rows, s.rows);
  {
    std::vector<int> count(size_t(s.rows), 1);
    for (Index r = 0; r < s.rows; ++r)
      for (auto e = s.offsets[size_t(r)]; e < s.offsets[size_t(r) + 1]; ++e)
        if (s.column[size_t(e)] > r) ++count[size_t(r)];
    lower.reserve(count);
    for (Index r = 0; r < s.rows; ++r) {
      lower.insert(r, r) = s.diagonal[size_t(r)];
      for (auto e = s.offsets[size_t(r)]; e < s.offsets[size_t(r) + 1]; ++e)
        if (s.column[size_t(e)] > r) lower.insert(s.column[size_t(e)], r) = -s.weight[size_t(e)];
    }
    lower.makeCompressed();
  }
  Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::NaturalOrdering<int>> ic;
  ic.compute(lower);
  if (ic.info() != Eigen::Success)
    throw NumericalFailure("thickness: the incomplete Cholesky factorisation failed");
  Matrix().swap(lower);

  const std::ptrdiff_t n = s.rows;
  const double b_norm = std::sqrt(
      block_sum(n, [&](std::ptrdiff_t i) { return s.rhs[size_t(i)] * s.rhs[size_t(i)]; }));
  Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(s.start.data(), n);
  Eigen::VectorXd r(n), z(n), p(n), q(n);
  residual_of(s, x.data(), r.data());
  measure(s, x.data(), r.data(), b_norm, report);
  const int max_iterations = int(std::max<Index>(1000, std::min<Index>(s.rows, 100000)));
  z = ic.solve(r);
  p = z;
  double rz = block_sum(n, [&](std::ptrdiff_t i) { return r[i] * z[i]; });
  while (report.residual > tolerance && report.iterations < max_iterations) {
    // q = A p
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      double sum = s.diagonal[size_t(i)] * p[i];
      for (auto e = s.offsets[size_t(i)]; e < s.offsets[size_t(i) + 1]; ++e)
        sum -= s.weight[size_t(e)] * p[s.column[size_t(e)]];
      q[i] = sum;
    }
    const double pq = block_sum(n, [&](std::ptrdiff_t i) { return p[i] * q[i]; });
    if (!(pq > 0)) break;  // p = 0: converged to rounding
    const double alpha = rz / pq;
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      x[i] += alpha * p[i];
      r[i] -= alpha * q[i];
    }
    ++report.iterations;
    measure(s, x.data(), r.data(), b_norm, report);
    if (report.residual <= tolerance) break;
    z = ic.solve(r);
    const double rz_next = block_sum(n, [&](std::ptrdiff_t i) { return r[i] * z[i]; });
    const double beta = rz_next / rz;
    rz = rz_next;
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < n; ++i) p[i] = z[i] + beta * p[i];
  }
  // The recurrence's r drifts from b − Ax by rounding: report the true residual.
  residual_of(s, x.data(), r.data());
  measure(s, x.data(), r.data(), b_norm, report);
  report.converged = report.residual <= tolerance;
  if (!report.converged)
    throw NumericalFailure("thickness: conjugate gradients reached a residual of " +
                           std::to_string(report.residual) + " (tolerance " +
                           std::to_string(tolerance) + ") after " +
                           std::to_string(report.iterations) + " iterations");
  return scatter(graph, s, x.data());
}

std::vector<double> iterate_thickness(const CellGraph& graph, const ThicknessSystem& s,
                                      double tolerance, int max_sweeps, SolveReport& report) {
  report = {};
  std::vector<double> x = s.start, residual(x.size());
  const double b_norm = std::sqrt(
      block_sum(s.rows, [&](std::ptrdiff_t i) { return s.rhs[size_t(i)] * s.rhs[size_t(i)]; }));
  const std::ptrdiff_t rows = s.rows;
  for (;;) {
    residual_of(s, x.data(), residual.data());
    measure(s, x.data(), residual.data(), b_norm, report);
    if (report.residual <= tolerance || report.iterations >= max_sweeps) break;
      // Eq. 2: τ_i += Σ_j (τ_j − τ_i) / l_ij / Σ_j 1 / l_ij, i.e. x += D⁻¹ (b − A x).
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < rows; ++i)
      x[size_t(i)] += residual[size_t(i)] / s.diagonal[size_t(i)];
    ++report.iterations;
  }
  report.converged = report.residual <= tolerance;
  return scatter(graph, s, x.data());
}

}  // namespace octometric::skeleton
