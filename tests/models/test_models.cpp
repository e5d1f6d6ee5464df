// Every model of ../shared/models/ loads and is reported with the defects its README
// lists (bnd = open edges, nm = non-manifold edges, inc = inconsistently oriented edges,
// components, genus), and the surface stage gives finite curvature on each.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "curvature/estimate_curvatures.hpp"
#include "io/read_surface.hpp"
#include "surface/prepare_surface.hpp"

using namespace octometric;

namespace {

const std::filesystem::path kModels = OCTOMETRIC_MODELS_DIR;

struct Expected {
  const char* file;
  Index triangles;                                                      ///< as read
  Index open_edges, nonmanifold_edges, inconsistent_edges, components;  ///< as read
  Index unreferenced_vertices;
  std::vector<int> genus;  ///< per component after cleanup (-1: not closed)
  Index patches;           ///< stored figure, 40° features (±5%)
};

// Triangle counts, bnd/nm/inc, components, genus and unreferenced vertices are the
// README's independent figures, except where noted; patches are our stored figures.
const std::vector<Expected> kExpected = {
    {"blobby_flipped.off", 4050, 0, 0, 3069, 1, 0, {0}, 1},
    {"bunny.off", 75408, 0, 0, 0, 1, 0, {0}, 1},
    {"bunny_scan_open.obj", 69451, 223, 0, 0, 1, 1113, {-1}, 23},
    {"cheese.off", 17786, 0, 0, 0, 1, 0, {133}, 293},
    {"couplingdown.off", 3714, 0, 0, 0, 1, 0, {9}, 42},
    {"dino_toy.off", 20352, 0, 0, 0, 1, 0, {0}, 1},
    {"fandisk.off", 12946, 0, 0, 0, 1, 0, {0}, 12},
    {"flange.stl", 6468, 0, 0, 0, 1, 0, {4}, 24},
    {"gearwheel.stl", 2444, 0, 0, 0, 1, 0, {1}, 86},
    {"hinge.stl", 1212, 0, 0, 0, 1, 0, {5}, 13},
    {"horse.off", 39698, 0, 0, 0, 1, 0, {0}, 10},
    {"horse_loop2_1m5.ply", 1551456, 0, 0, 0, 1, 0, {0}, 1},
    // README: 10/162/322 and 12 components. Our inconsistent count covers manifold edges
    // only (an edge of 3+ triangles has no single "other" face), and our components are
    // edge-connected: two of the README's 12 touch only at non-manifold vertices.
    {"motor_dirty.stl", 13506, 10, 162, 0, 13, 0, {0, 2, -1, 0, -1, 0, 0, 1, 0, 0, 0, 0, -1}, 186},
    {"propeller.stl", 67422, 0, 0, 0, 1, 0, {0}, 7},
    {"pump_bottom.stl", 93030, 0, 0, 0, 1, 0, {5}, 18},
    {"screwdriver.off", 49132, 0, 0, 0, 1, 0, {0}, 1},
    {"sphere_in_shell.off", 6138, 0, 0, 0, 3, 0, {0, 0, 0}, 3},
    {"spider_degenerate.stl",
     1368,
     72,
     0,
     10,
     18,
     0,
     {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, -1, -1, 0, 0, -1, -1},
     130},
    {"turbine.off", 18460, 0, 0, 0, 1, 0, {11}, 18},
};

}  // namespace

int main(int argc, char* argv[]) {
  if (!std::filesystem::is_directory(kModels)) return 77;  // CTest: skipped
  return Catch::Session().run(argc, argv);
}

TEST_CASE("every shared model loads with its documented defects") {
  for (const auto& e : kExpected) {
    const auto path = kModels / e.file;
    INFO(e.file);
    REQUIRE(std::filesystem::exists(path));
    const auto mesh = io::read_surface(path);
    CHECK(mesh.num_triangles() == e.triangles);
    const auto s = surface::prepare_surface(mesh, surface::Options{}, path.string());
    CHECK(s.as_read.open_edges == e.open_edges);
    CHECK(s.as_read.nonmanifold_edges == e.nonmanifold_edges);
    CHECK(s.as_read.inconsistent_edges == e.inconsistent_edges);
    CHECK(s.as_read.components == e.components);
    CHECK(s.unreferenced_vertices == e.unreferenced_vertices);
    // Orientation is repaired wherever a consistent one exists.
    CHECK(s.topology.inconsistent_edges == 0);
    std::vector<int> genus;
    double volume = 0;
    int cavities = 0;
    for (const auto& c : s.topology.component) {
      genus.push_back(c.genus);
      if (!c.closed) continue;
      volume += c.signed_volume;
      cavities += c.signed_volume < 0;
    }
    if (s.topology.component.size() > 0 && e.genus[0] >= 0) CHECK(volume > 0);
    // Only sphere_in_shell has a closed shell inside another: the cavity wall faces in.
    CHECK(cavities == (std::string(e.file) == "sphere_in_shell.off" ? 1 : 0));
    CHECK(genus == e.genus);
    CHECK(std::abs(s.patches.count - e.patches) <= std::max<Index>(1, e.patches / 20));
  }
}

TEST_CASE("degenerate and duplicate triangles of the dirty models are removed") {
  // motor_dirty: README lists 4 collapsed, 2 zero-area and 24 duplicate faces at exact
  // positions; the default weld (1e-7 of the diagonal) merges 3 more vertices, which
  // makes 7 more triangles duplicates.
  auto motor = surface::prepare_surface(io::read_surface(kModels / "motor_dirty.stl"),
                                        surface::Options{}, "motor_dirty.stl");
  CHECK(motor.removed_degenerate == 6);
  CHECK(motor.removed_duplicate == 31);
  surface::Options exact;
  exact.weld_tolerance = 0;
  motor = surface::prepare_surface(io::read_surface(kModels / "motor_dirty.stl"), exact,
                                   "motor_dirty.stl");
  CHECK(motor.removed_degenerate == 6);
  CHECK(motor.removed_duplicate == 24);
  // spider_degenerate: 56 collapsed triangles.
  const auto spider = surface::prepare_surface(io::read_surface(kModels / "spider_degenerate.stl"),
                                               surface::Options{}, "spider");
  CHECK(spider.removed_degenerate == 56);
  // blobby_flipped: half its faces are flipped back.
  const auto blobby = surface::prepare_surface(io::read_surface(kModels / "blobby_flipped.off"),
                                               surface::Options{}, "blobby");
  CHECK(blobby.flipped_triangles > 0);
  CHECK(blobby.topology.inconsistent_edges == 0);
}

TEST_CASE("curvature is finite with unit frames on every shared model") {
  for (const auto& e : kExpected) {
    INFO(e.file);
    const auto s =
        surface::prepare_surface(io::read_surface(kModels / e.file), surface::Options{}, e.file);
    const auto split = surface::split_patches(s.mesh, s.patches);
    const auto k = curvature::estimate_curvatures(split.mesh);
    CHECK(k.k1.allFinite());
    CHECK(k.k2.allFinite());
    CHECK(k.normal.allFinite());
    Index bad_frames = 0;
    for (Index v = 0; v < split.mesh.num_vertices(); ++v) {
      const double n = k.normal.row(v).norm();
      if (n == 0) continue;  // vertex of zero-area triangles only
      if (std::abs(n - 1) > 1e-9 || std::abs(k.t1.row(v).norm() - 1) > 1e-9 ||
          std::abs(k.normal.row(v).dot(k.t1.row(v))) > 1e-9 ||
          std::abs(k.k1[v]) < std::abs(k.k2[v]))
        ++bad_frames;
    }
    CHECK(bad_frames == 0);
  }
}
