#pragma once
// Options of the surface stage; command-line keys `surface.<name>` mirror the fields.
#include "core/angles.hpp"

namespace octometric::surface {

struct Options {
  /// Weld distance, relative to the bounding-box diagonal.
  double weld_tolerance = 1e-7;
  /// Triangles whose area is below (area_tolerance * diagonal)^2 are degenerate.
  double area_tolerance = 1e-10;
  /// Dihedral angle (radians; 40°) above which an edge is a sharp feature.
  double feature_angle = to_radians(40);
  /// Orient components consistently and outward before anything else.
  bool orient = true;

  /// Throws BadOption naming the key of an out-of-range value.
  void validate() const;
};

}  // namespace octometric::surface
