#include "hexmesh/spring_blend.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace octometric::hexmesh {

void raise_blend(const Adjacency& adj, const std::vector<std::uint8_t>& cut,
                 std::vector<double>& alpha) {
  const size_t nv = alpha.size();
  for (size_t i = 0; i < nv; ++i) {
    if (!cut[i]) continue;
    if (alpha[i] < 1.0) {
      alpha[i] = std::min(1.0, alpha[i] + kBlendStep);
      continue;
    }
    for (size_t slot = adj.start[i]; slot < adj.start[i + 1]; ++slot) {
      double& a = alpha[size_t(adj.neighbour[slot])];
      a = std::min(1.0, a + kBlendStep);
    }
  }
  std::vector<double> spread = alpha;
  const std::ptrdiff_t n = std::ptrdiff_t(nv);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i)
    for (size_t slot = adj.start[size_t(i)]; slot < adj.start[size_t(i) + 1]; ++slot)
      spread[size_t(i)] =
          std::max(spread[size_t(i)], alpha[size_t(adj.neighbour[slot])] - kBlendDrop);
  alpha.swap(spread);
}

std::vector<double> blended_stiffness(const Edges& edges, const std::vector<double>& k,
                                      const std::vector<double>& alpha) {
  if (std::none_of(alpha.begin(), alpha.end(), [](double a) { return a > 0; })) return k;
  double log_sum = 0;
  std::int64_t positive = 0;
  for (const double ke : k)
    if (ke > 0) log_sum += std::log(ke), ++positive;
  const double log_mean = positive > 0 ? log_sum / double(positive) : 0.0;
  std::vector<double> out(k.size());
  const std::ptrdiff_t ne = edges.rows();
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t e = 0; e < ne; ++e) {
    const double a = std::max(alpha[size_t(edges(e, 0))], alpha[size_t(edges(e, 1))]);
    const double ke = k[size_t(e)];
    out[size_t(e)] = ke > 0 && a > 0 ? std::exp((1 - a) * std::log(ke) + a * log_mean) : ke;
  }
  return out;
}

}  // namespace octometric::hexmesh
