#pragma once
// Options of the sizing stage (doc/design.md §6): Zhu's size functions and Quadros's
// source points, keys `sizing.<name>`. Everything is off by default.
#include "sizing/quadros_options.hpp"
#include "sizing/zhu_options.hpp"

namespace octometric::sizing {

struct Options {
  ZhuOptions zhu;
  QuadrosOptions quadros;

  bool quadros_on() const {
    return quadros.skeleton_sources || quadros.curvature_sources || quadros.curve_sources;
  }
  bool any() const { return zhu.any() || quadros_on(); }
  void validate() const {
    zhu.validate();
    quadros.validate();
  }
};

}  // namespace octometric::sizing
