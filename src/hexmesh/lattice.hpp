#pragma once
// The overlay grid as a lattice, and the coarser lattices of the relocation's nested
// start (relocate.hpp). Eq. 5's stiffness k_ij = l^M_ij / |x_j − x_i| is the metric's
// density along the edge, whatever the edge's length, so the equilibria of a lattice and
// of one with half the cells per axis over the same box sample the same map from index
// space to the box: a coarse equilibrium, interpolated, starts the fine iteration near
// its own.
#include <array>
#include <optional>
#include <vector>

#include "hexmesh/hex_mesh.hpp"

namespace octometric::hexmesh {

using Cells = std::array<Index, 3>;

/// The cells per axis when `mesh` has overlay_grid's topology exactly (vertex (i, j, k)
/// at id i + (nx+1)(j + (ny+1)k), hex (i, j, k) at i + nx(j + ny·k) with its corners in
/// overlay_grid's order, on_box bits of the lattice's faces), else nothing (a refined or
/// diced mesh). O(#V + #H).
std::optional<Cells> lattice_cells(const HexMesh& mesh);

/// The lattices of the nested start, coarsest first, `fine` last: each one ⌈n_a / 2⌉
/// cells per axis of the next, while every axis keeps at least `min_cells` cells, and at
/// most `levels` lattices in all (levels = 0: as many as min_cells allows; 1: `fine`
/// alone).
std::vector<Cells> lattice_levels(const Cells& fine, int levels, Index min_cells);

/// Values on the vertices of a `from` lattice sampled at the vertices of a `to` lattice
/// over the same index box: vertex i of `to` at index-space point i · from_a / to_a,
/// trilinear in the `from` cell around it (exact at shared lattice points).
std::vector<Vec3> resample_lattice(const std::vector<Vec3>& values, const Cells& from,
                                   const Cells& to);
std::vector<double> resample_lattice(const std::vector<double>& values, const Cells& from,
                                     const Cells& to);

/// Sets the box coordinates of the vertices on the box's faces exactly (a sample is a
/// weighted mean, which may miss the face by a rounding).
void snap_to_box(const HexMesh& mesh, std::vector<Vec3>& x);

}  // namespace octometric::hexmesh
