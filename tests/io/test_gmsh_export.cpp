// pipeline::export_field on a small hand-made field (15 leaves, one of them exterior): every
// format written, the files read back agree with the field (node values = the log-Euclidean
// mean of the solid leaves around the node, or the field's log-Euclidean interpolation when
// asked; only used nodes, only solid leaves), the summary records
// bytes and seconds per format, and a failure half-way leaves none of the files behind.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/stopwatch.hpp"
#include "io/medit.hpp"
#include "octree/tetrahedralise.hpp"
#include "pipeline/export_field.hpp"
#include "temp_dir.hpp"

using namespace octometric;
using octometric::testing::TempDir;

namespace {

// The root cut in 8, its first child in 8 again: 15 leaves over [0, 2]³, the last one
// exterior (I / h_inf²), the others anisotropic and all different.
metric::MetricField small_field() {
  octree::LinearOctree tree;
  tree.refine(std::vector<char>(1, 1));
  std::vector<char> mark(8, 0);
  mark[0] = 1;
  tree.refine(mark);
  REQUIRE(tree.size() == 15);
  octree::Frame frame;
  frame.origin = Vec3::Zero();
  frame.root_size = 2;
  const double h_inf = 4;
  std::vector<metric::Metric> ms;
  for (Index i = 0; i < tree.size(); ++i) {
    const Mat3 R = Eigen::AngleAxisd(0.2 * i, Vec3(1, 1, 0).normalized()).toRotationMatrix();
    ms.push_back(metric::Metric::from_sizes(R, 0.5, 0.25, 0.05 + 0.01 * i));
  }
  ms.back() = metric::Metric::identity_scaled(h_inf);
  return metric::MetricField(frame, std::move(tree), std::move(ms), h_inf);
}

size_t count_of(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_CASE("export_field: every format, node values from the field, solid leaves only") {
  set_log_quiet(true);
  TempDir dir("export-all");
  const auto field = small_field();
  const auto solid = pipeline::solid_leaves(field);
  CHECK(std::count(solid.begin(), solid.end(), 1) == 14);
  CHECK(solid.back() == 0);

  Summary summary;
  pipeline::ExportOptions options;
  const auto out = dir / "out";
  const Stopwatch whole;
  pipeline::export_field(field, out, options, summary);
  const double whole_s = whole.seconds();
  for (const char* f : {"field.pos", "field.msh", "field.mesh", "field.sol", "field.b.node",
                        "field.b.ele", "field.b.mtr"})
    CHECK(std::filesystem::exists(out / f));

  const auto all = octree::tetrahedralise(field.tree(), field.frame(), solid);
  const auto mesh = io::read_medit_mesh(out / "field.mesh");
  CHECK(mesh.tets.size() == all.tets.size());
  std::set<Index> used;
  for (const auto& t : mesh.tets) used.insert(t.begin(), t.end());
  CHECK(used.size() == mesh.vertices.size());  // no unused node
  const auto sol = io::read_medit_sol(out / "field.sol");
  REQUIRE(sol.metrics.size() == mesh.vertices.size());
  // Node metric = log-Euclidean mean of the solid leaves whose closed box holds the node;
  // the exterior leaf plays no part (no size near h_inf = 4 anywhere).
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    std::vector<metric::Metric> around;
    for (Index l = 0; l < field.tree().size(); ++l) {
      const Box3 b = field.frame().cell_box(field.tree().leaf(l));
      const Vec3& p = mesh.vertices[i];
      if (solid[size_t(l)] && (p.array() >= b.min.array()).all() &&
          (p.array() <= b.max.array()).all())
        around.push_back(field.metrics()[size_t(l)]);
    }
    REQUIRE(!around.empty());
    const std::vector<double> w(around.size(), 1.0 / double(around.size()));
    const auto expected = metric::interpolate_log_euclidean(around.data(), w.data(), int(w.size()));
    for (int q = 0; q < 6; ++q)
      CHECK(sol.metrics[i].m[size_t(q)] ==
            Approx(expected.m[size_t(q)]).epsilon(1e-11).margin(1e-11 * expected.trace()));
    CHECK(sol.metrics[i].h_max() < 0.6);
  }
  // The exterior leaf [1,2]³ holds no tet: no tet centroid beyond x, y, z > 1.
  for (const auto& t : mesh.tets) {
    Vec3 c = Vec3::Zero();
    for (const Index v : t) c += mesh.vertices[size_t(v)] / 4;
    CHECK(!(c.x() > 1 && c.y() > 1 && c.z() > 1));
  }

  const std::string pos = slurp(out / "field.pos");
  // The .pos is on the Kuhn split: six tets per kept leaf.
  const size_t kuhn =
      octree::kuhn_tetrahedralise(field.tree(), field.frame(), pipeline::solid_leaves(field))
          .tets.size();
  CHECK(kuhn == 6 * summary.at("export.leaves").get<size_t>());
  CHECK(count_of(pos, "SS(") == kuhn);
  CHECK(count_of(pos, "TS(") == kuhn);
  const std::string msh = slurp(out / "field.msh");
  CHECK(count_of(msh, "$NodeData") == 2);
  CHECK(msh.find("\"size\"") < msh.find("\"metric\""));  // size is view 0

  // Each format's seconds time its own step (not the export so far): the steps do not
  // overlap, so with the tetrahedralisation and the node values they add up to no more
  // than the whole call.
  double steps_s = summary.at("export.tetrahedralise_s").get<double>() +
                   summary.at("export.interpolate_s").get<double>();
  for (const char* f : {"gmsh-pos", "gmsh-msh", "mmg", "tetgen"}) {
    INFO(f);
    CHECK(summary.at(std::string("export.") + f + ".bytes").get<double>() > 0);
    steps_s += summary.at(std::string("export.") + f + ".seconds").get<double>();
  }
  CHECK(steps_s <= whole_s + 1e-6);
  CHECK(summary.at("export.gmsh-pos.bytes").get<std::uintmax_t>() ==
        std::filesystem::file_size(out / "field.pos"));
  CHECK(summary.at("export.mmg.bytes").get<std::uintmax_t>() ==
        std::filesystem::file_size(out / "field.mesh") +
            std::filesystem::file_size(out / "field.sol"));
  CHECK(summary.at("export.gmsh-msh.bytes").get<std::uintmax_t>() ==
        std::filesystem::file_size(out / "field.msh"));
  CHECK(summary.at("export.tetgen.bytes").get<std::uintmax_t>() ==
        std::filesystem::file_size(out / "field.b.node") +
            std::filesystem::file_size(out / "field.b.ele") +
            std::filesystem::file_size(out / "field.b.mtr"));
  CHECK(summary.at("export.tets").get<size_t>() == mesh.tets.size());
  CHECK(summary.at("export.nodes").get<size_t>() == mesh.vertices.size());

  SECTION("all leaves, sizes only") {
    Summary s2;
    pipeline::ExportOptions o2;
    o2.leaves = pipeline::ExportOptions::Leaves::all;
    o2.tensor = false;
    o2.set_formats("mmg,gmsh-pos");
    o2.name = "bg";
    o2.node_values = pipeline::ExportOptions::NodeValues::log_euclidean;
    pipeline::export_field(field, dir / "out2", o2, s2);
    CHECK(!std::filesystem::exists(dir / "out2" / "bg.msh"));
    CHECK(!std::filesystem::exists(dir / "out2" / "bg.b.node"));
    const auto m2 = io::read_medit_mesh(dir / "out2" / "bg.mesh");
    CHECK(m2.tets.size() == octree::tetrahedralise(field.tree(), field.frame()).tets.size());
    CHECK(m2.tets.size() > mesh.tets.size());
    const auto s = io::read_medit_sol(dir / "out2" / "bg.sol");
    REQUIRE(s.sizes.size() == m2.vertices.size());
    CHECK(s.metrics.empty());
    for (size_t i = 0; i < m2.vertices.size(); ++i)
      CHECK(s.sizes[i] == field.size_at(m2.vertices[i], metric::Interpolation::log_euclidean));
    const std::string p2 = slurp(dir / "out2" / "bg.pos");
    CHECK(count_of(p2, "TS(") == 0);
    CHECK(count_of(p2, "SS(") == 6 * size_t(field.tree().size()));
  }
}

TEST_CASE("export_field: a failure half-way removes the files already written") {
  set_log_quiet(true);
  TempDir dir("export-fail");
  const auto field = small_field();
  const auto out = dir / "out";
  // A non-empty folder where field.mesh should go: the .pos and .msh are written first,
  // then renaming the .mesh into place fails.
  std::filesystem::create_directories(out / "field.mesh");
  std::ofstream(out / "field.mesh" / "keep") << "x";
  Summary summary;
  CHECK_THROWS_AS(pipeline::export_field(field, out, pipeline::ExportOptions{}, summary), Error);
  std::vector<std::string> left;
  for (const auto& e : std::filesystem::directory_iterator(out))
    left.push_back(e.path().filename().string());
  CHECK(left == std::vector<std::string>{"field.mesh"});  // only what was there before
  CHECK(std::filesystem::exists(out / "field.mesh" / "keep"));
}

TEST_CASE("ExportOptions: formats and names are checked") {
  pipeline::ExportOptions o;
  o.set_formats("tetgen");
  CHECK((o.tetgen && !o.mmg && !o.gmsh_pos && !o.gmsh_msh));
  o.set_formats("gmsh-pos, gmsh-msh");
  CHECK((o.gmsh_pos && o.gmsh_msh && !o.mmg && !o.tetgen));
  CHECK_THROWS_AS(o.set_formats("gmsh,mmg"), BadOption);
  CHECK_THROWS_AS(o.set_formats(""), BadOption);
  pipeline::ExportOptions bad_name;
  bad_name.name = "../x";
  CHECK_THROWS_AS(bad_name.validate(), BadOption);
  pipeline::ExportOptions no_format;
  no_format.gmsh_pos = no_format.gmsh_msh = no_format.mmg = no_format.tetgen = false;
  CHECK_THROWS_AS(no_format.validate(), BadOption);
  CHECK_NOTHROW(pipeline::ExportOptions{}.validate());
}
