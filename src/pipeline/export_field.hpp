#pragma once
// Exports of a metric field for other meshers (doc/design.md §9; doc/exports.md): the field's
// octree leaves cut into tets (octree::tetrahedralise), the field carried on them as
//  - gmsh-pos: NAME.pos, views "size" (SS) and, with tensors, "metric" (TS), constant per
//    leaf, on the Kuhn split (six tets per leaf — conformity does not matter for values
//    constant per leaf — against ~15 per solid leaf for the conforming mesh, ~16 over all leaves;
//    export.gmsh-pos.tets). Still verbose: every tet repeats its 12 coordinates and its value at 4
//    nodes, about 1.1 kB per tet with both views;
//  - gmsh-msh: NAME.msh (MSH 4.1), $NodeData "size" (view 0) and, with tensors, "metric"
//    (9 components);
//  - mmg:      NAME.mesh + NAME.sol (Medit; type 3 tensors, or type 1 sizes);
//  - tetgen:   NAME.b.node, NAME.b.ele, NAME.b.mtr (sizes).
// Per-tet values are the metric of the tet's leaf (Tchon: constant per cell). Per-node
// values, by default (NodeValues::kept_leaves), the log-Euclidean mean of the metrics of
// the kept leaves around the node (exp of the mean log M; a leaf's centre gets its own
// metric). NodeValues::log_euclidean takes the field's interpolation instead
// (MetricField::metrics_at, Interpolation::log_euclidean), whose corner values average in
// every leaf at the corner, exterior ones too: at the surface this pulls the size toward
// h_inf (torus case: h_min 0.39 in the boundary leaves, 0.67–1.1 interpolated on the
// surface), and a Gmsh mesh sized by it comes out about 1.45× too coarse there. The size is the
// metric's smallest size h_min. Only the nodes used by the kept tets are written, renumbered in
// order. Records export.tets, export.nodes, export.leaves and, per format, export.<format>.bytes
// (all its files) and export.<format>.seconds (writing them).
#include <filesystem>
#include <string>
#include <vector>

#include "core/output_files.hpp"
#include "core/summary.hpp"
#include "metric/field.hpp"

namespace octometric::pipeline {

struct ExportOptions {
  enum class Leaves {
    solid,  ///< leaves not outside the solid (see solid_leaves)
    all,    ///< every leaf: exterior ones carry I / h_inf²
  };

  enum class NodeValues {
    kept_leaves,    ///< log-Euclidean mean over the kept leaves around the node
    log_euclidean,  ///< MetricField::metric_at(node, Interpolation::log_euclidean)
  };

  bool gmsh_pos = true;
  bool gmsh_msh = true;
  bool mmg = true;
  bool tetgen = true;
  Leaves leaves = Leaves::solid;
  NodeValues node_values = NodeValues::kept_leaves;
  bool tensor = true;          ///< false: sizes only (no TS view, no "metric" data, .sol type 1)
  std::string name = "field";  ///< base name of the files

  /// At least one format; a name that is a plain file name (no '/', not "." or "..").
  /// Throws BadOption.
  void validate() const;
  /// Sets the four format flags from a comma-separated list of "gmsh-pos", "gmsh-msh",
  /// "mmg", "tetgen" (or "all"); BadOption naming an unknown entry or an empty list.
  void set_formats(const std::string& list);
};

/// Per leaf, 1 unless the leaf is outside the solid: its recorded provenance is exterior,
/// or, where no provenance is recorded, its metric is exactly I / h_inf² (the value
/// build_metric gives exterior leaves; with gradation on, exterior leaves the gradation
/// lowered near the surface count as solid — a superset, harmless for a background mesh).
std::vector<char> solid_leaves(const metric::MetricField& field);

/// Writes the chosen formats into `out_dir` (created if missing). Every file is written
/// atomically; on an error the files this call wrote are removed (and the folders it
/// created), so nothing partial is left. Throws BadOption (options), octometric::Error
/// (cannot write), InternalError (no leaf kept).
void export_field(const metric::MetricField& field, const std::filesystem::path& out_dir,
                  const ExportOptions& options, Summary& summary);

/// The same into an output folder of a run: its files are registered in `out`, so they
/// are kept or removed with the run's other files.
void export_into(const metric::MetricField& field, OutputDirectory& out,
                 const ExportOptions& options, Summary& summary);

}  // namespace octometric::pipeline
