#include "metric/leaf_mean_metrics.hpp"

#include <algorithm>
#include <utility>

namespace octometric::metric {
namespace {

// The distinct (node, leaf) pairs of the tets, sorted.
std::vector<std::pair<Index, Index>> node_leaf_pairs(const octree::TetMesh& mesh) {
  std::vector<std::pair<Index, Index>> node_leaf;
  node_leaf.reserve(4 * mesh.tets.size());
  for (size_t t = 0; t < mesh.tets.size(); ++t)
    for (const Index v : mesh.tets[t]) node_leaf.emplace_back(v, mesh.tet_leaf[t]);
  std::sort(node_leaf.begin(), node_leaf.end());
  node_leaf.erase(std::unique(node_leaf.begin(), node_leaf.end()), node_leaf.end());
  return node_leaf;
}

// log M of the leaves that some pair uses (others left zero).
std::vector<Packed> used_leaf_logs(const std::vector<std::pair<Index, Index>>& node_leaf,
                                   const MetricField& field) {
  std::vector<char> used(field.metrics().size(), 0);
  for (const auto& nl : node_leaf) used[size_t(nl.second)] = 1;
  std::vector<Packed> leaf_log(field.metrics().size());
  const std::ptrdiff_t leaves = std::ptrdiff_t(leaf_log.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < leaves; ++i)
    if (used[size_t(i)]) leaf_log[size_t(i)] = field.metrics()[size_t(i)].log_packed();
  return leaf_log;
}

}  // namespace

std::vector<Metric> leaf_mean_metrics(const octree::TetMesh& mesh, const MetricField& field) {
  const auto node_leaf = node_leaf_pairs(mesh);
  const auto leaf_log = used_leaf_logs(node_leaf, field);
  std::vector<size_t> first(mesh.nodes.size() + 1, 0);  // CSR over node_leaf
  for (const auto& nl : node_leaf) ++first[size_t(nl.first) + 1];
  for (size_t v = 0; v < mesh.nodes.size(); ++v) first[v + 1] += first[v];
  std::vector<Metric> out(mesh.nodes.size());
  const std::ptrdiff_t n = std::ptrdiff_t(mesh.nodes.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t v = 0; v < n; ++v) {
    const size_t b = first[size_t(v)], e = first[size_t(v) + 1];
    Packed mean{};
    for (size_t k = b; k < e; ++k)
      for (int q = 0; q < 6; ++q)
        mean[size_t(q)] += leaf_log[size_t(node_leaf[k].second)][size_t(q)];
    for (auto& c : mean) c /= double(e - b);
    out[size_t(v)] = e - b == 1 ? field.metrics()[size_t(node_leaf[b].second)] : Metric::exp(mean);
  }
  return out;
}

}  // namespace octometric::metric
