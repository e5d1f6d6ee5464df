#include "skeleton/thickness.hpp"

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
    const Index r = system.laplacian.unknown[size_t(n)];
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
  // Face-connected components.
  ThicknessSystem s;
  std::vector<Index> parent = singleton_sets(n);
  for (Index a = 0; a < n; ++a)
    for (const Index b : graph.of(a))
      if (b > a && shares_face(tree.leaf(graph.leaf[size_t(a)]), tree.leaf(graph.leaf[size_t(b)])))
        unite_sets(parent, a, b);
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

  // Fixed values.
  s.fixed.assign(size_t(n), kNaN);
  std::vector<char> is_fixed(size_t(n), 0);
  s.scale = 0;
  for (Index a = 0; a < n; ++a) {
    const Index root = find_root(parent, a);
    if (has_kept[size_t(root)])
      s.fixed[size_t(a)] = dirichlet[size_t(a)];
    else if (has_maximal[size_t(root)])
      s.fixed[size_t(a)] = maximal_value[size_t(a)];
    else
      s.fixed[size_t(a)] = 2 * max_delta[size_t(root)];
    is_fixed[size_t(a)] = !std::isnan(s.fixed[size_t(a)]);
    if (is_fixed[size_t(a)]) s.scale = std::max(s.scale, std::abs(s.fixed[size_t(a)]));
  }
  if (!(s.scale > 0)) s.scale = 1;
  s.laplacian = assemble_laplacian(octree, graph, is_fixed);
  s.rows = s.laplacian.rows;
  s.rhs = laplacian_rhs(s.laplacian, s.fixed);
  s.start = laplacian_start(s.laplacian, s.fixed, 0.0);
  return s;
}

std::vector<double> solve_thickness(const CellGraph& graph, const ThicknessSystem& s,
                                    double tolerance, SolveReport& report) {
  Eigen::VectorXd u = s.start;
  const LaplacianSolver solver(s.laplacian);
  solver.solve(s.rhs, u, Eigen::VectorXd::Constant(s.rows, s.scale), tolerance, report);
  return scatter(graph, s, u.data());
}

std::vector<double> iterate_thickness(const CellGraph& graph, const ThicknessSystem& s,
                                      double tolerance, int max_sweeps, SolveReport& report) {
  Eigen::VectorXd u = s.start;
  iterate_laplacian(s.laplacian, s.rhs, u, Eigen::VectorXd::Constant(s.rows, s.scale), tolerance,
                    max_sweeps, report);
  return scatter(graph, s, u.data());
}

}  // namespace octometric::skeleton
