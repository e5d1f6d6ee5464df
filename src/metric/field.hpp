#pragma once
// MetricField: the product's output — the octree and one metric per leaf — with point
// queries and a binary file format (.omf).
//
// Queries (const, thread-safe):
//  - metric_at(p, cell): the metric of the leaf containing p (Tchon: constant per cell),
//    located through a coarse uniform index (octree::LeafLocator);
//  - metric_at(p, log_euclidean): trilinear in the leaf of log M at its 8 corners, a
//    corner's log M being the mean over the leaves that touch it — or, for a corner
//    inside a face or edge of a larger leaf (hanging), that leaf's interpolation there —
//    then exp: continuous across leaves, 2:1 faces included, and SPD by construction. A
//    corner touching the solid averages the solid's leaves only (exterior leaves, known
//    by their provenance, would pull the surface's sizes towards h_inf); an exterior leaf
//    on whose faces or edges smaller leaves have such corners is interpolated over its
//    2×2×2 virtual children with those corners as nodes, so the field is continuous
//    everywhere and the solid keeps its own values; the corner table is built on first use;
//  - size_at(p, ...): the smallest of the three sizes there (the isotropic size a
//    simplex mesher would use);
//  - provenance_at(p): which source set the size of the leaf containing p
//    (metric/provenance.hpp; exterior outside the root, unknown for a version-1 file);
//  - batch versions over many points, in parallel;
//  - points outside the root (or NaN) get I / h_inf².
//
// scaled_lengths(s) is the field s² M (every metric length × s, every size / s, h_inf
// too), its scale() the product of the factors applied since the metric stage built it
// (1 unscaled): hex.target-elements scales the field this way (doc/hexmesh.md).
//
// File: "OMFIELD\0", u32 version (3), u32 0, f64 origin x y z, f64 root size, f64 h_inf,
// u64 leaf count n, n × (u32 x, u32 y, u32 z, u32 level), n × 6 f64 (the packed metric),
// n × u8 provenance, f64 scale, u64 FNV-1a digest of every preceding byte; little-endian.
// Version 2 (no scale) and version 1 (no provenance either) are still read, scale 1 and
// provenance unknown. load() refuses a wrong magic, an unknown version, a size that
// does not match n, a digest mismatch, a scale that is not finite and positive or an
// invalid tree, with BadInput naming the file.
#include <filesystem>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include "metric/provenance.hpp"
#include "metric/tensor.hpp"
#include "octree/frame.hpp"
#include "octree/leaf_locator.hpp"
#include "octree/linear_octree.hpp"

namespace octometric::metric {

enum class Interpolation { cell, log_euclidean };

class MetricField {
 public:
  /// `provenance`: one per leaf, or empty (all unknown).
  MetricField(octree::Frame frame, octree::LinearOctree tree, std::vector<Metric> metrics,
              double h_inf, std::vector<Provenance> provenance = {}, double scale = 1);
  MetricField(MetricField&&) noexcept;
  ~MetricField();

  const octree::Frame& frame() const { return frame_; }
  const octree::LinearOctree& tree() const { return tree_; }
  const std::vector<Metric>& metrics() const { return metrics_; }
  double h_inf() const { return h_inf_; }
  const std::vector<Provenance>& provenance() const { return provenance_; }
  /// The factor s of the metric lengths relative to the metric stage's field (1 unless
  /// scaled_lengths made this field).
  double scale() const { return scale_; }

  /// A copy with every metric s² M (s > 0; h_inf / s) and scale() × s. Its log-Euclidean
  /// corner values are these plus 2 ln s · I, so both interpolations answer s² times
  /// this field's. Throws InternalError for s not finite and positive.
  MetricField scaled_lengths(double s) const;

  Metric metric_at(const Vec3& p, Interpolation how = Interpolation::cell) const;
  double size_at(const Vec3& p, Interpolation how = Interpolation::cell) const;
  Provenance provenance_at(const Vec3& p) const;
  void metrics_at(std::span<const Vec3> points, std::span<Metric> out,
                  Interpolation how = Interpolation::cell) const;
  /// metrics_at for points that move a little between calls (a mesh being relocated):
  /// `leaf_hint[i]` is the leaf point i was found in last time (or −1). While the point is
  /// still inside that leaf the leaf search is skipped; otherwise it is searched and the
  /// hint updated. The same metrics as metrics_at, bit for bit.
  void metrics_at(std::span<const Vec3> points, std::span<Metric> out, Interpolation how,
                  std::span<Index> leaf_hint) const;

  /// Written atomically (temporary file renamed into place).
  void save(const std::filesystem::path& path) const;
  static MetricField load(const std::filesystem::path& path);

 private:
  struct Corners;
  const Corners& corners() const;
  /// The metric at p inside `leaf` (p's index coordinates within it).
  Metric metric_in_leaf(const Vec3& p, Index leaf, Interpolation how) const;

  octree::Frame frame_;
  octree::LinearOctree tree_;
  octree::LeafLocator locator_;  ///< over tree_'s leaves
  std::vector<Metric> metrics_;
  std::vector<Provenance> provenance_;  ///< per leaf (unknown when not recorded)
  double h_inf_;
  double scale_;
  Metric outside_;
  mutable std::unique_ptr<Corners> corners_;
  mutable std::unique_ptr<std::once_flag> corners_once_;
};

}  // namespace octometric::metric
