#include "skeleton/options.hpp"

#include <numbers>

#include "core/option_error.hpp"

namespace octometric::skeleton {
namespace {

constexpr OptionError bad{"skeleton"};

constexpr EnumName<ThicknessFrom> kThicknessFrom[] = {{ThicknessFrom::chessboard, "chessboard"},
                                                      {ThicknessFrom::centre, "centre"},
                                                      {ThicknessFrom::euclidean, "euclidean"}};

}  // namespace

const char* to_string(ThicknessFrom t) {
  return enum_name(kThicknessFrom, t);
}

ThicknessFrom parse_thickness_from(const std::string& text) {
  return parse_enum(kThicknessFrom, bad, "thickness-from", text);
}

void Options::validate() const {
  if (!(prune_angle >= 0 && prune_angle <= std::numbers::pi))
    bad("prune-angle", to_degrees(prune_angle), "in [0, 180] degrees");
  if (!(solver_tolerance > 0 && solver_tolerance < 1))
    bad("solver-tolerance", solver_tolerance, "in (0, 1)");
}

}  // namespace octometric::skeleton
