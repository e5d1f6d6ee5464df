#pragma once
// The metric stage (Tchon §4.2, Eqs. 3–4; doc/design.md §5–§7):
//  1. boundary metrics: at each boundary leaf, the surface point closest to its centre
//     gives n and the curvature tensor (interpolated from the triangle's corners), so
//     M = R diag(h_τ⁻², h_κ1⁻², h_κ2⁻²) Rᵀ, R = (n t1 t2), h_τ = τ / c_τ, h_κ = θ / |κ|,
//     each clamped to [h_min, h_max];
//  2. diffusion into the interior leaves (Eq. 4), the boundary leaves as Dirichlet
//     values: the six components (euclidean) or the six components of log M
//     (log-euclidean), one Laplacian, one factorisation, six right-hand sides;
//  3. exterior leaves: I / h_inf²;
//  4. other size sources (src/sizing: Zhu's size functions, Quadros's source points), each
//     an isotropic size per leaf, intersected with the metric: M ∩ I/s² keeps M's axes
//     and takes min(h_k, s) as its sizes (for an isotropic M, the minimum of the sizes);
//  5. gradation (beyond the paper, when metric.gradation = r > 0): along each of its own
//     principal axes e, no leaf may ask for a size larger than a face neighbour's size
//     along e plus r·l (l the distance between their centres) — sizes shrink, axes stay,
//     so the anisotropy's orientation is kept. One front from the smallest sizes out (a
//     priority queue on the smallest size), a leaf re-entering it only when it shrank.
// Provenance (metric/provenance.hpp), per leaf, of its smallest size: at a boundary leaf,
// thickness or curvature, whichever of h_τ and h_κ1 is smaller; an interior leaf takes
// the label of the nearest boundary leaf (breadth-first over the cell graph, ties to the
// lower leaf id), whose value its diffused metric carries; a smallest size at h_min or
// h_max is clamp; a source that lowers it gives its own label; gradation, when its front
// lowers it; exterior leaves are exterior (graded or not).
// Deterministic: the result does not depend on thread count or triangle order.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "curvature/vertex_curvature.hpp"
#include "metric/options.hpp"
#include "metric/provenance.hpp"
#include "metric/tensor.hpp"
#include "octree/build_octree.hpp"
#include "skeleton/cell_graph.hpp"
#include "skeleton/laplacian.hpp"
#include "spatial/triangle_bvh.hpp"
#include "surface/triangle_mesh.hpp"

namespace octometric::metric {

/// The surface as the metric stage reads it: the triangles (the BVH's mesh) and the
/// curvature per vertex of the patch-split mesh (same triangle order).
struct SurfaceGeometry {
  const spatial::TriangleBVH& bvh;
  const surface::TriangleMesh& split;
  const curvature::VertexCurvature& curvature;
};

struct MetricReport {
  Index boundary = 0, interior = 0, exterior = 0;
  Index spd_violations = 0;      ///< diffused metrics that came out not SPD (then repaired)
  Index graded = 0;              ///< leaves whose metric gradation changed
  Index lowered_by_sources = 0;  ///< leaves whose smallest size a size source lowered
  std::array<Index, kProvenanceCount> provenance{};  ///< leaves per label
  double h_inf = 0;
  skeleton::SolveReport solve;  ///< the worst of the six solves
  double boundary_s = 0, diffusion_s = 0, gradation_s = 0;
};

/// The surface's frame at the point closest to `p`: unit normal n (interpolated from
/// the triangle's corner normals), principal curvatures κ1 (larger |κ|), κ2 and their
/// directions t1, t2 = n × t1 — the corners' curvature tensors κ1 t1t1ᵀ + κ2 t2t2ᵀ
/// interpolated and restricted to the plane orthogonal to n, so (n, t1, t2) is
/// orthonormal to rounding.
struct SurfaceFrame {
  Vec3 point, n, t1, t2;
  double k1 = 0, k2 = 0;
};
SurfaceFrame surface_frame(const SurfaceGeometry& surface, const Vec3& p);

/// Eq. 3: R diag(h_τ⁻², h_κ1⁻², h_κ2⁻²) Rᵀ with R = (n t1 t2), h_τ = τ / c_τ,
/// h_κ = θ / |κ| (h_max for κ = 0), each clamped to [h_min, h_max].
Metric boundary_metric(const SurfaceFrame& frame, double tau, const Options& options, double h_min,
                       double h_max);

/// Diffusion (Eq. 4) in place: the metrics of the solid's leaves that are not `fixed`
/// (per leaf) become the solution of the face-neighbour Laplacian with the fixed ones as
/// Dirichlet values, component by component or in log space. Exterior leaves are left
/// as they are and take no part. Returns the number of results that were not SPD
/// (repaired by clamping their sizes to [h_min, h_max]).
Index diffuse_metrics(const octree::Octree& octree, const skeleton::CellGraph& graph,
                      std::vector<Metric>& metrics, const std::vector<char>& fixed,
                      Diffusion diffusion, double tolerance, double h_min, double h_max,
                      skeleton::SolveReport& worst);

/// An isotropic size field from another source (src/sizing): one size per leaf, +∞ where
/// it asks for nothing; only the solid's leaves are read.
struct SizeSource {
  Provenance provenance = Provenance::unknown;
  std::vector<double> size;
};

/// Per-leaf metrics of `octree` from the thickness per leaf (skeleton stage). `graph`, the
/// skeleton stage's cell graph of the same tree, saves building it again (null: built).
/// `sources` are intersected before gradation; `provenance`, when given, receives the
/// label of each leaf.
std::vector<Metric> build_metric(const octree::Octree& octree, const SurfaceGeometry& surface,
                                 const std::vector<double>& thickness, const Options& options,
                                 MetricReport& report, const skeleton::CellGraph* graph = nullptr,
                                 std::span<const SizeSource> sources = {},
                                 std::vector<Provenance>* provenance = nullptr);

/// What the gradation front did: leaves changed, leaves taken off the queue, neighbour
/// tests and shrunk metrics (updates).
struct GradationReport {
  Index changed = 0;
  std::int64_t pops = 0, tests = 0, updates = 0;
};

/// Slack of the gradation bound, relative: a size above its bound by less than this
/// fraction is left as it is (rounding-level corrections do not travel through the tree).
inline constexpr double kGradationSlack = 1e-9;

/// The gradation step alone (in place): afterwards every leaf j and face neighbour i
/// satisfy h_j(e) ≤ (h_i(e) + rate · |c_j − c_i|)(1 + kGradationSlack) along each principal
/// axis e of M_j, h(e) = (eᵀ M e)^(-1/2). Returns the number of leaves changed. Exposed
/// for tests and benchmarks. `smallest_lowered`, when given, flags per leaf whether its
/// smallest size went down.
Index apply_gradation(const octree::Octree& octree, std::vector<Metric>& metrics, double rate,
                      GradationReport* report = nullptr,
                      std::vector<char>* smallest_lowered = nullptr);

}  // namespace octometric::metric
