#include "metric/predicted_elements.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/stopwatch.hpp"

namespace octometric::metric {
namespace {

// Fraction of [0, 1]^k where a·u ≤ t, all a_i > 0: the inclusion–exclusion over the
// cube's corners of the simplex volumes max(t − a·v, 0)^k / (k! Π a_i).
double cube_fraction_positive(const double* a, int k, double t) {
  double sum = 0, total = 0, denominator = 1;
  for (int i = 0; i < k; ++i) {
    total += a[i];
    denominator *= a[i] * double(i + 1);
  }
  if (t <= 0) return 0;
  if (t >= total) return 1;
  const bool mirrored = t > total / 2;  // the smaller side, for fewer cancelling terms
  if (mirrored) t = total - t;
  for (int v = 0; v < (1 << k); ++v) {
    double at = t;
    int bits = 0;
    for (int i = 0; i < k; ++i)
      if (v & (1 << i)) {
        at -= a[i];
        ++bits;
      }
    if (at > 0) sum += (bits % 2 ? -1.0 : 1.0) * std::pow(at, k);
  }
  const double f = std::clamp(sum / denominator, 0.0, 1.0);
  return mirrored ? 1 - f : f;
}

// The triangle's outward normal (not unit; counter-clockwise seen from outside).
Vec3 face_normal(const surface::TriangleMesh& mesh, Index f) {
  return (mesh.corner(f, 1) - mesh.corner(f, 0)).cross(mesh.corner(f, 2) - mesh.corner(f, 0));
}

// Inside the solid: where the closest point is inside its triangle (not on an edge), the
// side of that triangle's plane (exact for a closed oriented surface); else the winding
// number.
bool is_inside(const spatial::TriangleBVH& bvh, const Vec3& p, const spatial::MeshPoint& mp) {
  if (mp.triangle >= 0 && mp.barycentric.minCoeff() > 1e-6) {
    const double side = (p - mp.point).dot(face_normal(bvh.mesh(), mp.triangle));
    if (side != 0) return side < 0;
  }
  return bvh.winding_number(p) > 0.5;
}

// Depth of the halvings of a sub-cube that a feature crosses, and what a feature is: two
// triangles in it whose normals turn by more than 30°.
constexpr int kFeatureDepth = 3;
constexpr double kFeatureCos = 0.866;

// The sub-cube of edge s centred at p meets a triangle turned by more than 30° from f.
bool crosses_feature(const spatial::TriangleBVH& bvh, const Vec3& p, double s, Index f) {
  Box3 box;
  box.min = p - Vec3::Constant(s / 2);
  box.max = p + Vec3::Constant(s / 2);
  const Vec3 n = face_normal(bvh.mesh(), f).normalized();
  for (const Index t : bvh.triangles_overlapping(box))
    if (face_normal(bvh.mesh(), t).normalized().dot(n) < kFeatureCos) return true;
  return false;
}

// The inside fraction of a sub-cube of edge s centred at p: signed distance and inward
// normal from the closest point and the winding number or the triangle's side, then the
// cube's part on the inside of that plane (exact for a planar surface across it); a
// sub-cube that a feature crosses (a box's edge or corner) is halved, down to
// kFeatureDepth, where the tangent plane would be wrong.
double sub_cube_inside(const spatial::TriangleBVH& bvh, const Vec3& p, double s, int depth) {
  const spatial::MeshPoint mp = bvh.closest_point(p);
  const bool inside = is_inside(bvh, p, mp);
  if (mp.distance >= 0.5 * std::sqrt(3.0) * s) return inside ? 1 : 0;
  if (depth < kFeatureDepth && crosses_feature(bvh, p, s, mp.triangle)) {
    double sum = 0;
    for (int k = 0; k < 8; ++k) {
      const Vec3 offset((k & 1) ? 1 : -1, (k & 2) ? 1 : -1, (k & 4) ? 1 : -1);
      sum += sub_cube_inside(bvh, p + offset * (s / 4), s / 2, depth + 1);
    }
    return sum / 8;
  }
  Vec3 inward;
  if (mp.distance > 1e-12 * s) {
    inward = (p - mp.point) / mp.distance;
    if (!inside) inward = -inward;
  } else {  // on the surface: the triangle's normal (counter-clockwise seen from outside)
    inward = -face_normal(bvh.mesh(), mp.triangle);
    if (!(inward.norm() > 0)) return inside ? 1 : 0;
    inward.normalize();
  }
  const double sigma = inside ? mp.distance : -mp.distance;
  // Inside: σ + s (u − ½)·g ≥ 0 over u ∈ [0, 1]³, i.e. (−g)·u ≤ σ / s − ½ Σ g.
  return cube_fraction_below(-inward, sigma / s - 0.5 * inward.sum());
}

// The inside fraction of leaf o (1 / 0 away from the surface, sub-cubes where it cuts).
double leaf_inside(const MetricField& field, const spatial::TriangleBVH& bvh, Index leaf,
                   int samples, bool& cut) {
  const Provenance p = field.provenance()[size_t(leaf)];
  cut = false;
  if (p == Provenance::exterior) return 0;
  const octree::Octant& o = field.tree().leaf(leaf);
  const Box3 box = field.frame().cell_box(o);
  if (!bvh.any_triangle_overlaps(box)) {
    if (p != Provenance::unknown) return 1;
    return bvh.is_inside(field.frame().cell_centre(o)) ? 1 : 0;
  }
  cut = true;
  const Vec3 edge = box.extent() / double(samples);
  double sum = 0;
  for (int k = 0; k < samples; ++k)
    for (int j = 0; j < samples; ++j)
      for (int i = 0; i < samples; ++i) {
        const Vec3 c =
            box.min + Vec3(edge.x() * (i + 0.5), edge.y() * (j + 0.5), edge.z() * (k + 0.5));
        sum += sub_cube_inside(bvh, c, edge.x(), 0);
      }
  return sum / double(samples * samples * samples);
}

}  // namespace

double cube_fraction_below(Vec3 n, double t) {
  for (int i = 0; i < 3; ++i)
    if (n[i] < 0) {  // u_i → 1 − u_i
      t -= n[i];
      n[i] = -n[i];
    }
  const double largest = n.maxCoeff();
  double a[3];
  int k = 0;
  for (int i = 0; i < 3; ++i) {
    if (n[i] >= 1e-4 * largest)
      a[k++] = n[i];
    else
      t -= 0.5 * n[i];  // a negligible tilt: that axis at its middle
  }
  return cube_fraction_positive(a, k, t);
}

// The box's part outside the root counts at I / h_inf²: sqrt(det) = h_inf⁻³.
double metric_volume(const MetricField& field, const Box3& box) {
  const std::ptrdiff_t n = std::ptrdiff_t(field.tree().size());
  std::vector<double> term(size_t(n), 0.0), overlap(size_t(n), 0.0);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    const Box3 cell = field.frame().cell_box(field.tree().leaf(Index(i)));
    double v = 1;
    for (int a = 0; a < 3; ++a)
      v *= std::max(0.0, std::min(cell.max[a], box.max[a]) - std::max(cell.min[a], box.min[a]));
    overlap[size_t(i)] = v;
    term[size_t(i)] = v * std::sqrt(std::max(field.metrics()[size_t(i)].determinant(), 0.0));
  }
  double sum = 0, in_root = 0;
  for (std::ptrdiff_t i = 0; i < n; ++i) {  // in leaf order: the same sum for any threads
    sum += term[size_t(i)];
    in_root += overlap[size_t(i)];
  }
  const double h = field.h_inf();
  return sum + std::max(0.0, box.extent().prod() - in_root) / (h * h * h);
}

PredictedElements predicted_elements(const MetricField& field, const spatial::TriangleBVH& bvh,
                                     int samples) {
  const Stopwatch watch;
  const std::ptrdiff_t n = std::ptrdiff_t(field.tree().size());
  std::vector<double> count(size_t(n), 0.0), volume(size_t(n), 0.0);
  std::vector<char> cut(size_t(n), 0);
  samples = std::max(samples, 1);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    bool is_cut = false;
    const double f = leaf_inside(field, bvh, Index(i), samples, is_cut);
    cut[size_t(i)] = is_cut;
    if (f == 0) continue;
    const double size = field.frame().cell_size(field.tree().leaf(Index(i)).level);
    volume[size_t(i)] = f * size * size * size;
    const double det = field.metrics()[size_t(i)].determinant();
    count[size_t(i)] = volume[size_t(i)] * std::sqrt(std::max(det, 0.0));
  }
  PredictedElements out;
  for (std::ptrdiff_t i = 0; i < n; ++i) {  // in leaf order: the same sum for any threads
    out.count += count[size_t(i)];
    out.volume += volume[size_t(i)];
    out.cut_leaves += cut[size_t(i)];
  }
  out.seconds = watch.seconds();
  return out;
}

}  // namespace octometric::metric
