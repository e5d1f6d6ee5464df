#pragma once
// Radiation of sizes from source entities (Zhu, Blacker & Smith, "Background overlay grid
// size functions", IMR 2002, §2.1 and §4.2; doc/design.md §6), in closed form and exactly.
//
// §4.2 grows a size s (the source's) towards a point at distance R by a loop: intervals
// [R_n, R_n+1] with sizes S_n at R_n and S_n+1 at R_n+1, starting from R_0 = 0,
// R_1 = S_0 = S_1 = s, then S_n+1 = g S_n, R_n+1 = R_n + S_n+1, and S(R) linear inside the
// interval holding R. By induction R_n = s (1 + g + … + g^(n−1)) and S_n = s g^(n−1) for
// n ≥ 1, so every interval after the first has the slope
//   (S_n+1 − S_n) / (R_n+1 − R_n) = (g − 1) S_n / (g S_n) = 1 − 1/g,
// and the loop is exactly   S(R) = s                       for R ≤ s,
//                           S(R) = s + (1 − 1/g) (R − s)     for R ≥ s
// (GrowthLaw::zhu_loop, the default). The alternative S(R) = s + (g − 1) R
// (GrowthLaw::linear) is the continuum reading of "neighbouring elements differ by the
// factor g": h(R + h) = g h(R) gives dh/dR = g − 1. It grows faster than the loop (slope
// 0.2 against 1/6 for g = 1.2) and has no plateau of width s. tests/sizing/
// test_zhu_sizes.cpp checks Figure 1's analogue with both. Either way the
// size is min(limit, S(R)) and, with several sources, the lowest of them (§4.2, last
// line): the field is the lower envelope over all sources.
//
// Both laws are nondecreasing in s and in R, so min_size(node) grown over the distance
// to a node's box bounds every entity below it: a branch-and-bound over a BVH of the
// entities, started at the cap `limit` (Zhu's "distance limit": farther than that, no
// source needs testing), gives the exact envelope — the same double as a brute-force loop,
// whatever the entity order or thread count (the value is a min, ties do not matter).
#include <array>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "sizing/lattice.hpp"

namespace octometric::sizing {

enum class GrowthLaw {
  linear,    ///< S = s + (g − 1) R
  zhu_loop,  ///< the §4.2 loop exactly: S = s for R ≤ s, s + (1 − 1/g)(R − s) beyond
};
const char* to_string(GrowthLaw law);  ///< "linear", "zhu-loop"
/// Inverse of to_string; throws BadOption naming sizing.growth-law for anything else.
GrowthLaw parse_growth_law(const std::string& text);

struct Radiation {
  double growth = 1.2;  ///< g ≥ 1
  double limit = 1;     ///< size cap (> 0, may be +infinity)
  GrowthLaw law = GrowthLaw::linear;
};

/// The size a source of size s grows to at distance R ≥ 0, not yet capped.
inline double grown_size(double s, double distance, const Radiation& r) {
  if (r.law == GrowthLaw::linear) return s + (r.growth - 1) * distance;
  return distance <= s ? s : s + (1 - 1 / r.growth) * (distance - s);
}

/// A source entity with a constant size: a point, a segment, a triangle or an
/// axis-aligned box (distance 0 inside).
struct SourceEntity {
  enum class Kind : unsigned char { point, segment, triangle, box };
  Kind kind = Kind::point;
  std::array<Vec3, 3> p{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};  ///< box: p[0] min, p[1] max
  double size = 0;

  static SourceEntity point(const Vec3& a, double s) { return {Kind::point, {a, a, a}, s}; }
  static SourceEntity segment(const Vec3& a, const Vec3& b, double s) {
    return {Kind::segment, {a, b, b}, s};
  }
  static SourceEntity triangle(const Vec3& a, const Vec3& b, const Vec3& c, double s) {
    return {Kind::triangle, {a, b, c}, s};
  }
  static SourceEntity box(const Box3& b, double s) { return {Kind::box, {b.min, b.max, b.max}, s}; }
};

/// Euclidean distance from q to the entity (0 inside a box).
double distance_to(const SourceEntity& e, const Vec3& q);
Box3 bounds_of(const SourceEntity& e);

/// The lower envelope of the radiated sizes of a set of entities, queried point by point.
/// Build O(E log E); queries const and thread-safe. Entities with size ≥ limit are dropped
/// (they radiate the limit everywhere); an empty set radiates the limit.
class RadiationField {
 public:
  RadiationField(std::vector<SourceEntity> entities, const Radiation& radiation);

  /// min(limit, min_e grown_size(size_e, distance_to(e, q))).
  double size_at(const Vec3& q) const;
  Index entity_count() const { return Index(entities_.size()); }

 private:
  struct Node {
    Box3 box;
    double min_size = 0;
    Index first = 0;  ///< leaves: first entity; inner: left child (right = first + 1)
    Index count = 0;  ///< leaves: entity count (> 0); inner: 0
  };
  void build(Index node, Index begin, Index end, std::vector<Vec3>& centre, int depth);

  std::vector<SourceEntity> entities_;  ///< in leaf order
  std::vector<Box3> boxes_;             ///< of entities_
  std::vector<Node> nodes_;
  Radiation radiation_;
  double slack_ = 0;  ///< rounding margin of box distances (absolute)
};

/// Per point: the field's size at points[i] where mask is empty or mask[i] != 0, +infinity
/// elsewhere. Parallel over points (OpenMP), deterministic.
std::vector<double> radiate(const RadiationField& field, const std::vector<Vec3>& points,
                            const std::vector<char>& mask = {});
/// Per leaf of the lattice: the field at solid leaves, +infinity at exterior ones.
std::vector<double> radiate(const RadiationField& field, const Lattice& lattice);

/// The same envelope by a loop over every entity (for tests): O(#points · #entities).
std::vector<double> radiate_brute_force(const std::vector<SourceEntity>& entities,
                                        const Radiation& radiation,
                                        const std::vector<Vec3>& points);

}  // namespace octometric::sizing
