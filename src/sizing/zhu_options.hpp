#pragma once
// Options of Zhu's size functions (Zhu, Blacker & Smith, IMR 2002, §2–4;
// doc/design.md §6); keys `sizing.<name>` (dashes for underscores). All three size
// functions are off by default (no fixed sizes, curvature and proximity false), so a run
// without these keys is unchanged. A limit of 0 means the octree's h_max (ZhuInputs::h_max).
#include <string>
#include <vector>

#include "core/angles.hpp"
#include "core/types.hpp"
#include "sizing/radiate.hpp"

namespace octometric::sizing {

/// Which side of the surface the face–face gap is measured on (§3.3).
enum class ProximitySide {
  inside,   ///< through the solid (the domain meshed is the solid's inside)
  outside,  ///< through the void between parts of the surface
  both,     ///< the smaller of the two
};
const char* to_string(ProximitySide side);  ///< "inside", "outside", "both"
/// Inverse of to_string; throws BadOption naming sizing.proximity-side otherwise.
ProximitySide parse_proximity_side(const std::string& text);

/// One fixed size function (§2.1.1, §3.1): a constant size on source entities.
struct FixedSize {
  enum class Kind { patches, box, points };
  Kind kind = Kind::patches;
  std::vector<Index> patches;  ///< Kind::patches: patch ids (surface.patches.tri2patch)
  Box3 box;                    ///< Kind::box
  std::string file;            ///< Kind::points: file of lines `x y z` (# comments)
  double size = 0;
};

/// Parses `patch:3,5:0.05`, `box:x0,y0,z0,x1,y1,z1:0.1` or `points:FILE:0.02` (FILE may
/// hold ':'; the size is after the last one). Throws BadOption naming sizing.fixed.
FixedSize parse_fixed_size(const std::string& text);

/// Reads a points file: one point per non-blank line, `x y z`, `#` starting a comment.
/// Throws BadInput naming the file and the line.
std::vector<Vec3> read_points_file(const std::string& file);

struct ZhuOptions {
  /// sizing.fixed: fixed size functions, each a string for parse_fixed_size.
  std::vector<std::string> fixed;
  double fixed_growth = 1.2;  ///< sizing.fixed-growth (g ≥ 1)
  double fixed_limit = 0;     ///< sizing.fixed-limit (world units; 0: h_max)

  /// sizing.curvature: S = 2 sin(θ/2) / ρ_max on every triangle (§3.2).
  bool curvature = false;
  double curvature_angle = to_radians(20);  ///< sizing.curvature-angle (θ; radians, 20°)
  double curvature_growth = 1.2;            ///< sizing.curvature-growth
  double curvature_limit = 0;               ///< sizing.curvature-limit (0: h_max)

  /// sizing.proximity: S = d_gap / N on faces (face–face) and on patch boundaries
  /// (edge–edge within a patch) (§3.3).
  bool proximity = false;
  double proximity_cells = 3;                            ///< sizing.proximity-cells (N > 0)
  ProximitySide proximity_side = ProximitySide::inside;  ///< sizing.proximity-side
  bool proximity_edges = true;    ///< sizing.proximity-edges: the edge–edge check too
  double proximity_growth = 1.2;  ///< sizing.proximity-growth
  double proximity_limit = 0;     ///< sizing.proximity-limit (0: h_max)

  /// sizing.growth-law: how sizes grow with distance (radiate.hpp).
  GrowthLaw growth_law = GrowthLaw::zhu_loop;

  /// Throws BadOption naming the key of an out-of-range value or a bad sizing.fixed string.
  void validate() const;
  /// True if any of the three size functions is on.
  bool any() const { return !fixed.empty() || curvature || proximity; }
};

}  // namespace octometric::sizing
