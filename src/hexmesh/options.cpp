#include "hexmesh/options.hpp"

#include <cmath>

#include "core/option_error.hpp"

namespace octometric::hexmesh {
namespace {

constexpr OptionError bad{"hex"};

constexpr EnumName<InsideTest> kInsideTests[] = {{InsideTest::centroid, "centroid"},
                                                 {InsideTest::corners, "corners"}};
constexpr EnumName<Solver> kSolvers[] = {{Solver::picard, "picard"}, {Solver::jacobi, "jacobi"}};
constexpr EnumName<metric::Interpolation> kInterpolations[] = {
    {metric::Interpolation::cell, "cell"}, {metric::Interpolation::log_euclidean, "log-euclidean"}};

// (N + 1)³ vertices and 3N(N + 1)² edges must fit an Index.
constexpr int kMaxIntervals = 64;

}  // namespace

const char* to_string(InsideTest t) {
  return enum_name(kInsideTests, t);
}

InsideTest parse_inside_test(const std::string& text) {
  return parse_enum(kInsideTests, bad, "inside", text);
}

const char* to_string(Solver s) {
  return enum_name(kSolvers, s);
}

Solver parse_solver(const std::string& text) {
  return parse_enum(kSolvers, bad, "solver", text);
}

const char* to_string(metric::Interpolation how) {
  return enum_name(kInterpolations, how);
}

metric::Interpolation parse_interpolation(const std::string& text) {
  return parse_enum(kInterpolations, bad, "interpolation", text);
}

void Options::validate() const {
  const std::string grid_range = "in [1, " + std::to_string(kMaxGrid) + "]";
  if (!(grid >= 0 && grid <= kMaxGrid)) bad("grid", grid, "0 (not set) or " + grid_range);
  if (!(coarse_grid >= 1 && coarse_grid <= kMaxGrid)) bad("coarse-grid", coarse_grid, grid_range);
  if (grid_from_field && grid > 0)
    throw BadOption("--hex.grid-from-field: not with --hex.grid " + std::to_string(grid) +
                    " (one or the other)");
  if (grid_from_field && refine > 0)
    throw BadOption("--hex.grid-from-field: not with --hex.refine " + std::to_string(refine) +
                    " (the refinement starts from --hex.coarse-grid)");
  if (!(grid_quantile > 0 && grid_quantile <= 1)) bad("grid-quantile", grid_quantile, "in (0, 1]");
  if (!(axis_passes >= 0 && axis_passes <= 4)) bad("axis-passes", axis_passes, "in [0, 4]");
  if (target_elements < 0) bad("target-elements", target_elements, "0 (off) or >= 1");
  if (target_elements > 0 && grid > 0 && refine == 0)
    throw BadOption("--hex.target-elements: not with a fixed --hex.grid " + std::to_string(grid) +
                    " (the grid would not change; drop --hex.grid to size it from the field, or "
                    "add --hex.refine)");
  const Index n = grid_cells();
  if (!(std::isfinite(margin) && margin >= 0 && 2 * margin < double(n)))
    bad("margin", margin, ">= 0 and below half the grid (" + std::to_string(n) + " cells)");
  if (refine < 0) bad("refine", refine, ">= 0");
  if (!(std::isfinite(refine_threshold) && refine_threshold > 0))
    bad("refine-threshold", refine_threshold, "> 0");
  if (!(shrink_fraction > 0 && shrink_fraction < 1))
    bad("shrink-fraction", shrink_fraction, "in (0, 1)");
  if (dice < 0) bad("dice", dice, ">= 0");
  if (max_hexes < 1) bad("max-hexes", max_hexes, ">= 1");
  if (!(relax > 0 && relax <= 1)) bad("relax", relax, "in (0, 1]");
  if (!(std::isfinite(tolerance) && tolerance > 0)) bad("tolerance", tolerance, "> 0");
  if (!(max_iterations >= 0)) bad("max-iterations", max_iterations, ">= 0");
  if (levels < 0) bad("levels", levels, ">= 0");
  if (!(quality_floor >= 0 && quality_floor < 1)) bad("quality-floor", quality_floor, "in [0, 1)");
  if (!(fit_buffer_fraction > 0 && fit_buffer_fraction < 1))
    bad("fit-buffer-fraction", fit_buffer_fraction, "in (0, 1)");
  if (fit_max_iterations < 1) bad("fit-max-iterations", fit_max_iterations, ">= 1");
  if (!(fit_quality_goal > 0 && fit_quality_goal < 1))
    bad("fit-quality-goal", fit_quality_goal, "in (0, 1)");
  if (fit_quality_rounds < 0 || fit_quality_rounds > 20)
    bad("fit-quality-rounds", fit_quality_rounds, "in [0, 20]");
  if (!(length_intervals >= 1 && length_intervals <= kMaxIntervals))
    bad("length-intervals", length_intervals, "in [1, " + std::to_string(kMaxIntervals) + "]");
}

}  // namespace octometric::hexmesh
