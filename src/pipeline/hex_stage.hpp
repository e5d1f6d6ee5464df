#pragma once
// The overlay hex stage (Tchon §5; doc/design.md §8): the N³ overlay grid over the
// solid's padded bounding box (or the coarse grid refined to the metric by
// shrink-and-connect and dicing), spring relocation in the metric (Tchon Eq. 5–6), the
// hexes inside the solid, and their quality and metric edge lengths before and after the
// relocation, and how the inside count compares with the hexes the field predicts (and
// with hex.target-elements). Records "hex.*", "timing.hex*_s" and memory.hex_peak_rss_mb.
#include <array>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/summary.hpp"
#include "hexmesh/extract_hexes.hpp"
#include "hexmesh/hex_mesh.hpp"
#include "hexmesh/interior.hpp"
#include "hexmesh/mesh_stats.hpp"
#include "hexmesh/refine.hpp"
#include "hexmesh/relocate.hpp"
#include "metric/field.hpp"
#include "pipeline/pipeline_options.hpp"
#include "spatial/triangle_bvh.hpp"

namespace octometric::pipeline {

/// The hexes the meshed field predicts and, with hex.target-elements, how it was scaled
/// (the driver decides: pipeline/driver.cpp, hexmesh/budget.hpp).
struct HexBudget {
  double predicted = 0;        ///< N* of the field the stage meshes (0: not computed)
  double scale = 1;            ///< its metric lengths × scale relative to the given field
  std::vector<double> scales;  ///< with a target: the scale of each pass run, in order
  std::vector<Index> inside;   ///< with a target: the inside hexes each pass gave
  double seconds = 0;          ///< N* (unless the metric stage's), the passes not kept
};

struct HexStage {
  hexmesh::HexMesh mesh;                 ///< refined (if asked) and relocated
  hexmesh::InteriorHexes inside;         ///< of `mesh`
  std::vector<double> scaled_jacobian;   ///< #H: each hex's smallest corner value
  hexmesh::RefineReport refinement;      ///< empty unless options.refine > 0
  hexmesh::RelocationReport relocation;  ///< history included
  hexmesh::MeshStats before, after;      ///< over the inside hexes, before / after relocation
  hexmesh::HexSubmesh interior_before;   ///< the hexes inside before relocation, unrelocated
  hexmesh::Options options;              ///< as run, recorded with the figures
  HexBudget budget;                      ///< N*, and the scale for hex.target-elements
  std::array<Index, 3> cells{0, 0, 0};   ///< grid cells per axis before refinement
  /// hex.axis-passes: the cells of each pass, the field's first (empty when off)
  std::vector<std::array<Index, 3>> axis_cells;
  Index grid_vertices = 0, grid_hexes = 0;  ///< of the grid before refinement
  double grid_s = 0, axis_s = 0, refine_s = 0, inside_s = 0, stats_s = 0, seconds = 0;
  double peak_rss_mb = 0;  ///< at the end of the stage

  void record(Summary& summary) const;
  void log() const;
};

/// The relocation's nested-start levels (RelocationReport::levels) as a JSON array:
/// cells, solves, linear_iterations, converged, max_relative_move, seconds per lattice.
nlohmann::json relocation_levels_json(const hexmesh::RelocationReport& report);

/// The stage on `field` for the solid whose prepared surface `bvh` holds and whose
/// bounding box is `solid` (the grid covers it padded by options.hex.margin cells).
/// `budget` is recorded with the figures (`field` is already scaled by it).
/// Throws BadOption, ResourceLimit (options.hex.max_hexes) as hexmesh does.
HexStage run_hex_stage(const metric::MetricField& field, const spatial::TriangleBVH& bvh,
                       const Box3& solid, const PipelineOptions& options,
                       const HexBudget& budget = {});

}  // namespace octometric::pipeline
