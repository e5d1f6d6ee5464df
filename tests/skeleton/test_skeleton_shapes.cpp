// The skeleton and thickness on shapes with known medial surfaces (doc/design.md, "Truths
// the tests check"): slab, sphere, box, 30° wedge.
#include <omp.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <numeric>
#include <random>

#include "shapes/shapes.hpp"
#include "skeleton/cell_graph.hpp"
#include "skeleton/distance_transform.hpp"
#include "skeleton/medial_cells.hpp"
#include "skeleton_test_support.hpp"

using namespace octometric;
using skeleton::SkeletonFlag;

namespace {

// Distance from a point to an axis-aligned box (0 inside).
double distance_to_box(const Vec3& p, const Box3& b) {
  return (p - p.cwiseMax(b.min).cwiseMin(b.max)).norm();
}

// Distance between two axis-aligned boxes (0 when they touch or overlap).
double box_gap(const Box3& a, const Box3& b) {
  const Vec3 gap = (a.min - b.max).cwiseMax(b.min - a.max).cwiseMax(0.0);
  return gap.norm();
}

}  // namespace

TEST_CASE("skeleton: slab of thickness t — mid-plane skeleton, τ = t to 10%") {
  const double t = 1.0;
  pipeline::PipelineOptions options;
  options.octree.h_min = t / 16;
  const auto run =
      testing::run_skeleton(shapes::box(Vec3(0, 0, 0), Vec3(20 * t, 20 * t, t), 20), options);
  const auto& tree = run->tree();
  const auto& s = run->skel();
  Index kept = 0;
  for (Index i = 0; i < tree.tree.size(); ++i) {
    if (s.flag[size_t(i)] != SkeletonFlag::kept) continue;
    ++kept;
    // On the mid-plane: the cell's box is within its own size of z = t/2.
    const auto box = tree.frame.cell_box(tree.tree.leaf(i));
    const double size = tree.frame.cell_size(tree.tree.leaf(i).level);
    INFO("kept cell " << i << " z in [" << box.min.z() << ", " << box.max.z() << "]");
    CHECK(std::max(box.min.z() - t / 2, t / 2 - box.max.z()) <= size);
  }
  CHECK(kept > 100);
  // τ over the central 80% (x, y in [2t, 18t]) for every interior and boundary cell.
  double worst = 0;
  Index checked = 0;
  for (Index i = 0; i < tree.tree.size(); ++i) {
    if (tree.cell_class[size_t(i)] == octree::CellClass::exterior) continue;
    const Vec3 c = tree.frame.cell_centre(tree.tree.leaf(i));
    if (c.x() < 2 * t || c.x() > 18 * t || c.y() < 2 * t || c.y() > 18 * t) continue;
    worst = std::max(worst, std::abs(s.thickness[size_t(i)] / t - 1));
    ++checked;
  }
  WARN("slab: " << kept << " kept of " << s.cells.size() << " maximal; worst τ error " << worst
                << " over " << checked << " cells; summary "
                << run->summary.json()["thickness"].dump());
  CHECK(checked > 1000);
  CHECK(worst <= 0.10);
}

TEST_CASE("skeleton: sphere of radius r — τ = 2r at the centre to 15%") {
  const double r = 1.0;
  pipeline::PipelineOptions options;
  options.octree.h_min = r / 32;
  const auto run = testing::run_skeleton(shapes::icosphere(r, 5), options);
  const auto& tree = run->tree();
  std::uint32_t x, y, z;
  REQUIRE(tree.frame.to_index(Vec3(0, 0, 0), x, y, z));
  const Index centre = tree.tree.find_leaf(x, y, z);
  const double tau = run->skel().thickness[size_t(centre)];
  WARN("sphere: τ at the centre " << tau << ", cell size "
                                  << tree.frame.cell_size(tree.tree.leaf(centre).level)
                                  << "; skeleton " << run->summary.json()["skeleton"].dump());
  CHECK(tau == Approx(2 * r).epsilon(0.15));
}

TEST_CASE("skeleton: box [0,1]×[0,2]×[0,4] — pruning leaves the mid-rectangle") {
  pipeline::PipelineOptions options;
  options.octree.h_max = 1.0 / 16;  // flat faces ask for nothing: a fine tree throughout
  const auto run = testing::run_skeleton(shapes::box(Vec3(0, 0, 0), Vec3(1, 2, 4), 8), options);
  const auto& tree = run->tree();
  const auto& s = run->skel();
  const Box3 rectangle{Vec3(0.5, 0.5, 0.5), Vec3(0.5, 1.5, 3.5)};
  std::vector<Box3> kept_boxes;
  Index far_pruned = 0;
  for (size_t k = 0; k < s.cells.size(); ++k) {
    const auto& o = tree.tree.leaf(s.cells[k]);
    const Box3 box = tree.frame.cell_box(o);
    const double size = tree.frame.cell_size(o.level);
    const double gap = box_gap(box, rectangle);
    if (s.flag[size_t(s.cells[k])] == SkeletonFlag::kept) {
      INFO("kept cell at " << tree.frame.cell_centre(o).transpose() << ", size " << size
                           << ", angle " << s.angle[k] * 180 / M_PI);
      CHECK(gap <= size);
      kept_boxes.push_back(box);
    } else if (gap > size) {
      ++far_pruned;  // on the sheets into the 90° edges (or noise)
    }
  }
  // The rectangle is covered: every sample point is on or within a kept cell.
  double worst = 0;
  for (double y = 0.5; y <= 1.5 + 1e-9; y += 0.05)
    for (double z = 0.5; z <= 3.5 + 1e-9; z += 0.05) {
      double nearest = 1e9;
      for (const auto& b : kept_boxes)
        nearest = std::min(nearest, distance_to_box(Vec3(0.5, y, z), b));
      worst = std::max(worst, nearest);
    }
  WARN("box: " << kept_boxes.size() << " kept, " << far_pruned
               << " pruned away from the rectangle; worst coverage gap " << worst << "; h_min "
               << tree.h_min);
  CHECK(worst <= 1e-9);
  CHECK(far_pruned > 50);
}

TEST_CASE("skeleton: wedge with a 30° edge — kept cells run down the acute edge") {
  pipeline::PipelineOptions options;
  const auto run = testing::run_skeleton(shapes::wedge(30, 2, 1, 16), options);
  const auto& tree = run->tree();
  const auto& s = run->skel();
  // Distance from the acute edge (the z axis) of the nearest interior cell and of the
  // nearest kept skeleton cell, per slice of depth.
  const int slices = 8;
  std::vector<double> interior(slices, 1e9), kept(slices, 1e9);
  for (Index i = 0; i < tree.tree.size(); ++i) {
    const Vec3 c = tree.frame.cell_centre(tree.tree.leaf(i));
    const int slice = std::clamp(int(c.z() * slices), 0, slices - 1);
    const double rho = std::hypot(c.x(), c.y());
    if (tree.cell_class[size_t(i)] == octree::CellClass::interior)
      interior[size_t(slice)] = std::min(interior[size_t(slice)], rho);
    if (s.flag[size_t(i)] == SkeletonFlag::kept)
      kept[size_t(slice)] = std::min(kept[size_t(slice)], rho);
  }
  for (int k = 1; k + 1 < slices; ++k) {  // away from the end caps
    INFO("slice " << k << ": nearest interior cell " << interior[size_t(k)] / tree.h_min
                  << " h_min from the edge, nearest kept cell " << kept[size_t(k)] / tree.h_min);
    CHECK(kept[size_t(k)] <= interior[size_t(k)] + 2 * tree.h_min);
    CHECK(kept[size_t(k)] <= 10 * tree.h_min);
  }
  WARN("wedge: nearest kept " << kept[3] / tree.h_min << " h_min, interior "
                              << interior[3] / tree.h_min << " h_min; skeleton "
                              << run->summary.json()["skeleton"].dump());
}
