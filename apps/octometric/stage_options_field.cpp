// The options of the metric stage and of the exports of the field.
#include "core/option_error.hpp"
#include "option_values.hpp"
#include "stage_options.hpp"

namespace octometric::app {
namespace {

constexpr EnumName<ExportOptions::Leaves> kLeaves[] = {{ExportOptions::Leaves::solid, "solid"},
                                                       {ExportOptions::Leaves::all, "all"}};

const char* leaves_name(ExportOptions::Leaves leaves) {
  return enum_name(kLeaves, leaves);
}

ExportOptions::Leaves parse_leaves(const std::string& word) {
  return parse_enum(kLeaves, OptionError{"export"}, "leaves", word);
}

}  // namespace

void add_metric_options(po::options_description& d, metric::Options& o) {
  d.add_options()("metric.cells-across", value_of(o.cells_across),
                  "c of the thickness size h = tau / c: cells across a thin part");
  d.add_options()("metric.curvature-angle", degrees_of(o.curvature_angle),
                  "θ of the curvature size h = θ / |κ|, degrees");
  d.add_options()("metric.diffusion",
                  choice_of(o.diffusion, metric::to_string, metric::parse_diffusion),
                  "diffusion of the boundary metrics into the interior: euclidean (the paper, "
                  "term by term) or log-euclidean (of log M: SPD, no swelling)");
  d.add_options()("metric.gradation", value_of(o.gradation),
                  "largest growth of sizes per unit of length between neighbouring cells (0: off)");
  d.add_options()("metric.h-inf", value_of(o.h_inf),
                  "size at infinity, for exterior cells (0: the bounding-box diagonal)");
  d.add_options()("metric.solver-tolerance", value_of(o.solver_tolerance),
                  "tolerance of the diffusion solves (largest Eq. 4 correction, relative)");
}

void add_export_options(po::options_description& d, ExportOptions& o) {
  d.add_options()("export.formats",
                  po::value<std::string>()->default_value("all")->notifier(
                      [&o](const std::string& list) { o.set_formats(list); }),
                  "comma-separated: gmsh-pos, gmsh-msh, mmg, tetgen (or all)");
  d.add_options()("export.leaves", choice_of(o.leaves, leaves_name, parse_leaves),
                  "solid (the leaves of the solid) or all (the whole octree; exterior leaves "
                  "carry h_inf)");
  d.add_options()("export.tensor", flag_of(o.tensor),
                  "write the tensors as well as the sizes (false: sizes only)");
  d.add_options()("export.name", value_of(o.name), "base name of the exported files");
}

}  // namespace octometric::app
