#pragma once
// Deterministic random numbers and points for tests.
#include <cstdint>
#include <random>

#include "core/types.hpp"
#include "surface/triangle_mesh.hpp"

namespace octometric::testing {

/// Deterministic uniform doubles: the 53 high bits of mt19937_64 (whose output sequence
/// the standard fixes), not std::uniform_real_distribution (implementation-defined).
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1).
  double uniform() { return double(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Each draw in its own statement: argument evaluation order is unspecified in C++, so
  // Vec3(uniform(), uniform(), uniform()) would differ between compilers.
  Vec3 point(double lo, double hi) { return point(Vec3::Constant(lo), Vec3::Constant(hi)); }
  Vec3 point(const Vec3& lo, const Vec3& hi) {
    Vec3 p;
    for (int k = 0; k < 3; ++k) p[k] = uniform(lo[k], hi[k]);
    return p;
  }
  /// Uniform in [0, n) (up to the modulo bias), n > 0.
  Index below(Index n) { return Index(engine_() % std::uint64_t(n)); }
  /// Unit vector, uniform on the sphere (rejection sampling in the unit ball).
  Vec3 direction() {
    for (;;) {
      const Vec3 v = point(-1, 1);
      if (v.squaredNorm() > 1e-4 && v.squaredNorm() <= 1) return v.normalized();
    }
  }

 private:
  std::mt19937_64 engine_;
};

/// A point uniform on a triangle of m chosen uniformly by index (not by area).
inline Vec3 point_on_triangles(Random& rng, const surface::TriangleMesh& m) {
  const Index f = rng.below(m.num_triangles());
  double u = rng.uniform(), v = rng.uniform();
  if (u + v > 1) u = 1 - u, v = 1 - v;
  return m.corner(f, 0) + u * (m.corner(f, 1) - m.corner(f, 0)) +
         v * (m.corner(f, 2) - m.corner(f, 0));
}

}  // namespace octometric::testing
