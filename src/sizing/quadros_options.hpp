#pragma once
// Options of Quadros's skeleton-based sizing (Quadros et al., IMR 2004, §7–9;
// doc/design.md §6); keys `sizing.<name>` (dashes for underscores). The three source
// types are off by default: with none on, the field is d_max everywhere and the pipeline
// need not run the step at all.
#include "core/angles.hpp"

namespace octometric::sizing {

struct QuadrosOptions {
  // Which source points (§7). Each is a separate sizing function s_k (Eq. 12).
  bool skeleton_sources = false;   ///< sizing.skeleton-sources: the kept medial cells
  bool curvature_sources = false;  ///< sizing.curvature-sources: the surface's vertices
  bool curve_sources = false;      ///< sizing.curve-sources: points along feature curves

  // Eq. 13: s = max(min(min_k(s_k · w_k) · overall_scale, d_max), d_min).
  double skeleton_weight = 1;   ///< sizing.skeleton-weight (w of the skeleton sources)
  double curvature_weight = 1;  ///< sizing.curvature-weight
  double curve_weight = 1;      ///< sizing.curve-weight
  /// sizing.overall-scale: 1 keeps the sources' sizes (the paper's CUBIT default is 0.75,
  /// its range 0.1 finest … 1 coarsest; any value > 0 is accepted here).
  double overall_scale = 1;
  double d_min = 0;  ///< sizing.d-min (world units; 0: the octree's h_min)
  double d_max = 0;  ///< sizing.d-max (world units; 0: the octree's h_max)

  // Skeleton sources: s = τ / cells_across, scope = skeleton_scope · τ/2 (the paper's
  // scope is the medial radius τ/2; 1.5 lets it reach the boundary leaves' centres, which
  // lie up to half a cell outside the wall).
  double cells_across = 3;      ///< sizing.cells-across
  double skeleton_scope = 1.5;  ///< sizing.skeleton-scope

  // Curvature sources (Eq. 11): h = 2 R_min sin(θ/2), R_min = 1 / |κ1|; scope =
  // curvature_scope · h (after truncation to [d_min, d_max]).
  double curvature_angle = to_radians(22.5);  ///< sizing.curvature-sources-angle (θ, radians)
  double curvature_scope = 2;                 ///< sizing.curvature-scope

  // Curve-length sources: s = L / curve_divisions (the paper: half the length, 2), at
  // max(curve_divisions, ⌈L / s⌉) equally spaced points; scope = curve_scope · s (after
  // truncation).
  double curve_divisions = 2;  ///< sizing.curve-divisions
  double curve_scope = 1;      ///< sizing.curve-scope

  /// sizing.end-factor: the local sizing function f(d) = s (1 − end_factor · d / scope),
  /// linear, slightly smaller at the rim of the scope (Fig. 11; the paper's default 0.1).
  double end_factor = 0.1;

  // Smoothing (§9): median once, then rounds of mean sweeps (each only lowering sizes)
  // until |s_i − s_j| ≤ α |p_i − p_j| on every face pair of the solid's lattice, at most
  // max_filter_rounds rounds; then, if pairs still violate, the exact min-plus front.
  double lipschitz = 0.3;  ///< sizing.lipschitz (α, dimensionless, > 0)
  /// sizing.median-passes (0: none, and then no size ever rises). The median removes
  /// isolated outliers both ways: a single leaf much smaller than its neighbours too.
  int median_passes = 1;
  int mean_sweeps = 2;         ///< sizing.mean-sweeps (per round; the paper's default 2)
  int max_filter_rounds = 20;  ///< sizing.max-filter-rounds (0: the exact step alone)

  /// Throws BadOption naming the key of an out-of-range value.
  void validate() const;
};

}  // namespace octometric::sizing
