#pragma once
// A tetrahedral mesh as flat arrays, and the size function TetGen's refinement follows.
#include <functional>

#include "core/types.hpp"

namespace octometric::tetmesh {

using Tets = Eigen::Matrix<Index, Eigen::Dynamic, 4, Eigen::RowMajor>;  ///< #T by 4

struct TetMesh {
  Points V;  ///< #V by 3
  Tets T;    ///< #T by 4 ids into V, positively oriented
};

/// The wanted edge length at a point (world units, > 0).
using SizeFunction = std::function<double(const Vec3&)>;

}  // namespace octometric::tetmesh
