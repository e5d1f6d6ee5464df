// Pillowing, dicing and refine_to_metric on Cartesian grids, against counts known in
// closed form (a pillowed hex becomes 7 with 8 new vertices; an N³ grid diced has 8N³
// hexes and (2N+1)³ vertices), and invariants after every operation: conformal (every
// quad scanned), every scaled Jacobian > 0, total volume = the box's (hex volumes by a
// decomposition into 24 tets per hex that neighbours share face for face), non-manifold
// shrink sets (touching along an edge, at a vertex, an S-shaped fan), random sets.
#include <algorithm>
#include <catch2/catch.hpp>
#include <random>

#include "core/error.hpp"
#include "hexmesh/conformity.hpp"
#include "hexmesh/dice.hpp"
#include "hexmesh/hex_mesh.hpp"
#include "hexmesh/overlay_grid.hpp"
#include "hexmesh/pillow.hpp"
#include "hexmesh/quality.hpp"
#include "hexmesh/refine.hpp"
#include "metric/field.hpp"
#include "octree/frame.hpp"
#include "octree/linear_octree.hpp"

using namespace octometric;
using namespace octometric::hexmesh;

namespace {

// nx × ny × nz hexes of edge `spacing` from the origin; vertex (i, j, k) at
// i + (nx+1)(j + (ny+1)k), hex (i, j, k) at i + nx(j + ny·k).
HexMesh cartesian_grid(Index nx, Index ny, Index nz, double spacing = 1) {
  Box3 box;
  box.min = Vec3::Zero();
  box.max = spacing * Vec3(double(nx), double(ny), double(nz));
  return overlay_grid(box, nx, ny, nz);
}

Vec3 point(const HexMesh& m, Index v) {
  return m.V.row(v).transpose();
}

Vec3 centroid(const HexMesh& m, Index h) {
  Vec3 c = Vec3::Zero();
  for (int k = 0; k < 8; ++k) c += point(m, m.H(h, k));
  return c / 8;
}

// Volume of hex h as 24 tets (centroid, face centre, two consecutive face corners): two
// hexes split their common quad the same way, so the sum over a conformal mesh is the
// volume enclosed by its boundary, exactly for planar box faces.
double hex_volume(const HexMesh& m, Index h) {
  const Vec3 c = centroid(m, h);
  double v = 0;
  for (const auto& face : kHexFace) {
    Vec3 x[4];
    for (int k = 0; k < 4; ++k) x[k] = point(m, m.H(h, face[k]));
    const Vec3 f = 0.25 * (x[0] + x[1] + x[2] + x[3]);
    for (int k = 0; k < 4; ++k) v += (x[k] - f).cross(x[(k + 1) % 4] - f).dot(f - c) / 6;
  }
  return v;
}

double total_volume(const HexMesh& m) {
  double v = 0;
  for (Index h = 0; h < m.hexes(); ++h) v += hex_volume(m, h);
  return v;
}

double box_volume(const HexMesh& m) {
  return m.box.extent().prod();
}

// Conformal, every scaled Jacobian > 0 (and every tet-decomposed volume > 0), volume kept.
void require_valid(const HexMesh& m) {
  const ConformityReport r = check_conformity(m);
  INFO(r.describe());
  REQUIRE(r.ok());
  REQUIRE(r.min_scaled_jacobian > 0);
  for (Index h = 0; h < m.hexes(); ++h) REQUIRE(hex_volume(m, h) > 0);
  REQUIRE(total_volume(m) == Approx(box_volume(m)).epsilon(1e-12));
}

std::vector<char> set_of(const HexMesh& m, Index nx, Index ny,
                         std::initializer_list<std::array<Index, 3>> cells) {
  std::vector<char> s(size_t(m.hexes()), 0);
  for (const auto& c : cells) s[size_t(c[0] + nx * (c[1] + ny * c[2]))] = 1;
  return s;
}

Index unique_edges(const HexMesh& m) {
  std::vector<std::pair<Index, Index>> e;
  for (Index h = 0; h < m.hexes(); ++h)
    for (const auto& k : kHexEdge)
      e.emplace_back(std::min(m.H(h, k[0]), m.H(h, k[1])), std::max(m.H(h, k[0]), m.H(h, k[1])));
  std::sort(e.begin(), e.end());
  return Index(std::unique(e.begin(), e.end()) - e.begin());
}

}  // namespace

TEST_CASE("pillow: one hex inside a grid becomes 7 (+6 hexes, +8 vertices), core shrunk") {
  HexMesh m = cartesian_grid(3, 3, 3);
  m.level[13] = 3;
  const double f = 0.25;
  const PillowReport p = pillow(m, set_of(m, 3, 3, {{1, 1, 1}}), f);
  CHECK(p.given == 1);
  CHECK(p.shrink_hexes == 1);
  CHECK(p.closed_hexes == 0);
  CHECK(p.surface_quads == 6);
  CHECK(p.new_vertices == 8);
  CHECK(p.split_vertices == 0);
  REQUIRE(m.hexes() == 27 + 6);
  REQUIRE(m.vertices() == 64 + 8);
  require_valid(m);
  // The core is the cube shrunk by 1 − f about its centre, the layer hexes take its level.
  for (int c = 0; c < 8; ++c) {
    const Index v = m.H(13, c);
    CHECK(v >= 64);
    CHECK(m.on_box[size_t(v)] == 0);
    for (int a = 0; a < 3; ++a) {
      const double x = m.V(v, a);
      CHECK((x == Approx(1 + f / 2) || x == Approx(2 - f / 2)));
    }
  }
  CHECK(hex_volume(m, 13) == Approx(std::pow(1 - f, 3)));
  for (Index h = 27; h < m.hexes(); ++h) CHECK(m.level[size_t(h)] == 3);
}

TEST_CASE("pillow: the only hex of a 1³ grid — a layer between the box and S") {
  HexMesh m = cartesian_grid(1, 1, 1);
  const PillowReport p = pillow(m, {1}, 0.25);
  CHECK(p.surface_quads == 6);
  REQUIRE(m.hexes() == 7);
  REQUIRE(m.vertices() == 16);
  require_valid(m);
  const ConformityReport r = check_conformity(m);
  CHECK(r.boundary_quads == 6);
  for (int c = 0; c < 8; ++c) CHECK(m.on_box[size_t(m.H(0, c))] == 0);
}

TEST_CASE("pillow: a 2×2×2 block gets 24 layer hexes and 26 copies on the offset box") {
  // Copies move f × h/2 off each face they lie on: the core is the box [1.125, 2.875]³.
  HexMesh m = cartesian_grid(4, 4, 4);
  const auto s = set_of(
      m, 4, 4,
      {{1, 1, 1}, {2, 1, 1}, {1, 2, 1}, {2, 2, 1}, {1, 1, 2}, {2, 1, 2}, {1, 2, 2}, {2, 2, 2}});
  const PillowReport p = pillow(m, s, 0.25);
  CHECK(p.surface_quads == 24);
  CHECK(p.new_vertices == 26);
  REQUIRE(m.hexes() == 64 + 24);
  REQUIRE(m.vertices() == 125 + 26);
  require_valid(m);
  for (Index v = 125; v < m.vertices(); ++v)
    for (int a = 0; a < 3; ++a) {
      const double x = m.V(v, a);
      CHECK((x == Approx(1.125) || x == Approx(2) || x == Approx(2.875)));
    }
}

TEST_CASE("pillow: an L-shaped set (a concave edge) — 14 layer hexes, 16 copies") {
  HexMesh m = cartesian_grid(4, 4, 3);
  const PillowReport p = pillow(m, set_of(m, 4, 4, {{1, 1, 1}, {2, 1, 1}, {1, 2, 1}}), 0.3);
  CHECK(p.closed_hexes == 0);
  CHECK(p.surface_quads == 14);
  CHECK(p.new_vertices == 16);
  REQUIRE(m.hexes() == 48 + 14);
  require_valid(m);
  // The copy of the concave edge's vertex (2, 2, 1) moves 0.3 of the way to the mean
  // centroid (11/6, 11/6, 3/2) of its three hexes: into S, off the floor and both walls.
  bool found = false;
  for (Index c = 80; c < m.vertices(); ++c)
    if ((point(m, c) - Vec3(1.95, 1.95, 1.15)).norm() < 1e-12) found = true;
  CHECK(found);
}

TEST_CASE("pillow: a set on the box gets its layer between it and the box") {
  HexMesh m = cartesian_grid(3, 3, 3);
  const PillowReport p = pillow(m, set_of(m, 3, 3, {{0, 0, 0}, {1, 0, 0}}), 0.25);
  CHECK(p.surface_quads == 10);
  CHECK(p.new_vertices == 12);
  require_valid(m);
  CHECK(check_conformity(m).boundary_quads == 54);
  // The S hexes no longer touch the box; five layer hexes do (one per box quad of S).
  for (Index h : {0, 1})
    for (int c = 0; c < 8; ++c) {
      const Index v = m.H(h, c);
      CHECK(m.on_box[size_t(v)] == 0);
      CHECK(point(m, v).minCoeff() > 0.1);
    }
  Index layers_on_box = 0;
  for (Index h = 27; h < m.hexes(); ++h) {
    std::uint8_t common = 0x3f;
    for (int k = 4; k < 8; ++k) common &= m.on_box[size_t(m.H(h, k))];
    layers_on_box += common != 0;
  }
  CHECK(layers_on_box == 5);
}

TEST_CASE("pillow: two hexes sharing only an edge — a layer each, the edge's vertices split") {
  HexMesh m = cartesian_grid(4, 4, 3);
  const PillowReport p = pillow(m, set_of(m, 4, 4, {{1, 1, 1}, {2, 2, 1}}), 0.25);
  CHECK(p.closed_hexes == 0);
  CHECK(p.surface_quads == 12);
  CHECK(p.new_vertices == 16);
  CHECK(p.split_vertices == 2);
  REQUIRE(m.hexes() == 48 + 12);
  require_valid(m);
  // The two cores are disjoint: no vertex in common.
  const Index a = 1 + 4 * (1 + 4), b = 2 + 4 * (2 + 4);
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) CHECK(m.H(a, i) != m.H(b, j));
}

TEST_CASE("pillow: two hexes sharing only a vertex — a layer each, the vertex split") {
  HexMesh m = cartesian_grid(4, 4, 4);
  const PillowReport p = pillow(m, set_of(m, 4, 4, {{1, 1, 1}, {2, 2, 2}}), 0.25);
  CHECK(p.closed_hexes == 0);
  CHECK(p.surface_quads == 12);
  CHECK(p.new_vertices == 16);
  CHECK(p.split_vertices == 1);
  require_valid(m);
}

TEST_CASE("pillow: an S-shaped fan (no copy fits) is closed around its vertex, then valid") {
  // Around grid vertex (2, 2, 2): octants (+,+,+), (−,+,+), (−,+,−), (−,−,−), joined face
  // to face, whose quads at the vertex face both ways along z.
  HexMesh m = cartesian_grid(4, 4, 4);
  const auto s = set_of(m, 4, 4, {{2, 2, 2}, {1, 2, 2}, {1, 2, 1}, {1, 1, 1}});
  const PillowReport p = pillow(m, s, 0.25);
  CHECK(p.closed_hexes > 0);
  CHECK(p.shrink_hexes == 4 + p.closed_hexes);
  for (size_t h = 0; h < s.size(); ++h)
    if (s[h]) CHECK(p.shrink_set[h] == 1);
  require_valid(m);
}

TEST_CASE("pillow: random sets, pillowed twice (nested), stay conformal and valid") {
  // Random sets are full of the staircase fans that need closing; the second round
  // pillows a random half of the first round's cores and may grow only within them.
  Index closed = 0, opened = 0;
  for (std::uint32_t seed = 1; seed <= 24; ++seed)
    for (double f : {0.1, 0.5, 0.9}) {
      INFO("seed " << seed << ", fraction " << f);
      std::mt19937 rng(seed);
      HexMesh m = cartesian_grid(5, 5, 5);
      std::vector<char> s(size_t(m.hexes()));
      const std::uint32_t percent = 10 + 10 * (seed % 6);
      for (auto& x : s) x = rng() % 100 < percent;
      const PillowReport p1 = pillow(m, s, f);
      REQUIRE(p1.opened_hexes == 0);  // on a grid closing always suffices
      REQUIRE(p1.shrink_hexes == p1.given + p1.closed_hexes);
      for (size_t h = 0; h < s.size(); ++h)
        if (s[h]) REQUIRE(p1.shrink_set[h]);
      REQUIRE(m.hexes() == 125 + p1.surface_quads);
      require_valid(m);
      std::vector<char> s2(size_t(m.hexes()), 0), cores = p1.shrink_set;
      cores.resize(size_t(m.hexes()), 0);
      for (size_t h = 0; h < p1.shrink_set.size(); ++h) s2[h] = p1.shrink_set[h] && rng() % 2;
      const PillowReport p2 = pillow(m, s2, f, &cores);
      REQUIRE(p2.shrink_hexes == p2.given + p2.closed_hexes - p2.opened_hexes);
      for (size_t h = 0; h < p2.shrink_set.size(); ++h)
        if (p2.shrink_set[h]) REQUIRE(cores[h]);
      require_valid(m);
      closed += p1.closed_hexes + p2.closed_hexes;
      opened += p2.opened_hexes;
    }
  CHECK(closed > 0);
  WARN("random sets: " << closed << " hexes closed, " << opened << " opened");
}

TEST_CASE("pillow: a jittered grid (interior vertices moved ≤ 0.1 h) stays conformal and valid") {
  Index given = 0, kept = 0;
  for (std::uint32_t seed = 1; seed <= 12; ++seed) {
    INFO("seed " << seed);
    std::mt19937 rng(seed);
    HexMesh m = cartesian_grid(6, 6, 6);
    const auto jitter = [&] { return 0.1 * (double(rng() % 2001) / 1000 - 1); };
    for (Index v = 0; v < m.vertices(); ++v)
      if (m.on_box[size_t(v)] == 0)
        for (int a = 0; a < 3; ++a) m.V(v, a) += jitter();
    require_valid(m);
    std::vector<char> s(size_t(m.hexes()));
    for (Index h = 0; h < m.hexes(); ++h)
      s[size_t(h)] = (centroid(m, h) - Vec3::Constant(3)).norm() < 2.2;
    const PillowReport p1 = pillow(m, s, 0.5);
    require_valid(m);
    std::vector<char> cores = p1.shrink_set;
    cores.resize(size_t(m.hexes()), 0);
    const PillowReport p2 = pillow(m, cores, 0.5, &cores);
    require_valid(m);
    given += p1.given + p2.given;
    kept += p1.shrink_hexes + p2.shrink_hexes;
  }
  WARN("jittered balls: " << given << " hexes given, " << kept << " pillowed");
  CHECK(kept >= given * 9 / 10);
}

TEST_CASE("pillow: a whole grid — one layer along the box") {
  HexMesh m = cartesian_grid(2, 2, 2);
  const PillowReport p = pillow(m, std::vector<char>(8, 1), 0.25);
  CHECK(p.surface_quads == 24);
  CHECK(p.new_vertices == 26);
  require_valid(m);
}

TEST_CASE("pillow: an empty set changes nothing, a fraction outside (0, 0.5) throws") {
  HexMesh m = cartesian_grid(2, 2, 2);
  const HexMesh before = m;
  const PillowReport p = pillow(m, std::vector<char>(8, 0), 0.25);
  CHECK(p.surface_quads == 0);
  CHECK(m.H == before.H);
  CHECK(m.V == before.V);
  for (double f : {0.0, 1.0, -0.1, std::nan("")})
    CHECK_THROWS_AS(pillow(m, std::vector<char>(8, 1), f), BadOption);
}

TEST_CASE("pillow: deterministic numbering") {
  HexMesh a = cartesian_grid(4, 4, 4), b = cartesian_grid(4, 4, 4);
  const auto s = set_of(a, 4, 4, {{1, 1, 1}, {2, 1, 1}, {2, 2, 2}, {0, 3, 3}});
  pillow(a, s, 0.25);
  pillow(b, s, 0.25);
  CHECK(a.H == b.H);
  CHECK(a.V == b.V);
}

TEST_CASE("dice: an N³ grid gives 8N³ unit-Jacobian hexes and (2N+1)³ vertices") {
  for (Index n = 1; n <= 3; ++n) {
    INFO("N = " << n);
    HexMesh m = cartesian_grid(n, n, n);
    dice(m);
    REQUIRE(m.hexes() == 8 * n * n * n);
    REQUIRE(m.vertices() == (2 * n + 1) * (2 * n + 1) * (2 * n + 1));
    require_valid(m);
    CHECK(check_conformity(m).min_scaled_jacobian == Approx(1));
    for (Index h = 0; h < m.hexes(); ++h) {
      REQUIRE(m.level[size_t(h)] == 1);
      REQUIRE(hex_volume(m, h) == Approx(0.125));
    }
    // on_box bits from the parents' AND are the bits of the faces each vertex lies on.
    for (Index v = 0; v < m.vertices(); ++v) {
      std::uint8_t bits = 0;
      for (int a = 0; a < 3; ++a) {
        if (m.V(v, a) == 0) bits |= std::uint8_t(1u << (2 * a));
        if (m.V(v, a) == double(n)) bits |= std::uint8_t(1u << (2 * a + 1));
      }
      REQUIRE(m.on_box[size_t(v)] == bits);
    }
    // Child c of hex h holds h's corner c.
    const HexMesh grid = cartesian_grid(n, n, n);
    for (Index h = 0; h < grid.hexes(); ++h)
      for (int c = 0; c < 8; ++c) REQUIRE(m.H(8 * h + c, c) == grid.H(h, c));
  }
}

TEST_CASE("dice: after pillowing, #V' = #V + #E + #Q + #H, twice still valid") {
  HexMesh m = cartesian_grid(3, 3, 3);
  pillow(m, set_of(m, 3, 3, {{1, 1, 1}, {2, 1, 1}, {0, 0, 0}}), 0.25);
  const Index nv = m.vertices(), ne = unique_edges(m), nq = Index(build_faces(m).quad.rows()),
              nh = m.hexes();
  HexMesh again = m;
  dice(m);
  dice(again);
  CHECK(m.V == again.V);
  CHECK(m.H == again.H);
  REQUIRE(m.vertices() == nv + ne + nq + nh);
  REQUIRE(m.hexes() == 8 * nh);
  require_valid(m);
  dice(m);
  REQUIRE(m.hexes() == 64 * nh);
  require_valid(m);
}

namespace {

// Uniform octree of depth `level` over the unit cube; leaves whose centre lies in `fine`
// ask for isotropic size h_fine, the others h_coarse (also the size outside).
metric::MetricField two_size_field(int level, const Box3& fine, double h_fine, double h_coarse) {
  octree::LinearOctree tree;
  for (int l = 0; l < level; ++l) tree.refine(std::vector<char>(size_t(tree.size()), 1));
  octree::Frame frame;
  frame.origin = Vec3::Zero();
  frame.root_size = 1;
  std::vector<metric::Metric> metrics;
  for (Index i = 0; i < tree.size(); ++i) {
    const Vec3 c = frame.cell_centre(tree.leaf(i));
    const bool inside =
        (c.array() > fine.min.array()).all() && (c.array() < fine.max.array()).all();
    metrics.push_back(metric::Metric::identity_scaled(inside ? h_fine : h_coarse));
  }
  return metric::MetricField(frame, std::move(tree), std::move(metrics), h_coarse);
}

bool inside(const Vec3& p, const Box3& b) {
  return (p.array() > b.min.array()).all() && (p.array() < b.max.array()).all();
}

}  // namespace

TEST_CASE("refine: hex_metric_lengths of a uniform metric are spacing / h") {
  const metric::MetricField field = two_size_field(2, Box3{}, 1, 0.05);
  const HexMesh m = cartesian_grid(4, 4, 4, 0.2);
  for (auto how : {metric::Interpolation::cell, metric::Interpolation::log_euclidean})
    for (double l : hex_metric_lengths(m, field, how)) REQUIRE(l == Approx(0.2 / 0.05));
}

TEST_CASE("refine: a small-size sub-box is refined there only, nested, conformal and valid") {
  Box3 fine;
  fine.min = Vec3::Constant(0.25);
  fine.max = Vec3::Constant(0.5);
  const metric::MetricField field = two_size_field(3, fine, 1.0 / 64, 1.0);
  // The 8³ grid's hexes with a vertex in [1/4, 1/2)³: i, j, k ∈ {1, 2, 3}, a 3³ block.
  Box3 region;
  region.min = Vec3::Constant(1.0 / 8);
  region.max = Vec3::Constant(4.0 / 8);
  const HexMesh grid = cartesian_grid(8, 8, 8, 1.0 / 8);
  Options options;
  options.refine = 3;
  options.dice = 0;
  options.interpolation = metric::Interpolation::cell;

  HexMesh m = grid;
  RefineReport report;
  refine_to_metric(m, field, options, report);
  CHECK(report.marked == 27);
  REQUIRE(report.steps.size() == 3);
  for (const RefineStep& s : report.steps) {
    INFO(s.name);
    CHECK(s.shrink == 27);  // the cores of the block, round after round
    CHECK(s.closed == 0);
    CHECK(s.new_hexes == 54);
    CHECK(s.conformity.ok());
  }
  CHECK(report.pillowed == 3 * 54);
  REQUIRE(m.hexes() == 512 + 3 * 54);
  REQUIRE(m.vertices() == 729 + 3 * 56);
  require_valid(m);
  // Inside the block: 27 + 3 layers; outside: the 485 hexes as they were.
  Index in = 0;
  for (Index h = 0; h < m.hexes(); ++h) in += inside(centroid(m, h), region);
  CHECK(in == 27 + 3 * 54);
  for (Index h = 0; h < grid.hexes(); ++h) {
    if (inside(centroid(grid, h), region)) continue;
    for (int c = 0; c < 8; ++c) REQUIRE(point(m, m.H(h, c)) == point(grid, grid.H(h, c)));
  }
  // Each layer lies inside the last: the first copy of each round (the block's low corner)
  // moves on toward the centre of hex (1, 1, 1)'s core.
  double previous = 1.0 / 8;
  for (int r = 0; r < 3; ++r) {
    const Vec3 copy = point(m, 729 + 56 * r);  // the first copy: the block's (1,1,1) corner
    CHECK(copy.minCoeff() > previous);
    CHECK(copy.maxCoeff() < 2.0 / 8);
    previous = copy.maxCoeff();
  }

  SECTION("then diced: 8× the hexes, still valid") {
    HexMesh d = grid;
    options.dice = 1;
    refine_to_metric(d, field, options, report);
    REQUIRE(report.steps.size() == 4);
    CHECK(report.diced == 1);
    CHECK(report.steps.back().hexes_before == 512 + 3 * 54);
    REQUIRE(d.hexes() == 8 * (512 + 3 * 54));
    CHECK(report.hexes_after == d.hexes());
    require_valid(d);
    for (Index h = 0; h < d.hexes(); ++h) REQUIRE(d.level[size_t(h)] == 1);
  }
}

TEST_CASE("refine: a field asking for nothing changes nothing but the dicing") {
  const metric::MetricField field = two_size_field(2, Box3{}, 1, 1);
  HexMesh m = cartesian_grid(4, 4, 4, 0.25);
  Options options;
  options.refine = 2;
  options.dice = 1;
  RefineReport report;
  refine_to_metric(m, field, options, report);
  CHECK(report.marked == 0);
  CHECK(report.pillowed == 0);
  REQUIRE(report.steps.size() == 2);  // the round that found nothing, the dicing
  CHECK(report.steps[0].new_hexes == 0);
  REQUIRE(m.hexes() == 8 * 64);
  require_valid(m);
}

TEST_CASE("refine: options out of range throw BadOption, a budget ResourceLimit") {
  const auto bad = [](auto change) {
    Options o;
    o.refine = 2;
    change(o);
    CHECK_THROWS_WITH(o.validate(), Catch::StartsWith("--hex."));
  };
  bad([](Options& o) { o.refine = -1; });
  bad([](Options& o) { o.refine_threshold = 0; });
  bad([](Options& o) { o.refine_threshold = std::nan(""); });
  bad([](Options& o) { o.shrink_fraction = 1; });
  bad([](Options& o) { o.shrink_fraction = 0; });
  bad([](Options& o) { o.dice = -1; });
  bad([](Options& o) { o.max_hexes = 0; });
  CHECK_NOTHROW(Options{}.validate());

  const metric::MetricField field = two_size_field(2, Box3{}, 1, 1);
  HexMesh m = cartesian_grid(4, 4, 4, 0.25);
  Options options;
  options.refine = 2;
  options.dice = 2;
  options.max_hexes = 4096 - 1;
  RefineReport report;
  CHECK_THROWS_AS(refine_to_metric(m, field, options, report), ResourceLimit);
}

TEST_CASE("refine: a ball asking for small sizes — layers only around it, valid") {
  // A curved front: the marked set is a digital ball, with staircase fans on its surface.
  octree::LinearOctree tree;
  for (int l = 0; l < 4; ++l) tree.refine(std::vector<char>(size_t(tree.size()), 1));
  octree::Frame frame;
  std::vector<metric::Metric> metrics;
  const Vec3 centre = Vec3::Constant(0.5);
  const double radius = 0.3;
  for (Index i = 0; i < tree.size(); ++i) {
    const bool in_ball = (frame.cell_centre(tree.leaf(i)) - centre).norm() < radius;
    metrics.push_back(metric::Metric::identity_scaled(in_ball ? 0.01 : 1.0));
  }
  const metric::MetricField field(frame, std::move(tree), std::move(metrics), 1.0);
  HexMesh m = cartesian_grid(10, 10, 10, 0.1);
  Options options;
  options.refine = 3;
  options.dice = 1;
  RefineReport report;
  refine_to_metric(m, field, options, report);
  for (const RefineStep& s : report.steps)
    WARN(s.name << ": " << s.hexes_before << " → " << s.hexes_after << " hexes, marked " << s.marked
                << ", shrink " << s.shrink << " (closed " << s.closed << ", opened " << s.opened
                << "), min SJ " << s.conformity.min_scaled_jacobian << ", " << s.seconds << " s");
  CHECK(report.marked > 0);
  CHECK(report.pillowed > 0);
  require_valid(m);
  // Nothing changed far from the ball: the hexes there are the grid's, diced.
  const double reach = radius + 0.1 * std::sqrt(3.0) + 0.1;
  for (Index h = 0; h < m.hexes(); ++h)
    if ((centroid(m, h) - centre).norm() > reach)
      REQUIRE(hex_volume(m, h) == Approx(0.05 * 0.05 * 0.05));
}
