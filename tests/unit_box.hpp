#pragma once
// The box [0, 1]³, the domain of the tests' synthetic grids and fields.
#include "core/types.hpp"

namespace octometric::testing {

inline Box3 unit_box() {
  Box3 b;
  b.min = Vec3::Zero();
  b.max = Vec3::Ones();
  return b;
}

}  // namespace octometric::testing
