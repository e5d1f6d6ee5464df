#pragma once
// Figures of a tet mesh: per-tet quality (dihedral angles, radius-edge ratio, mean ratio)
// and the edge lengths against the wanted sizes.
#include <vector>

#include "tetmesh/tet_mesh.hpp"

namespace octometric::tetmesh {

struct TetQuality {
  double volume = 0;            ///< signed: > 0 for a positively oriented tet
  double min_dihedral_deg = 0;  ///< regular tet: 70.53
  double max_dihedral_deg = 0;
  double radius_edge = 0;  ///< circumradius / shortest edge (regular: sqrt(6)/4 = 0.612)
  /// Mean ratio 12 (3|V|)^(2/3) / Σ l², in [0, 1]: 1 for the regular tet, 0 when flat
  /// (the normalised quality).
  double mean_ratio = 0;
};

/// Of the tet (a, b, c, d).
TetQuality tet_quality(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// The edges of the tets, each once, (lo, hi) with lo < hi, sorted. O(#T log #T).
Edges unique_edges(const Tets& T);

/// Smallest, largest, mean and quantiles of a sample.
struct Distribution {
  double min = 0, p05 = 0, p10 = 0, median = 0, p90 = 0, p95 = 0, max = 0, mean = 0;
};
Distribution distribution(std::vector<double> values);

struct TetStats {
  Index tets = 0, nodes = 0, edges = 0;
  Index non_positive = 0;  ///< tets with volume <= 0
  double volume = 0;       ///< Σ volume
  /// length / target over the edges (`edge_target` of tet_stats).
  Distribution edge_ratio;
  double ratio_within_half_double = 0;  ///< share of edges with ratio in [0.5, 2]
  double ratio_within_08_125 = 0;       ///< share in [0.8, 1.25]
  Distribution min_dihedral_deg, max_dihedral_deg, radius_edge, mean_ratio;  ///< over tets
};

/// `edge_target`: the wanted length of each edge of unique_edges(mesh.T), in that order
/// (#E, > 0). `quality` (optional) gets the per-tet figures.
TetStats tet_stats(const TetMesh& mesh, const Edges& edges, const std::vector<double>& edge_target,
                   std::vector<TetQuality>* quality = nullptr);

}  // namespace octometric::tetmesh
