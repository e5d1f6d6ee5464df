#pragma once
// The surface stage: weld, clean, orient, check topology, find features and patches.
#include <string>

#include "surface/features.hpp"
#include "surface/options.hpp"
#include "surface/topology.hpp"

namespace octometric::surface {

struct PreparedSurface {
  TriangleMesh mesh;        ///< welded, cleaned, oriented
  TopologyReport topology;  ///< of `mesh`
  /// The file's own defects: topology after an exact-position weld with only collapsed
  /// triangles dropped, before cleaning and orientation (what an independent checker
  /// of the file counts).
  TopologyReport as_read;
  Index unreferenced_vertices = 0;  ///< input vertices no triangle uses
  FeatureEdges features;
  Patches patches;
  Index input_vertices = 0;
  Index input_triangles = 0;
  Index merged_vertices = 0;
  Index removed_degenerate = 0;
  Index removed_duplicate = 0;
  Index flipped_triangles = 0;
};

/// Runs the stage on a mesh just read from `source` (named in error messages).
/// Throws BadInput when no triangle is left after cleanup.
PreparedSurface prepare_surface(const TriangleMesh& input, const Options& options,
                                const std::string& source);

}  // namespace octometric::surface
