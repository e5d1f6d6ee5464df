#pragma once
// Quadros's interpolation of source points on the lattice (Quadros et al., IMR 2004,
// §9, Eqs. 12–13). At each solid lattice point p (leaf centre; the paper's
// bnd-lattice-nodes, here every boundary and interior leaf since the field sizes a volume):
//  1. per source type k, the sources whose scope covers p (|p − c_i| ≤ scope_i) give
//     f_i = f_i(d_i) and, by Eq. 12,
//        s_k = Σ_i f_i (W_i_dist + W_i_size) / 2,
//        W_i_dist = d_i⁻² / Σ_j d_j⁻²,  W_i_size = f_i⁻² / Σ_j f_j⁻²
//     (sources at distance 0 share W_dist equally among themselves), summed in one pass
//     as (Σ f_i d_i⁻² / Σ d_j⁻² + Σ f_i⁻¹ / Σ f_j⁻²) / 2;
//  2. Eq. 13 over the types that cover p:
//        s = max(min(min_k(s_k · w_k) · overall_scale, d_max), d_min);
//     s_k is a convex combination of f_i ≥ (1 − end_factor) s_i, so a type none of whose
//     sources in scope is small enough to go below the minimum so far is not summed
//     (an exact shortcut: the result is the same bit for bit);
//  3. points no source covers take, front by front from the covered ones, the mean of the
//     sizes of their already-sized solid face neighbours (the paper's "averaging the
//     non-zero size of adjacent bnd-lattice-nodes"); points in a face-connected
//     component of the solid without any covered point get d_max.
// Exterior leaves get +infinity. Range queries are exact (a bounding-volume tree over
// the sources' scope balls, one per type, built over the sources in sort_sources order);
// the points run in parallel, each summing its sources in the tree's fixed order, so
// results are bit-identical for any thread count and depend on the sources' positions,
// not on their input order.
// Cost: O(n log m + links) for n points, m sources, `links` (point, source) pairs in scope.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "sizing/lattice.hpp"
#include "sizing/lipschitz.hpp"
#include "sizing/quadros_options.hpp"
#include "sizing/source_points.hpp"

namespace octometric::sizing {

struct InterpolationReport {
  Index points = 0;                           ///< solid lattice points
  std::array<Index, kSourceTypes> sources{};  ///< sources per type
  /// Points where the type was summed by Eq. 12, per type: not where it has no source in
  /// scope, nor where none of its sources in scope could lower the minimum (step 2).
  std::array<Index, kSourceTypes> summed{};
  std::array<std::int64_t, kSourceTypes> links{};  ///< (point, source) pairs in scope, per type
  Index filled = 0;     ///< uncovered points given their neighbours' mean
  Index defaulted = 0;  ///< uncovered points left at d_max
  double seconds = 0;
};

/// Eq. 12: the size at a point from the local sizes `f` (> 0) and distances `d` (≥ 0) of
/// the m sources of one type linked to it (same length, m ≥ 1; summed in the given order).
double eq12_size(std::span<const double> f, std::span<const double> d);

/// The weight of type t in Eq. 13 (options' skeleton_weight, curvature_weight, curve_weight).
double type_weight(const QuadrosOptions& options, SourceType t);

/// Per leaf of `lattice`: the interpolated size (solid leaves, in [d_min, d_max]) or
/// +infinity (exterior leaves). `sources` may be in any order and of any types; only
/// options' weights, overall_scale and end_factor are read. `graph` (the solid_graph of
/// `lattice`) saves building it for the fill of step 3 (null: built).
std::vector<double> interpolate_sources(const Lattice& lattice,
                                        const std::vector<SourcePoint>& sources,
                                        const QuadrosOptions& options, SizeBounds bounds,
                                        InterpolationReport& report,
                                        const LatticeGraph* graph = nullptr);

}  // namespace octometric::sizing
