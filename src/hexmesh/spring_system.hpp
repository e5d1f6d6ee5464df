#pragma once
// The spring system of Tchon Eq. 5–6 on a hex mesh, shared by the relocation solvers
// (hexmesh/relocate.hpp): the vertex adjacency, the axes each vertex may move along
// (box vertices slide on their faces), the edge stiffnesses k_e = l^M_e / |e| and the
// equilibrium residual Σ_j k_ij (x_j − x_i) / Σ_j k_ij.
#include <cstdint>
#include <vector>

#include "hexmesh/hex_mesh.hpp"
#include "metric/field.hpp"

namespace octometric::hexmesh {

/// Vertex → vertex adjacency (CSR): the slots of vertex v are [start[v], start[v + 1]),
/// each with the neighbour and the edge's row in the sorted edge list; each vertex's
/// neighbours ascending (so every sum over them has one order, whatever the threads).
struct Adjacency {
  std::vector<size_t> start;
  std::vector<Index> neighbour;
  std::vector<Index> edge;
};
Adjacency vertex_adjacency(const Edges& edges, Index vertices);

/// Per vertex, bit a set when the vertex may move along axis a (it is on no box face of
/// that axis).
std::vector<std::uint8_t> free_axes_of(const HexMesh& mesh);

/// Edge stiffness k_e = l^M_e / |e| (Tchon Eq. 6 by the trapezoidal rule over
/// `intervals` intervals, M at the ends from `M`, inside from the field), 0 for an edge of
/// zero or non-finite length or metric length. Returns the number of those.
std::int64_t edge_stiffness(const Edges& edges, const std::vector<Vec3>& x,
                            const std::vector<metric::Metric>& M, const metric::MetricField& field,
                            metric::Interpolation how, int intervals,
                            std::vector<double>& stiffness);

/// Per vertex, the mean length of its edges at x (0 for an isolated vertex).
std::vector<double> mean_edge_lengths(const Adjacency& adj, const std::vector<Vec3>& x);

/// The equilibrium residual of Eq. 5 at x: max over the vertices of
/// |P_i Σ_j k_ij (x_j − x_i) / Σ_j k_ij| / mean_length_i, P_i zeroing the axes vertex i
/// may not leave — the move of a Jacobi step with ω = 1, relative to the vertex's edges.
/// Vertices with Σ k = 0 or no edges count 0.
double equilibrium_residual(const Adjacency& adj, const std::vector<double>& stiffness,
                            const std::vector<std::uint8_t>& free_axes,
                            const std::vector<double>& mean_length, const std::vector<Vec3>& x);

}  // namespace octometric::hexmesh
