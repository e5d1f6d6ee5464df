#pragma once
// Per-vertex differential geometry of a triangle mesh (doc/design.md §2).
#include <vector>

#include "core/types.hpp"

namespace octometric::curvature {

struct VertexCurvature {
  Points normal;       ///< #V by 3 unit normals (outward for an outward-oriented mesh)
  Eigen::VectorXd k1;  ///< #V principal curvature of largest magnitude, |k1| >= |k2|
  Eigen::VectorXd k2;  ///< #V other principal curvature
  Points t1;           ///< #V by 3 unit direction of k1 (tangent, orthogonal to normal)
  Points t2;           ///< #V by 3 unit direction of k2 = normal x t1
};

}  // namespace octometric::curvature
