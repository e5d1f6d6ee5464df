#pragma once
// The Cartesian overlay grid of Tchon §5 (100 × 100 × 100 hexes over the water jacket's
// bounding box), the starting mesh of the relocation.
#include <array>
#include <vector>

#include "hexmesh/hex_mesh.hpp"
#include "metric/field.hpp"

namespace octometric::hexmesh {

/// nx × ny × nz hexes over `box`: (nx+1)(ny+1)(nz+1) vertices, vertex (i, j, k) at id
/// i + (nx+1)(j + (ny+1)k) and hex (i, j, k) at i + nx(j + ny·k) (x fastest). Coordinates
/// (1 − t)·min + t·max with t = i / nx, so the box faces hold exactly box.min / box.max;
/// positively oriented hexes in VTK order, level 0, on_box bits for the 6 faces, mesh.box
/// = box. O(#V). Throws BadOption for a count < 1, BadInput for an empty, flat or
/// non-finite box, ResourceLimit when the vertex count would not fit an Index.
HexMesh overlay_grid(const Box3& box, Index nx, Index ny, Index nz);
/// n × n × n hexes.
HexMesh overlay_grid(const Box3& box, Index n);

/// `solid` padded on every side by `margin_cells` cells of the n-per-axis grid over the
/// result, so that the solid spans exactly n − 2·margin_cells cells along each axis
/// (cells stay n per axis; spacing extent_a / (n − 2·margin_cells)). Throws BadOption
/// unless 0 ≤ 2·margin_cells < n, BadInput for an empty or non-finite box.
Box3 padded_box(const Box3& solid, Index n, double margin_cells);
/// The same with n_a cells along each axis a.
Box3 padded_box(const Box3& solid, const std::array<Index, 3>& n, double margin_cells);

/// Cells per axis that the field asks for over `solid`: along each axis a, the metric
/// length L = ∫ sqrt(e_aᵀ M e_a) dt of lines through the box on a lines × lines lattice
/// of the other two axes (exact for the cell-constant metric: the line is walked leaf by
/// leaf), and n_a = ⌈quantile of L over the lattice⌉ + 2·margin_cells — after Eq. 5
/// equidistributes each grid line, a line whose length is that quantile gets edges of
/// metric length 1, the denser ones longer, the sparser ones shorter. Clamped to
/// [2·margin_cells + 2, max_cells]. O(3 · lines² · leaves crossed per line).
std::array<Index, 3> grid_cells_from_field(const metric::MetricField& field, const Box3& solid,
                                           double quantile, double margin_cells, Index max_cells,
                                           Index lines = 64);

/// The quantile of its edges' metric lengths that resized_axes brings to √2 on each axis.
inline constexpr double kAxisLengthQuantile = 0.95;

/// Cells per axis re-sized from a relocated grid's edges: along each axis a with edges
/// in `lengths[a]` (the metric lengths of the inside hexes' edges along a), the solid's
/// span gets (cells_a − 2·margin_cells) × q_a / √2 cells, q_a the kAxisLengthQuantile of
/// those lengths, so that about 5 % of them come out above √2 if the edges scale with the
/// spacing; an axis without edges keeps its cells. Rounded, clamped as
/// grid_cells_from_field.
std::array<Index, 3> resized_axes(const std::array<Index, 3>& cells,
                                  const std::array<std::vector<double>, 3>& lengths,
                                  double margin_cells, Index max_cells);

/// The quantile of the lines' metric lengths along each axis that grid_cells_from_field
/// rounds up (before the margin and the clamp). Throws as grid_cells_from_field.
std::array<double, 3> grid_line_lengths(const metric::MetricField& field, const Box3& solid,
                                        double quantile, Index lines = 64);

}  // namespace octometric::hexmesh
