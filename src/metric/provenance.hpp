#pragma once
// Which source set a leaf's size (its smallest size h3): recorded per leaf in the field,
// so a query can say why the size is what it is.
#include <cstdint>
#include <string_view>

namespace octometric::metric {

enum class Provenance : std::uint8_t {
  curvature = 0,        ///< h_κ of the boundary metric (Tchon Eq. 3), or Zhu's curvature size
  thickness = 1,        ///< h_τ = τ / c_τ (Tchon Eq. 3), diffused
  fixed = 2,            ///< Zhu: fixed size on chosen entities, radiated
  proximity = 3,        ///< Zhu: d_gap / N, radiated
  skeleton_source = 4,  ///< Quadros: source points interpolated by Eq. 12, Lipschitz-filtered
  clamp = 5,            ///< h_min or h_max
  gradation = 6,        ///< lowered by the gradation front
  exterior = 7,         ///< outside the solid: h_inf
  unknown = 255,        ///< a field saved before provenance was recorded
};
inline constexpr int kProvenanceCount = 8;

/// "curvature", "thickness", "fixed", "proximity", "skeleton-source", "clamp",
/// "gradation", "exterior", "unknown".
std::string_view to_string(Provenance p);

}  // namespace octometric::metric
