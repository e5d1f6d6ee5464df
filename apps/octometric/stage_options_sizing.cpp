// The options of the sizing stage: Zhu's size functions and Quadros's source points.
#include <string>

#include "option_values.hpp"
#include "stage_options.hpp"

namespace octometric::app {
namespace {

// How one of Zhu's size functions radiates: sizing.<kind>-growth, its growth rate (named
// `symbol` in the help if given), and sizing.<kind>-limit.
void add_zhu_radiation_options(po::options_description& d, const std::string& kind, double& growth,
                               double& limit, const std::string& symbol = "") {
  const std::string rate = symbol.empty() ? "growth rate" : "growth rate " + symbol;
  d.add_options()(("sizing." + kind + "-growth").c_str(), value_of(growth),
                  (rate + " of the " + kind + " sizes").c_str());
  d.add_options()(("sizing." + kind + "-limit").c_str(), value_of(limit),
                  ("size limit of the " + kind + " sizes (0: octree h_max)").c_str());
}

// Zhu's fixed sizes on entities, radiated.
void add_zhu_fixed_options(po::options_description& d, sizing::ZhuOptions& z) {
  d.add_options()("sizing.fixed", po::value(&z.fixed)->composing()->multitoken(),
                  "fixed size on entities, radiated (Zhu): patch:ID[,ID...]:SIZE, "
                  "box:X0,Y0,Z0,X1,Y1,Z1:SIZE or points:FILE:SIZE; repeatable");
  add_zhu_radiation_options(d, "fixed", z.fixed_growth, z.fixed_limit, "g");
}

// Zhu's curvature sizes on the surface, radiated.
void add_zhu_curvature_options(po::options_description& d, sizing::ZhuOptions& z) {
  d.add_options()("sizing.curvature", flag_of(z.curvature),
                  "Zhu's curvature size S = 2 sin(θ/2) / ρ_max on the surface, radiated");
  d.add_options()("sizing.curvature-angle", degrees_of(z.curvature_angle),
                  "θ of the curvature size function, degrees");
  add_zhu_radiation_options(d, "curvature", z.curvature_growth, z.curvature_limit);
}

// Zhu's proximity sizes: which gaps are measured and how many cells go across one, radiated.
void add_zhu_proximity_options(po::options_description& d, sizing::ZhuOptions& z) {
  d.add_options()("sizing.proximity", flag_of(z.proximity),
                  "Zhu's proximity size S = gap / N (face-face, and edge-edge within a patch), "
                  "radiated");
  d.add_options()("sizing.proximity-cells", value_of(z.proximity_cells), "N: cells across a gap");
  d.add_options()("sizing.proximity-side",
                  choice_of(z.proximity_side, sizing::to_string, sizing::parse_proximity_side),
                  "where face-face gaps are measured: inside (through the solid), outside or both");
  d.add_options()("sizing.proximity-edges", flag_of(z.proximity_edges),
                  "also the edge-edge gaps across each patch");
  add_zhu_radiation_options(d, "proximity", z.proximity_growth, z.proximity_limit);
}

// How every radiated size grows with the distance.
void add_zhu_growth_law_option(po::options_description& d, sizing::ZhuOptions& z) {
  d.add_options()("sizing.growth-law",
                  choice_of(z.growth_law, sizing::to_string, sizing::parse_growth_law),
                  "how radiated sizes grow with distance R: zhu-loop (the paper's loop, closed "
                  "form) or linear (s + (g - 1) R)");
}

// Which kinds of Quadros's source points are placed.
void add_quadros_kind_options(po::options_description& d, sizing::QuadrosOptions& q) {
  d.add_options()("sizing.skeleton-sources", flag_of(q.skeleton_sources),
                  "Quadros: source points on the medial skeleton, size tau / sizing.cells-across");
  d.add_options()("sizing.curvature-sources", flag_of(q.curvature_sources),
                  "Quadros: source points at curved surface vertices, size 2 R sin(θ/2)");
  d.add_options()("sizing.curve-sources", flag_of(q.curve_sources),
                  "Quadros: source points along feature curves, size length / "
                  "sizing.curve-divisions");
}

// Eq. 13's weight of one kind of source: sizing.<kind>-weight.
void add_quadros_weight_option(po::options_description& d, const std::string& kind,
                               double& weight) {
  d.add_options()(("sizing." + kind + "-weight").c_str(), value_of(weight),
                  ("Eq. 13 weight of the " + kind + " sources").c_str());
}

// Eq. 13: the weight of each kind of source and the overall scale.
void add_quadros_weight_options(po::options_description& d, sizing::QuadrosOptions& q) {
  add_quadros_weight_option(d, "skeleton", q.skeleton_weight);
  add_quadros_weight_option(d, "curvature", q.curvature_weight);
  add_quadros_weight_option(d, "curve", q.curve_weight);
  d.add_options()("sizing.overall-scale", value_of(q.overall_scale),
                  "Eq. 13 overall scale of the source sizes");
}

// The range of the source sizes.
void add_quadros_range_options(po::options_description& d, sizing::QuadrosOptions& q) {
  d.add_options()("sizing.d-min", value_of(q.d_min), "smallest source size (0: octree h_min)");
  d.add_options()("sizing.d-max", value_of(q.d_max), "largest source size (0: octree h_max)");
}

// Each kind's source size and scope.
void add_quadros_scope_options(po::options_description& d, sizing::QuadrosOptions& q) {
  d.add_options()("sizing.cells-across", value_of(q.cells_across),
                  "skeleton sources: cells across the local thickness");
  d.add_options()("sizing.skeleton-scope", value_of(q.skeleton_scope),
                  "skeleton sources: scope in medial radii");
  d.add_options()("sizing.curvature-sources-angle", degrees_of(q.curvature_angle),
                  "curvature sources: θ, degrees");
  d.add_options()("sizing.curvature-scope", value_of(q.curvature_scope),
                  "curvature sources: scope in source sizes");
  d.add_options()("sizing.curve-divisions", value_of(q.curve_divisions),
                  "curve sources: divisions of a curve's length");
  d.add_options()("sizing.curve-scope", value_of(q.curve_scope),
                  "curve sources: scope in source sizes");
}

// Each source's local sizing function, and the Lipschitz bound of the field.
void add_quadros_bound_options(po::options_description& d, sizing::QuadrosOptions& q) {
  d.add_options()("sizing.end-factor", value_of(q.end_factor),
                  "local sizing function f(d) = s (1 - end_factor d / scope)");
  d.add_options()("sizing.lipschitz", value_of(q.lipschitz),
                  "α: the source field is filtered until |s(p) - s(q)| <= α |p - q| on every "
                  "face pair");
}

// The filter that brings the source field within the bound.
void add_quadros_filter_options(po::options_description& d, sizing::QuadrosOptions& q) {
  d.add_options()("sizing.median-passes", value_of(q.median_passes),
                  "median filter passes before the mean sweeps");
  d.add_options()("sizing.mean-sweeps", value_of(q.mean_sweeps), "mean sweeps per filter round");
  d.add_options()("sizing.max-filter-rounds", value_of(q.max_filter_rounds),
                  "filter rounds before the exact Lipschitz step takes over");
}

}  // namespace

void add_sizing_options(po::options_description& d, sizing::Options& o) {
  add_zhu_fixed_options(d, o.zhu);
  add_zhu_curvature_options(d, o.zhu);
  add_zhu_proximity_options(d, o.zhu);
  add_zhu_growth_law_option(d, o.zhu);
  add_quadros_kind_options(d, o.quadros);
  add_quadros_weight_options(d, o.quadros);
  add_quadros_range_options(d, o.quadros);
  add_quadros_scope_options(d, o.quadros);
  add_quadros_bound_options(d, o.quadros);
  add_quadros_filter_options(d, o.quadros);
}

}  // namespace octometric::app
