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

// Σ v_i² in fixed blocks summed in block order: the same bits for any thread count.
double squared_norm(const std::vector<double>& v) {
  constexpr std::ptrdiff_t kBlock = 4096;
  const std::ptrdiff_t n = std::ptrdiff_t(v.size()), blocks = (n + kBlock - 1) / kBlock;
  std::vector<double> partial(size_t(blocks), 0.0);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t b = 0; b < blocks; ++b) {
    double s = 0;
    for (std::ptrdiff_t i = b * kBlock; i < std::min(n, (b + 1) * kBlock); ++i)
      s += v[size_t(i)] * v[size_t(i)];
    partial[size_t(b)] = s;
  }
  double s = 0;
  for (const double p : partial) s += p;
  return s;
}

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

std::vector<double> solve_thickness(const CellGraph& graph, const ThicknessSystem& s,
                                    double tolerance, SolveReport& report) {
  using Matrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;
  report = {};
  if (s.rows == 0) {
    report.converged = true;
    return scatter(graph, s, nullptr);
  }
  // The rows with the diagonal inserted in column order (columns ascend with node ids).
  Matrix a(s.rows, s.rows);
  a.resizeNonZeros(Eigen::Index(s.column.size()) + s.rows);
  int* outer = a.outerIndexPtr();
  int* inner = a.innerIndexPtr();
  double* value = a.valuePtr();
  int k = 0;
  for (Index r = 0; r < s.rows; ++r) {
    outer[r] = k;
    bool diagonal_done = false;
    for (auto e = s.offsets[size_t(r)]; e < s.offsets[size_t(r) + 1]; ++e) {
      if (!diagonal_done && s.column[size_t(e)] > r) {
        inner[k] = r;
        value[k++] = s.diagonal[size_t(r)];
        diagonal_done = true;
      }
      inner[k] = s.column[size_t(e)];
      value[k++] = -s.weight[size_t(e)];
    }
    if (!diagonal_done) {
      inner[k] = r;
      value[k++] = s.diagonal[size_t(r)];
    }
  }
  outer[s.rows] = k;

  const Eigen::Map<const Eigen::VectorXd> b(s.rhs.data(), s.rows);
  const Eigen::Map<const Eigen::VectorXd> x0(s.start.data(), s.rows);
  Eigen::ConjugateGradient<
      Matrix, Eigen::Lower | Eigen::Upper,
      Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::NaturalOrdering<int>>>
      cg;
  cg.setTolerance(tolerance);
  cg.setMaxIterations(std::max<Index>(1000, std::min<Index>(s.rows, 100000)));
  cg.compute(a);
  if (cg.info() != Eigen::Success)
    throw NumericalFailure("thickness: the incomplete Cholesky factorisation failed");
  const Eigen::VectorXd x = cg.solveWithGuess(b, x0);
  report.iterations = int(cg.iterations());
  report.residual = cg.error();
  report.converged = cg.info() == Eigen::Success;
  if (!report.converged)
    throw NumericalFailure("thickness: conjugate gradients stopped at relative residual " +
                           std::to_string(cg.error()) + " after " +
                           std::to_string(cg.iterations()) + " iterations");
  return scatter(graph, s, x.data());
}

std::vector<double> iterate_thickness(const CellGraph& graph, const ThicknessSystem& s,
                                      double tolerance, int max_sweeps, SolveReport& report) {
  report = {};
  std::vector<double> x = s.start, next(x.size()), residual(x.size());
  const double b_norm = std::sqrt(squared_norm(s.rhs));
  const std::ptrdiff_t rows = s.rows;
  for (; report.iterations < max_sweeps;) {
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t r = 0; r < rows; ++r) {
      double sum = s.rhs[size_t(r)];
      for (auto e = s.offsets[size_t(r)]; e < s.offsets[size_t(r) + 1]; ++e)
        sum += s.weight[size_t(e)] * x[size_t(s.column[size_t(e)])];
      residual[size_t(r)] = sum - s.diagonal[size_t(r)] * x[size_t(r)];
      next[size_t(r)] = sum / s.diagonal[size_t(r)];
    }
    // The residual of x, the iterate this sweep started from.
    report.residual = b_norm > 0 ? std::sqrt(squared_norm(residual)) / b_norm : 0.0;
    if (report.residual <= tolerance) break;
    x.swap(next);
    ++report.iterations;
  }
  report.converged = report.residual <= tolerance;
  return scatter(graph, s, x.data());
}

}  // namespace octometric::skeleton
