// The Gmsh exports read by Gmsh itself (the Debian `gmsh` binary): the torus case's field
// (cases/torus: R = 3, r = 1) exported as .msh (node sizes) and as .pos (per-tet sizes and
// tensors), each merged into a .geo that builds the same torus with OpenCASCADE and meshes
// it with the export as its only size source (PostView background field; sizes from
// points, curvature and the boundary off). Every edge of Gmsh's tets is measured against
// the field's size at its midpoint (the size of the leaf there, Tchon's cell-constant
// metric); the median ratio length / size must lie in [0.7, 1.4].
// Gmsh also reads the Medit .mesh back (the same tets on the same points).
// Skipped (exit 77, CTest's SKIP_RETURN_CODE) when `gmsh` is not on PATH.
#define CATCH_CONFIG_EXTERNAL_INTERFACES
#include <sys/wait.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/log.hpp"
#include "io/medit.hpp"
#include "metric/field.hpp"
#include "pipeline/commands.hpp"
#include "temp_dir.hpp"

using namespace octometric;
using octometric::testing::TempDir;

namespace {

int g_skipped = 0;

// Counts the test cases that skipped; a run made only of skipped test cases (CTest runs
// them one by one) exits 77.
struct SkipListener : Catch::TestEventListenerBase {
  using TestEventListenerBase::TestEventListenerBase;
  void testRunEnded(const Catch::TestRunStats& stats) override {
    if (g_skipped > 0 && stats.totals.testCases.total() == std::uint64_t(g_skipped) &&
        stats.totals.assertions.failed == 0) {
      std::fflush(nullptr);
      std::exit(77);
    }
  }
};

bool skip_without_gmsh() {
  if (std::system("command -v gmsh > /dev/null 2>&1") == 0) return false;
  ++g_skipped;
  WARN("gmsh is not on PATH: skipped");
  return true;
}

// Runs gmsh with a time limit; its output goes to `log`. The exit status (124: timed out).
int run_gmsh(const std::string& args, const std::filesystem::path& log) {
  const std::string cmd = "timeout 60 gmsh " + args + " > '" + log.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct Tets {
  std::map<long long, Vec3> nodes;
  std::vector<std::array<long long, 4>> tets;
};

// The nodes and 4-node tets of an MSH 4.1 ASCII file (as Gmsh writes it).
Tets read_msh41_tets(const std::filesystem::path& path) {
  std::ifstream in(path);
  Tets out;
  std::string line;
  while (std::getline(in, line)) {
    if (line == "$Nodes") {
      long long blocks, n, lo, hi;
      in >> blocks >> n >> lo >> hi;
      for (long long b = 0; b < blocks; ++b) {
        int dim, tag, parametric;
        long long count;
        in >> dim >> tag >> parametric >> count;
        std::vector<long long> tags(static_cast<size_t>(count));
        for (auto& t : tags) in >> t;
        for (const auto t : tags) {
          Vec3 p;
          in >> p.x() >> p.y() >> p.z();
          double u;
          if (parametric)
            for (int k = 0; k < dim; ++k) in >> u;
          out.nodes[t] = p;
        }
      }
    } else if (line == "$Elements") {
      long long blocks, n, lo, hi;
      in >> blocks >> n >> lo >> hi;
      std::getline(in, line);
      for (long long b = 0; b < blocks; ++b) {
        std::getline(in, line);
        std::istringstream h(line);
        int dim, tag, type;
        long long count;
        h >> dim >> tag >> type >> count;
        for (long long e = 0; e < count; ++e) {
          std::getline(in, line);
          if (type != 4) continue;
          std::istringstream s(line);
          long long id;
          std::array<long long, 4> t;
          s >> id >> t[0] >> t[1] >> t[2] >> t[3];
          out.tets.push_back(t);
        }
      }
    }
  }
  REQUIRE(in.eof());
  return out;
}

struct Ratios {
  size_t edges = 0;
  double q10 = 0, median = 0, q90 = 0, min = 0, max = 0;
};

// Every distinct edge's length over the field's size at its midpoint.
Ratios edge_ratios(const Tets& mesh, const metric::MetricField& field, metric::Interpolation how) {
  std::vector<std::pair<long long, long long>> edges;
  for (const auto& t : mesh.tets)
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b)
        edges.emplace_back(std::min(t[size_t(a)], t[size_t(b)]),
                           std::max(t[size_t(a)], t[size_t(b)]));
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<double> r;
  for (const auto& [a, b] : edges) {
    const Vec3& p = mesh.nodes.at(a);
    const Vec3& q = mesh.nodes.at(b);
    r.push_back((q - p).norm() / field.size_at(0.5 * (p + q), how));
  }
  std::sort(r.begin(), r.end());
  Ratios out;
  out.edges = r.size();
  if (r.empty()) return out;
  auto at = [&](double f) { return r[size_t(f * double(r.size() - 1))]; };
  out.q10 = at(0.1);
  out.median = at(0.5);
  out.q90 = at(0.9);
  out.min = r.front();
  out.max = r.back();
  return out;
}

// The torus case's field, built through the pipeline once per process.
const metric::MetricField& torus_field() {
  static TempDir dir("gmsh-torus-field");
  static const metric::MetricField field = [] {
    set_log_quiet(true);
    const std::filesystem::path stl =
        std::filesystem::path(OCTOMETRIC_SOURCE_DIR) / "cases" / "torus" / "input.stl";
    pipeline::run_command(stl, dir / "run", pipeline::PipelineOptions{});
    return metric::MetricField::load(dir / "run" / "field.omf");
  }();
  return field;
}

// A .geo meshing the torus (centre 0, axis z, R = 3, r = 1) with `background` as the
// only size source: its view 0 as a PostView background field.
void write_geo(const std::filesystem::path& geo, const std::string& background) {
  std::ofstream(geo) << "Merge \"" << background << "\";\n"
                     << "Printf(\"octometric views %g\", PostProcessing.NbViews);\n"
                     << "Printf(\"octometric view0 %.17g %.17g\", View[0].Min, View[0].Max);\n"
                     << "NewModel;\n"  // the background mesh stays out of the meshed model
                     << "SetFactory(\"OpenCASCADE\");\n"
                     << "Torus(1) = {0, 0, 0, 3, 1};\n"
                     << "Field[1] = PostView;\n"
                     << "Field[1].ViewIndex = 0;\n"
                     << "Background Field = 1;\n"
                     << "Mesh.MeshSizeFromPoints = 0;\n"
                     << "Mesh.MeshSizeFromCurvature = 0;\n"
                     << "Mesh.MeshSizeExtendFromBoundary = 0;\n";
}

// Meshes the torus with the export `file` (in `dir`) and measures the result.
Ratios mesh_with(const std::filesystem::path& dir, const std::string& file,
                 metric::Interpolation how, std::string& log_text) {
  const auto geo = dir / "torus.geo";
  write_geo(geo, file);
  const auto out = dir / "torus_out.msh";
  const auto log = dir / "gmsh.log";
  // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on `"'" + string`.
  std::string args = "'";
  args += geo.string();
  args += "' -3 -format msh4 -o '";
  args += out.string();
  args += "'";
  const int rc = run_gmsh(args, log);
  log_text = slurp(log);
  INFO(log_text.substr(0, 4000));
  REQUIRE(rc == 0);
  CHECK(log_text.find("Error") == std::string::npos);
  const Tets tets = read_msh41_tets(out);
  REQUIRE(tets.tets.size() > 100);
  return edge_ratios(tets, torus_field(), how);
}

void report(const char* what, const Ratios& r) {
  WARN(what << ": " << r.edges << " edges, length / size: min " << r.min << ", q10 " << r.q10
            << ", median " << r.median << ", q90 " << r.q90 << ", max " << r.max);
}

}  // namespace

CATCH_REGISTER_LISTENER(SkipListener)

TEST_CASE("gmsh meshes the torus with the exported .msh node sizes as background field") {
  if (skip_without_gmsh()) return;
  TempDir dir("gmsh-msh");
  pipeline::ExportOptions options;
  options.set_formats("gmsh-msh");
  Summary summary;
  pipeline::export_field(torus_field(), dir.path(), options, summary);
  std::string log;
  const Ratios r = mesh_with(dir.path(), "field.msh", metric::Interpolation::cell, log);
  report(".msh background", r);
  // Gmsh read both node fields of the file as views.
  CHECK(log.find("octometric views 2") != std::string::npos);
  CHECK(r.median >= 0.7);
  CHECK(r.median <= 1.4);
}

TEST_CASE("gmsh reads the exported .pos views and meshes the torus with the size view") {
  if (skip_without_gmsh()) return;
  TempDir dir("gmsh-pos");
  pipeline::ExportOptions options;
  options.set_formats("gmsh-pos");
  Summary summary;
  const auto& field = torus_field();
  pipeline::export_field(field, dir.path(), options, summary);
  std::string log;
  const Ratios r = mesh_with(dir.path(), "field.pos", metric::Interpolation::cell, log);
  report(".pos background", r);
  CHECK(log.find("octometric views 2") != std::string::npos);  // "size" (SS), "metric" (TS)
  // View 0's range is that of the solid leaves' sizes, as written.
  const auto solid = pipeline::solid_leaves(field);
  double lo = 1e300, hi = 0;
  for (size_t i = 0; i < solid.size(); ++i)
    if (solid[i]) {
      lo = std::min(lo, field.metrics()[i].h_min());
      hi = std::max(hi, field.metrics()[i].h_min());
    }
  const auto at = log.find("octometric view0 ");
  REQUIRE(at != std::string::npos);
  double vmin = 0, vmax = 0;
  std::istringstream(log.substr(at + 17)) >> vmin >> vmax;
  CHECK(vmin == Approx(lo).epsilon(1e-12));
  CHECK(vmax == Approx(hi).epsilon(1e-12));
  CHECK(r.median >= 0.7);
  CHECK(r.median <= 1.4);
}

TEST_CASE("gmsh reads the exported Medit .mesh: the same tets on the same points") {
  if (skip_without_gmsh()) return;
  TempDir dir("gmsh-medit");
  pipeline::ExportOptions options;
  options.set_formats("mmg");
  Summary summary;
  pipeline::export_field(torus_field(), dir.path(), options, summary);
  const auto ours = io::read_medit_mesh(dir / "field.mesh");
  std::string args = "'";
  args += (dir / "field.mesh").string();
  args += "' -0 -format msh4 -o '";
  args += (dir / "medit.msh").string();
  args += "'";
  const int rc = run_gmsh(args, dir / "gmsh.log");
  INFO(slurp(dir / "gmsh.log").substr(0, 4000));
  REQUIRE(rc == 0);
  const Tets theirs = read_msh41_tets(dir / "medit.msh");
  REQUIRE(theirs.tets.size() == ours.tets.size());
  size_t same = 0;
  for (size_t t = 0; t < ours.tets.size(); ++t) {
    bool equal = true;
    for (int c = 0; c < 4; ++c) {
      const Vec3& a = ours.vertices[size_t(ours.tets[t][size_t(c)])];
      const Vec3& b = theirs.nodes.at(theirs.tets[t][size_t(c)]);
      equal = equal && (a - b).norm() <= 1e-12 * (1 + a.norm());
    }
    same += equal ? 1 : 0;
  }
  CHECK(same == ours.tets.size());
}
