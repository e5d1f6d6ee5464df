#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "octree/frame.hpp"

using namespace octometric;
using namespace octometric::octree;

namespace {

Box3 box(const Vec3& lo, const Vec3& hi) {
  Box3 b;
  b.extend(lo);
  b.extend(hi);
  return b;
}

}  // namespace

TEST_CASE("frame: around centres a padded cube on the largest extent") {
  const Box3 b = box(Vec3(1, 2, 3), Vec3(5, 3, 4));  // extents 4, 1, 1
  const Frame f = Frame::around(b, 0.25);
  CHECK(f.root_size == Approx(4 * 1.5));
  const Vec3 centre = f.origin + Vec3::Constant(0.5 * f.root_size);
  CHECK((centre - b.center()).norm() == Approx(0).margin(1e-12));
  CHECK(f.origin.x() == Approx(0));
  CHECK(f.unit() == Approx(6.0 / kRootLength));
  CHECK(f.cell_size(0) == Approx(6));
  CHECK(f.cell_size(3) == Approx(0.75));
  // the box is inside the root with the padding on the long axis
  const Box3 root = f.cell_box(Octant{});
  CHECK((root.min.array() < b.min.array()).all());
  CHECK((root.max.array() > b.max.array()).all());
  CHECK(b.min.x() - root.min.x() == Approx(1));
  CHECK(Frame::around(b, 0).root_size == Approx(4));
}

TEST_CASE("frame: around refuses empty, zero-size and non-finite boxes") {
  CHECK_THROWS_AS(Frame::around(Box3{}, 0.1), BadInput);
  CHECK_THROWS_AS(Frame::around(box(Vec3(1, 1, 1), Vec3(1, 1, 1)), 0.1), BadInput);
  const double inf = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(Frame::around(box(Vec3(0, 0, 0), Vec3(inf, 1, 1)), 0.1), BadInput);
  CHECK_THROWS_AS(Frame::around(box(Vec3(0, 0, 0), Vec3(1, 1, 1)), -0.1), BadOption);
  CHECK_THROWS_AS(Frame::around(box(Vec3(0, 0, 0), Vec3(1, 1, 1)), std::nan("")), BadOption);
  // a flat box (one extent zero) is fine: the cube follows the largest extent
  CHECK(Frame::around(box(Vec3(0, 0, 0), Vec3(2, 1, 0)), 0).root_size == Approx(2));
}

TEST_CASE("frame: cell_box and cell_centre of octants") {
  Frame f;
  f.origin = Vec3(-1, -1, -1);
  f.root_size = 2;
  const Octant o{kRootLength / 2, 0, kRootLength / 4, 2};  // x half, z quarter
  const Box3 b = f.cell_box(o);
  CHECK(b.min.x() == Approx(0));
  CHECK(b.min.y() == Approx(-1));
  CHECK(b.min.z() == Approx(-0.5));
  CHECK(b.max.x() == Approx(0.5));
  CHECK(b.max.y() == Approx(-0.5));
  CHECK(b.max.z() == Approx(0));
  const Vec3 c = f.cell_centre(o);
  CHECK((c - b.center()).norm() == Approx(0).margin(1e-15));
  const Box3 fine = f.cell_box(Octant{kRootLength - 1, 0, 0, kMaxLevel});
  CHECK(fine.max.x() == 1.0);  // the root's far face exactly
  CHECK(fine.extent().x() == Approx(f.unit()));
}

TEST_CASE("frame: to_index floors and rejects points outside the root") {
  Frame f;
  f.origin = Vec3(0, 0, 0);
  f.root_size = double(kRootLength);  // unit 1: index = floor(world)
  std::uint32_t x = 7, y = 7, z = 7;
  REQUIRE(f.to_index(Vec3(0, 0, 0), x, y, z));
  CHECK((x == 0 && y == 0 && z == 0));
  REQUIRE(f.to_index(Vec3(2.9, 100.5, 3), x, y, z));
  CHECK((x == 2 && y == 100 && z == 3));
  const double top = double(kRootLength);
  REQUIRE(f.to_index(Vec3(top - 0.5, 0, 0), x, y, z));
  CHECK(x == kRootLength - 1);
  x = y = z = 7;
  CHECK_FALSE(f.to_index(Vec3(top, 0, 0), x, y, z));
  CHECK_FALSE(f.to_index(Vec3(-0.25, 0, 0), x, y, z));
  CHECK_FALSE(f.to_index(Vec3(0, 0, -1e300), x, y, z));
  CHECK_FALSE(f.to_index(Vec3(0, std::nan(""), 0), x, y, z));
  CHECK((x == 7 && y == 7 && z == 7));  // untouched

  // round trip through cell centres
  const Frame g = Frame::around(box(Vec3(-3, 0, 1), Vec3(2, 1, 2)), 0.1);
  const Octant o{5 * (kRootLength >> 6), 17 * (kRootLength >> 6), 63 * (kRootLength >> 6), 6};
  REQUIRE(g.to_index(g.cell_centre(o), x, y, z));
  CHECK(x / o.length() == 5);
  CHECK(y / o.length() == 17);
  CHECK(z / o.length() == 63);
}

TEST_CASE("frame: level_for_size is the deepest level whose cells are not smaller") {
  Frame f;
  f.root_size = 8;
  CHECK(f.level_for_size(8) == 0);
  CHECK(f.level_for_size(100) == 0);
  CHECK(f.level_for_size(4) == 1);
  CHECK(f.level_for_size(3.9) == 1);
  CHECK(f.level_for_size(4.1) == 0);
  CHECK(f.level_for_size(1) == 3);
  CHECK(f.level_for_size(0.99) == 3);
  CHECK(f.level_for_size(1e-300) == kMaxLevel);
  CHECK(f.level_for_size(0) == kMaxLevel);
  for (int l = 0; l <= kMaxLevel; ++l) {
    CHECK(f.level_for_size(f.cell_size(l)) == l);
    CHECK(f.cell_size(f.level_for_size(0.7 * f.cell_size(l))) >= 0.7 * f.cell_size(l));
  }
}
