#pragma once
// The command-line and INI options of each stage, one add_<stage>_options per stage: keys
// `<stage>.<field-with-dashes>` (`--octree.h-min`, or `h-min = 0.1` under `[octree]` in a
// --config file), each bound to its field of the stage's Options struct. Angles are
// degrees here and radians in the structs (option_values.hpp).
#include <boost/program_options.hpp>

#include "pipeline/export_field.hpp"
#include "pipeline/pipeline_options.hpp"

namespace octometric::app {

/// The export stage's options (the one place that names where they live).
using ExportOptions = pipeline::ExportOptions;

void add_surface_options(boost::program_options::options_description& d, surface::Options& o);
void add_curvature_options(boost::program_options::options_description& d, curvature::Options& o);
void add_octree_options(boost::program_options::options_description& d, octree::Options& o);
void add_skeleton_options(boost::program_options::options_description& d, skeleton::Options& o);
void add_sizing_options(boost::program_options::options_description& d, sizing::Options& o);
void add_metric_options(boost::program_options::options_description& d, metric::Options& o);
void add_hex_options(boost::program_options::options_description& d, hexmesh::Options& o);
void add_tet_options(boost::program_options::options_description& d, tetmesh::Options& o);
void add_export_options(boost::program_options::options_description& d, ExportOptions& o);

}  // namespace octometric::app
