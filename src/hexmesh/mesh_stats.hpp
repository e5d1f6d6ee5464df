#pragma once
// Figures of an overlay hex mesh for summary.json and the tests (doc/design.md §8):
// element quality (scaled Jacobian, hexmesh/quality.hpp) and metric edge lengths
// (Tchon Eq. 6, trapezoidal rule) over a subset of the hexes, typically the inside ones.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "hexmesh/hex_mesh.hpp"
#include "metric/field.hpp"

namespace octometric::hexmesh {

struct MeshStats {
  Index hexes = 0;                  ///< in the subset
  double min_scaled_jacobian = 0;   ///< smallest corner value over the subset (1 if empty)
  double mean_scaled_jacobian = 0;  ///< mean over the subset of each hex's smallest value
  Index inverted = 0;               ///< hexes whose smallest value is ≤ 0
  // Metric lengths of the unique edges of the subset's hexes (all 0 without a field).
  Index edges = 0;
  double min_metric_length = 0, max_metric_length = 0, mean_metric_length = 0;
  double fraction_in_range = 0;  ///< share of edges with length in [1/√2, √2]
  double fraction_short = 0;     ///< share below 1/√2
  double fraction_long = 0;      ///< share above √2
};

/// Statistics over the hexes h with keep[h] != 0 (all hexes when keep is empty; else
/// #H entries). With a field, one metric query per vertex of the subset plus
/// length_intervals − 1 per edge (interpolation `how`); without one (nullptr) only the
/// quality figures. Parallel, deterministic; O(#H + #E) besides the queries.
MeshStats mesh_stats(const HexMesh& mesh, std::span<const std::uint8_t> keep = {},
                     const metric::MetricField* field = nullptr,
                     metric::Interpolation how = metric::Interpolation::log_euclidean,
                     int length_intervals = 1);

/// The metric lengths of the edges of the hexes h with keep[h] != 0 (as mesh_stats), per
/// axis of the lattice `cells` the mesh is (overlay_grid's vertex numbering: an edge is
/// along x, y or z as its vertex ids differ by 1, nx + 1 or (nx + 1)(ny + 1)).
std::array<std::vector<double>, 3> lattice_axis_lengths(
    const HexMesh& mesh, const std::array<Index, 3>& cells, std::span<const std::uint8_t> keep,
    const metric::MetricField& field,
    metric::Interpolation how = metric::Interpolation::log_euclidean, int length_intervals = 1);

}  // namespace octometric::hexmesh
