#pragma once
// Options of a whole run: one struct per stage, composed. Command-line and INI keys are
// `<stage>.<field-with-dashes>` (see apps/octometric/stage_options.hpp).
#include "curvature/estimate_curvatures.hpp"
#include "hexmesh/options.hpp"
#include "metric/options.hpp"
#include "octree/options.hpp"
#include "sizing/options.hpp"
#include "skeleton/options.hpp"
#include "surface/options.hpp"
#include "tetmesh/options.hpp"

namespace octometric::pipeline {

struct PipelineOptions {
  surface::Options surface;
  curvature::Options curvature;
  octree::Options octree;
  skeleton::Options skeleton;
  sizing::Options sizing;
  metric::Options metric;
  hexmesh::Options hex;
  tetmesh::Options tet;
  int threads = 0;  ///< 0: OpenMP default

  void validate() const {
    surface.validate();
    curvature.validate();
    octree.validate();
    skeleton.validate();
    sizing.validate();
    metric.validate();
    hex.validate();
    tet.validate();
  }
};

}  // namespace octometric::pipeline
