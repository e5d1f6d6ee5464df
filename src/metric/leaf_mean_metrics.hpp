#pragma once
// Node values of a field on a tetrahedralisation of its octree: per node, the
// log-Euclidean mean of the metrics of the leaves around it, exp(mean log M) (Arsigny et
// al. 2006, "Log-Euclidean metrics for fast and simple calculus on diffusion tensors").
#include <vector>

#include "metric/field.hpp"
#include "octree/tetrahedralise.hpp"

namespace octometric::metric {

/// #nodes metrics: for each node of `mesh` (whose tet_leaf index `field`'s leaves), exp of
/// the mean of log M over the distinct leaves of the tets around it; a node of one leaf
/// gets that leaf's metric exactly. In parallel, deterministic; O(#T log #T).
std::vector<Metric> leaf_mean_metrics(const octree::TetMesh& mesh, const MetricField& field);

}  // namespace octometric::metric
