#pragma once
// Conformal all-hex refinement where the metric asks for it (Tchon §5 and doc/design.md
// §8; Tchon, Dompierre & Camarero, "Conformal refinement of all-quadrilateral and
// all-hexahedral meshes according to an anisotropic metric", 11th IMR, 2002):
// `refine` rounds of shrink-and-connect on nested shrink sets, then `dice` splits in 8
// (Options' refinement fields, hexmesh/options.hpp; keys hex.refine, hex.refine-threshold,
// hex.shrink-fraction, hex.dice, hex.max-hexes).
//
// Round r marks the hexes whose longest metric length (hex_metric_lengths) exceeds
// `refine_threshold` and pillows S_r = marked ∩ (the hexes of S_{r−1}, reconnected to their
// copies; every hex for r = 1): one new layer around each connected part of the marked
// region per round, each inside the previous one. Why sets and not single hexes, and why
// nested: pillowing every marked hex on its own would put two layers on each face between
// two marked hexes (7 hexes per hex, pairs of slivers); one layer per connected set is
// the operation's intent (a closed dual sheet around the region) and grows the mesh with
// the region's surface, not its volume. Pillowing never splits the edges of S's surface,
// so a later round would mark the new layer again; pillowing it would stack ever thinner
// layers on the same surface (each a fraction of the last), while restricting S_r to the
// previous cores (pillow()'s closing too may grow S_r only within them) puts each new
// layer inside the last at a thickness set by the core's own edges. The layers stay where
// the metric asks (regions asking for more stay marked for more rounds: graded),
// relocation then moves them where they are needed, and dicing splits everything in 8
// (no hanging nodes at any point). Conformity (topology) is checked after every step
// (InternalError if broken); pillow() leaves no changed hex inverted, and each step's
// report counts inverted hexes anyway.
//
// Cost per round: #V + #H metric queries and a pillow, O(#H log #H); per dice 8× the hexes.
#include <string>
#include <vector>

#include "hexmesh/conformity.hpp"
#include "hexmesh/hex_mesh.hpp"
#include "hexmesh/options.hpp"
#include "metric/field.hpp"

namespace octometric::hexmesh {

struct RefineStep {
  std::string name;  ///< "pillow 1", …, "dice 1", …
  Index hexes_before = 0, hexes_after = 0;
  Index vertices_before = 0, vertices_after = 0;
  Index marked = 0;     ///< pillow: hexes over the threshold
  Index shrink = 0;     ///< pillow: hexes pillowed (marked ∩ previous cores, closed/opened)
  Index closed = 0;     ///< pillow: hexes added by pillow()'s closing
  Index opened = 0;     ///< pillow: hexes taken out by pillow()'s opening
  Index new_hexes = 0;  ///< pillow: layer hexes; dice: 7 per hex
  double seconds = 0;
  ConformityReport conformity;  ///< after the step
};

struct RefineReport {
  std::vector<RefineStep> steps;
  Index hexes_before = 0, hexes_after = 0;
  Index marked = 0;    ///< hexes marked in the first round
  Index pillowed = 0;  ///< layer hexes over all rounds (before dicing)
  Index diced = 0;     ///< dice steps done
  double seconds = 0;
};

/// Per hex (#H): the longest of its 12 edges' metric lengths (Tchon Eq. 6, the two-end
/// trapezoid with M at the vertices) and of its 3 axes (between opposite face centres)
/// measured in M at its centroid; the axes catch size demands strictly inside a coarse
/// hex (a thin part of the solid within one cell of a 5³ grid) that its corners miss.
std::vector<double> hex_metric_lengths(const HexMesh& mesh, const metric::MetricField& field,
                                       metric::Interpolation how);

/// Refines `mesh` in place as described above, with options.refine rounds (0: none),
/// options.refine_threshold, options.shrink_fraction, options.dice splits, metric lookups
/// by options.interpolation; `report` is overwritten. Preconditions: a conformal mesh of
/// positively oriented hexes (an overlay grid, relocated or not). Throws BadOption
/// (options.validate()), ResourceLimit (options.max_hexes), InternalError (a step broke
/// conformity: a bug).
void refine_to_metric(HexMesh& mesh, const metric::MetricField& field, const Options& options,
                      RefineReport& report);

}  // namespace octometric::hexmesh
