// Segment–triangle crossing: through the inside, past an edge, touching an edge, in the
// triangle's plane, stopping short, and against a degenerate triangle.
#include <catch2/catch.hpp>

#include "spatial/segment_triangle.hpp"

using namespace octometric;
using spatial::segment_crosses_triangle;

TEST_CASE("segment_triangle: crossings of the unit right triangle in z = 0") {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  CHECK(segment_crosses_triangle(Vec3(0.2, 0.2, -1), Vec3(0.2, 0.2, 1), a, b, c));
  CHECK(segment_crosses_triangle(Vec3(0.2, 0.2, 1), Vec3(0.3, 0.1, -1), a, b, c));
  CHECK_FALSE(segment_crosses_triangle(Vec3(0.6, 0.6, -1), Vec3(0.6, 0.6, 1), a, b, c));
  CHECK(segment_crosses_triangle(Vec3(0.5, 0.5, -1), Vec3(0.5, 0.5, 1), a, b, c));  // on b c
  CHECK_FALSE(segment_crosses_triangle(Vec3(0.2, 0.2, 0.5), Vec3(0.2, 0.2, 2), a, b, c));
  CHECK(segment_crosses_triangle(Vec3(0.2, 0.2, 0), Vec3(0.2, 0.2, 2), a, b, c));     // ends on it
  CHECK_FALSE(segment_crosses_triangle(Vec3(-1, 0.2, 0), Vec3(2, 0.2, 0), a, b, c));  // in plane
  CHECK_FALSE(segment_crosses_triangle(Vec3(0.2, 0, -1), Vec3(0.2, 0, 1), a, b, Vec3(2, 0, 0)));
}
