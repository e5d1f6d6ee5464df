#pragma once
// Options of the skeleton stage; keys `skeleton.<name>` (dashes for underscores).
#include <string>

#include "core/angles.hpp"

namespace octometric::skeleton {

/// Where the Dirichlet value τ of a kept skeleton cell comes from (doc/skeleton.md).
enum class ThicknessFrom {
  chessboard,  ///< 2δ, the chessboard distance transform (Tchon §4.2)
  centre,      ///< 2 × the Euclidean distance from the cell centre to the surface
  euclidean,   ///< the Euclidean medial-ball estimate from the cell's corners (default)
};

/// "chessboard", "centre", "euclidean".
const char* to_string(ThicknessFrom t);
/// Inverse of to_string; throws BadOption naming the key for anything else.
ThicknessFrom parse_thickness_from(const std::string& text);

struct Options {
  /// Skeleton cells whose separation angle is below this are pruned (radians; 120°).
  double prune_angle = to_radians(120);
  ThicknessFrom thickness_from = ThicknessFrom::euclidean;
  /// The thickness system is solved until one more sweep of Eq. 2 would change no τ by
  /// more than this fraction of the largest τ (thickness.hpp). The error in τ is then
  /// about 20× this (doc/skeleton.md).
  double solver_tolerance = 1e-6;

  /// Throws BadOption naming the key of an out-of-range value.
  void validate() const;
};

}  // namespace octometric::skeleton
