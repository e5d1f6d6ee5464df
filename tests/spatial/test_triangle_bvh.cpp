#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <numeric>
#include <vector>

#include "core/error.hpp"
#include "random_points.hpp"
#include "shapes/shapes.hpp"
#include "spatial/triangle_box_overlap.hpp"
#include "spatial/triangle_bvh.hpp"

using namespace octometric;
using spatial::TriangleBVH;
using testing::Random;

namespace {

Box3 triangle_bounds(const surface::TriangleMesh& m, Index f) {
  Box3 b;
  for (int c = 0; c < 3; ++c) b.extend(m.corner(f, c));
  return b;
}

bool closed_overlap(const Box3& a, const Box3& b) {
  return (a.min.array() <= b.max.array()).all() && (b.min.array() <= a.max.array()).all();
}

std::vector<Index> brute_force_overlapping(const surface::TriangleMesh& m, const Box3& box) {
  std::vector<Index> ids;
  for (Index f = 0; f < m.num_triangles(); ++f)
    if (spatial::triangle_box_overlap(m.corner(f, 0), m.corner(f, 1), m.corner(f, 2), box))
      ids.push_back(f);
  return ids;
}

std::vector<Index> brute_force_bounds_overlapping(const surface::TriangleMesh& m, const Box3& box) {
  std::vector<Index> ids;
  for (Index f = 0; f < m.num_triangles(); ++f)
    if (closed_overlap(triangle_bounds(m, f), box)) ids.push_back(f);
  return ids;
}

// Random triangle soup in [-1, 1]^3, some degenerate, some duplicated.
surface::TriangleMesh random_soup(Random& rng, Index n) {
  surface::TriangleMesh m;
  m.V.resize(3 * Eigen::Index(n), 3);
  m.F.resize(n, 3);
  for (Index f = 0; f < n; ++f) {
    const Vec3 centre = rng.point(-1, 1);
    const double size = std::pow(10.0, rng.uniform(-2.5, -0.5));
    Vec3 a = centre + size * rng.point(-1, 1), b = centre + size * rng.point(-1, 1),
         c = centre + size * rng.point(-1, 1);
    if (f % 17 == 0) c = b;
    if (f % 19 == 0) c = 0.5 * (a + b);
    if (f > 0 && f % 29 == 0) {
      a = m.V.row(3 * (f - 1));
      b = m.V.row(3 * (f - 1) + 1);
      c = m.V.row(3 * (f - 1) + 2);
    }
    m.V.row(3 * f) = a;
    m.V.row(3 * f + 1) = b;
    m.V.row(3 * f + 2) = c;
    m.F.row(f) << 3 * f, 3 * f + 1, 3 * f + 2;
  }
  return m;
}

// A random box whose size is a random fraction (10^-3 .. 1) of the mesh bounds.
Box3 random_box(Random& rng, const Box3& bounds) {
  const double fraction = std::pow(10.0, rng.uniform(-3, 0));
  Box3 q;
  const Vec3 e = bounds.extent();
  for (int k = 0; k < 3; ++k) {
    const double size = fraction * e[k] * rng.uniform(0.3, 1.0);
    q.min[k] = bounds.min[k] - 0.1 * e[k] + rng.uniform() * 1.2 * e[k];
    q.max[k] = q.min[k] + size;
  }
  return q;
}

// Checks the structural invariants and returns the depth.
int check_invariants(const TriangleBVH& bvh, const surface::TriangleMesh& m) {
  const auto nodes = bvh.nodes();
  const auto order = bvh.leaf_order();
  REQUIRE(order.size() == size_t(m.num_triangles()));
  std::vector<Index> sorted(order.begin(), order.end());
  std::sort(sorted.begin(), sorted.end());
  for (Index i = 0; i < m.num_triangles(); ++i) REQUIRE(sorted[i] == i);  // a permutation

  std::vector<Index> covered(order.size(), 0);
  int max_depth = 0;
  struct Item {
    Index node;
    int depth;
  };
  std::vector<Item> stack = {{0, 0}};
  std::vector<char> seen(nodes.size(), 0);
  while (!stack.empty()) {
    const auto [i, depth] = stack.back();
    stack.pop_back();
    REQUIRE(i >= 0);
    REQUIRE(size_t(i) < nodes.size());
    REQUIRE(!seen[i]);
    seen[i] = 1;
    max_depth = std::max(max_depth, depth);
    const auto& n = nodes[i];
    Box3 exact;
    Vec3 area_normal = Vec3::Zero();
    if (n.count > 0) {
      REQUIRE(n.count <= 8);
      if (m.num_triangles() >= 8) REQUIRE(n.count >= 4);
      for (Index k = n.first; k < n.first + n.count; ++k) {
        ++covered[k];
        if (k > n.first) REQUIRE(order[k] > order[k - 1]);  // ascending ids in a leaf
      }
    } else {
      REQUIRE(n.first > i);
      stack.push_back({n.first, depth + 1});
      stack.push_back({n.first + 1, depth + 1});
    }
    // Box = exact bounds of the subtree's triangles; radius bounds their distance to the
    // centre; area normal = sum over the subtree.
    std::vector<Item> sub = {{i, 0}};
    double max_distance = 0;
    while (!sub.empty()) {
      const auto& s = nodes[sub.back().node];
      sub.pop_back();
      if (s.count > 0) {
        for (Index k = s.first; k < s.first + s.count; ++k) {
          const Index f = order[k];
          exact.extend(triangle_bounds(m, f));
          for (int c = 0; c < 3; ++c)
            max_distance = std::max(max_distance, (m.corner(f, c) - n.centre).norm());
          area_normal +=
              0.5 * (m.corner(f, 1) - m.corner(f, 0)).cross(m.corner(f, 2) - m.corner(f, 0));
        }
      } else {
        sub.push_back({s.first, 0});
        sub.push_back({s.first + 1, 0});
      }
    }
    REQUIRE(n.box.min == exact.min);
    REQUIRE(n.box.max == exact.max);
    REQUIRE(max_distance <= n.radius * (1 + 1e-12));
    REQUIRE((n.area_normal - area_normal).norm() <= 1e-12 * (1 + area_normal.norm()));
  }
  for (const Index c : covered) REQUIRE(c == 1);  // leaves partition the order
  for (const char s : seen) REQUIRE(s);           // no orphan nodes
  return max_depth;
}

}  // namespace

TEST_CASE("TriangleBVH: structure invariants") {
  Random rng(41);
  std::vector<surface::TriangleMesh> meshes = {shapes::icosphere(1, 3),
                                               shapes::torus(3, 1, 40, 20),
                                               shapes::box(Vec3(0, 0, 0), Vec3(1, 2, 3), 4),
                                               random_soup(rng, 1001),
                                               random_soup(rng, 5),
                                               random_soup(rng, 9)};
  // All centroids equal: the split falls back on the id tie-break.
  surface::TriangleMesh same;
  same.V = Points::Zero(3, 3);
  same.V.row(1) << 1, 0, 0;
  same.V.row(2) << 0, 1, 0;
  same.F = Triangles::Zero(100, 3);
  for (Index f = 0; f < 100; ++f) same.F.row(f) << 0, 1, 2;
  meshes.push_back(same);
  for (const auto& m : meshes) {
    const TriangleBVH bvh(m);
    const int depth = check_invariants(bvh, m);
    const double leaves = std::max(1.0, double(m.num_triangles()) / 4);
    CHECK(depth <= int(std::ceil(std::log2(leaves))) + 1);  // balanced
    CHECK(bvh.bounds().min == bounding_box(m.V).min);
    CHECK(bvh.bounds().max == bounding_box(m.V).max);
  }
}

TEST_CASE("TriangleBVH: empty mesh and default-constructed") {
  const surface::TriangleMesh empty;
  const TriangleBVH bvh(empty);
  Box3 everything;
  everything.min = Vec3::Constant(-1e300);
  everything.max = Vec3::Constant(1e300);
  CHECK(bvh.bounds().empty());
  CHECK(bvh.nodes().empty());
  CHECK(bvh.triangles_overlapping(everything).empty());
  CHECK(bvh.triangles_with_bounds_overlapping(everything).empty());
  CHECK_FALSE(bvh.any_triangle_overlaps(everything));
  CHECK(bvh.winding_number(Vec3::Zero()) == 0.0);
  CHECK_FALSE(bvh.is_inside(Vec3::Zero()));
  const TriangleBVH none;
  CHECK(none.closest_point(Vec3::Zero()).triangle == -1);
  CHECK(none.triangles_overlapping(everything).empty());
}

TEST_CASE("TriangleBVH: refuses non-finite coordinates and bad indices") {
  auto m = shapes::icosphere(1, 1);
  m.V(3, 1) = std::nan("");
  CHECK_THROWS_AS(TriangleBVH(m), BadInput);
  auto n = shapes::icosphere(1, 1);
  n.F(7, 2) = n.num_vertices();
  CHECK_THROWS_AS(TriangleBVH(n), BadInput);
  n.F(7, 2) = -1;
  CHECK_THROWS_AS(TriangleBVH(n), BadInput);
}

TEST_CASE("TriangleBVH: deterministic build, independent of triangle order") {
  Random rng(42);
  const auto m = shapes::torus(3, 1, 30, 16);
  const TriangleBVH a(m), b(m);
  REQUIRE(a.nodes().size() == b.nodes().size());
  for (size_t i = 0; i < a.nodes().size(); ++i) {
    const auto &x = a.nodes()[i], &y = b.nodes()[i];
    REQUIRE(x.first == y.first);
    REQUIRE(x.count == y.count);
    REQUIRE(x.box.min == y.box.min);
    REQUIRE(x.box.max == y.box.max);
    REQUIRE(x.area_normal == y.area_normal);
    REQUIRE(x.centre == y.centre);
    REQUIRE(x.radius == y.radius);
  }
  REQUIRE(std::equal(a.leaf_order().begin(), a.leaf_order().end(), b.leaf_order().begin()));

  // The same triangles in a shuffled order: answers map through the permutation.
  std::vector<Index> perm(size_t(m.num_triangles()));  // new id -> old id
  std::iota(perm.begin(), perm.end(), 0);
  for (size_t i = perm.size() - 1; i > 0; --i)
    std::swap(perm[i], perm[size_t(rng.below(Index(i + 1)))]);
  surface::TriangleMesh shuffled = m;
  for (size_t j = 0; j < perm.size(); ++j) shuffled.F.row(Index(j)) = m.F.row(perm[j]);
  const TriangleBVH c(shuffled);
  const Box3 bounds = a.bounds();
  for (int t = 0; t < 500; ++t) {
    const Box3 q = random_box(rng, bounds);
    std::vector<Index> mapped;
    for (const Index f : c.triangles_overlapping(q)) mapped.push_back(perm[f]);
    std::sort(mapped.begin(), mapped.end());
    REQUIRE(mapped == a.triangles_overlapping(q));
    const Vec3 p = bounds.center() + bounds.extent().cwiseProduct(rng.point(-0.7, 0.7));
    const auto pa = a.closest_point(p), pc = c.closest_point(p);
    REQUIRE(pa.distance == pc.distance);
    // Same triangle unless tied (closest point on a shared edge): then same distance.
    const Index old = perm[pc.triangle];
    const double d2 =
        spatial::closest_point_on_triangle(p, m.corner(old, 0), m.corner(old, 1), m.corner(old, 2))
            .squared_distance;
    REQUIRE(std::sqrt(d2) == pa.distance);
    // The point itself is the same whatever the order, ties included.
    REQUIRE(pa.point == pc.point);
  }
}

TEST_CASE("TriangleBVH: box queries equal brute force") {
  Random rng(43);
  const auto torus = shapes::torus(3, 1, 48, 24);
  const auto sphere = shapes::icosphere(1.0, 3);
  const auto box = shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1), 4);
  const auto soup = random_soup(rng, 4000);
  const auto cylinder = shapes::cylinder(0.5, 2, 32, 8);
  for (const auto* m : {&torus, &sphere, &box, &soup, &cylinder}) {
    const TriangleBVH bvh(*m);
    const Box3 bounds = bvh.bounds();
    int nonempty = 0;
    for (int t = 0; t < 1500; ++t) {
      const Box3 q = random_box(rng, bounds);
      const auto expected = brute_force_overlapping(*m, q);
      REQUIRE(bvh.triangles_overlapping(q) == expected);
      REQUIRE(bvh.any_triangle_overlaps(q) == !expected.empty());
      REQUIRE(bvh.triangles_with_bounds_overlapping(q) == brute_force_bounds_overlapping(*m, q));
      nonempty += !expected.empty();
    }
    CHECK(nonempty > 200);
  }

  SECTION("octree-like cells aligned with the faces of a box mesh (touching everywhere)") {
    // Cells of a 8^3 grid over [-0.25, 1.25]^3 share planes with the box mesh's faces and
    // grid lines at 0, 0.25, ..., 1: touching contacts decide the answer.
    const TriangleBVH bvh(box);
    int boundary = 0;
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j)
        for (int k = 0; k < 6; ++k) {
          Box3 cell;
          cell.min = Vec3(-0.25 + 0.25 * i, -0.25 + 0.25 * j, -0.25 + 0.25 * k);
          cell.max = cell.min + Vec3::Constant(0.25);
          const auto ids = bvh.triangles_overlapping(cell);
          REQUIRE(ids == brute_force_overlapping(box, cell));
          // A cell touches the surface iff one of its closed faces lies in a face plane
          // of the unit cube with the rest of the cell within its extent.
          bool touches = false;
          for (int a = 0; a < 3; ++a)
            for (const double plane : {0.0, 1.0}) {
              const bool on_plane = cell.min[a] <= plane && plane <= cell.max[a];
              bool within = true;
              for (int b2 = 0; b2 < 3; ++b2)
                if (b2 != a) within = within && cell.max[b2] >= 0 && cell.min[b2] <= 1;
              touches = touches || (on_plane && within);
            }
          REQUIRE(!ids.empty() == touches);
          boundary += touches;
        }
    CHECK(boundary > 0);
  }
}

TEST_CASE("TriangleBVH: concurrent queries give the serial answers") {
  Random rng(44);
  const auto m = shapes::torus(3, 1, 64, 32);
  const TriangleBVH bvh(m);
  const Box3 bounds = bvh.bounds();
  const int n = 2000;
  std::vector<Vec3> points(n);
  std::vector<Box3> boxes(n);
  for (int i = 0; i < n; ++i) {
    points[i] = bounds.center() + bounds.extent().cwiseProduct(rng.point(-0.6, 0.6));
    boxes[i] = random_box(rng, bounds);
  }
  std::vector<double> distance(n), winding(n);
  std::vector<std::vector<Index>> ids(n);
  for (int i = 0; i < n; ++i) {
    distance[i] = bvh.closest_point(points[i]).distance;
    winding[i] = bvh.winding_number(points[i]);
    ids[i] = bvh.triangles_overlapping(boxes[i]);
  }
  std::vector<char> same(n, 0);
#pragma omp parallel for schedule(dynamic, 16)
  for (int i = 0; i < n; ++i)
    same[i] = bvh.closest_point(points[i]).distance == distance[i] &&
              bvh.winding_number(points[i]) == winding[i] &&
              bvh.triangles_overlapping(boxes[i]) == ids[i];
  CHECK(std::count(same.begin(), same.end(), 1) == n);
}
