#include "skeleton/options.hpp"

#include <cmath>
#include <sstream>

#include "core/error.hpp"

namespace octometric::skeleton {

const char* to_string(ThicknessFrom t) {
  switch (t) {
    case ThicknessFrom::chessboard:
      return "chessboard";
    case ThicknessFrom::centre:
      return "centre";
    case ThicknessFrom::euclidean:
      return "euclidean";
  }
  return "?";
}

ThicknessFrom parse_thickness_from(const std::string& text) {
  for (auto t : {ThicknessFrom::chessboard, ThicknessFrom::centre, ThicknessFrom::euclidean})
    if (text == to_string(t)) return t;
  throw BadOption("--skeleton.thickness-from = " + text +
                  ": must be chessboard, centre or euclidean");
}

void Options::validate() const {
  if (!(prune_angle >= 0 && prune_angle <= std::numbers::pi)) {
    std::ostringstream s;
    s << "--skeleton.prune-angle = " << prune_angle * 180 / std::numbers::pi
      << ": must be in [0, 180] degrees";
    throw BadOption(s.str());
  }
  if (!(solver_tolerance > 0 && solver_tolerance < 1)) {
    std::ostringstream s;
    s << "--skeleton.solver-tolerance = " << solver_tolerance << ": must be in (0, 1)";
    throw BadOption(s.str());
  }
}

}  // namespace octometric::skeleton
