#pragma once
// Evening out the springs where Eq. 5's equilibrium would fold hexes (the Picard
// relocation, relocate.hpp). On a grid much coarser or finer than the metric, across
// walls thinner than a cell, the frozen equilibrium of Eq. 5 folds hexes: a positive
// weighted-Laplacian map is not fold-free in 3-D when neighbouring stiffnesses differ by
// large factors. Each vertex carries a blend α_i in [0, 1]; an edge's stiffness is moved
// towards the grid's geometric-mean stiffness by the larger α of its ends. α only grows,
// and only at vertices whose step had to be cut to keep a hex valid, so the modified
// system settles and the iteration converges on it; where no step is ever cut, α = 0 and
// the fixed point is Eq. 5's.
#include <cstdint>
#include <vector>

#include "hexmesh/hex_mesh.hpp"
#include "hexmesh/spring_system.hpp"

namespace octometric::hexmesh {

/// Increment of α for a cut vertex, and the drop of α per ring of neighbours.
inline constexpr double kBlendStep = 0.125;
inline constexpr double kBlendDrop = 0.25;

/// α_i += kBlendStep at every cut vertex below 1; a cut vertex already at 1 (fully evened
/// and still folding) raises its neighbours' α by kBlendStep instead, so the evened region
/// grows until the fold is gone. Then α_i ← max(α_i, max_j α_j − kBlendDrop) over the
/// neighbours j (a falloff over four rings). Independent of the thread count.
void raise_blend(const Adjacency& adj, const std::vector<std::uint8_t>& cut,
                 std::vector<double>& alpha);

/// k'_e = k_e^(1 − a_e) K^(a_e), a_e = max(α_i, α_j) over the edge's ends, K the geometric
/// mean of the positive k_e (summed in edge order); k_e = 0 stays 0.
std::vector<double> blended_stiffness(const Edges& edges, const std::vector<double>& k,
                                      const std::vector<double>& alpha);

}  // namespace octometric::hexmesh
