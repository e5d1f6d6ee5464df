// `octometric tet INPUT --field FIELD --out DIR`: tets.vtu as VTK reads it, the tet summary
// keys and acceptance figures on the torus case's field, uniform mode with more tets, and
// the exit codes and one-line errors of bad options and bad input, with nothing left
// behind.
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <fstream>
#include <string>

#include "cli_runner.hpp"
#include "shapes/shapes.hpp"
#include "surface/read_stl.hpp"

using namespace octometric;
using octometric::testing::quote;
using octometric::testing::read_summary;
using octometric::testing::run_cli;
using octometric::testing::TempDir;

namespace {

// The torus case's field (`run` on cases/torus), shared by the tests.
struct TorusField {
  TempDir t{"cli-tet"};
  std::filesystem::path stl =
      std::filesystem::path(OCTOMETRIC_SOURCE_DIR) / "cases" / "torus" / "input.stl";
  std::filesystem::path dir = t / "run";
  testing::CliResult result;
  TorusField() { result = run_cli("run " + quote(stl) + " --out " + quote(dir) + " --quiet"); }
};

const TorusField& torus_field() {
  static const TorusField f;
  return f;
}

}  // namespace

TEST_CASE("tet writes tets.vtu and the tet summary keys, the figures meet the acceptance") {
  const TorusField& f = torus_field();
  REQUIRE(f.result.exit_code == 0);
  const auto dir = f.t / "tet";
  const auto r = run_cli("tet " + quote(f.stl) + " --field " + quote(f.dir / "field.omf") +
                         " --out " + quote(dir) + " --threads 2");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.find("[tet]") != std::string::npos);
  CHECK(std::filesystem::exists(dir / "tets.vtu"));
  CHECK(std::filesystem::exists(dir / "summary.json"));
  const auto s = read_summary(dir);
  const auto& t = s["tet"];
  CHECK(t["mode"] == "adapted");
  const long elements = t["elements"];
  CHECK(elements > 1000);
  CHECK(t["nodes"].get<long>() > 100);
  CHECK(t["non_positive"] == 0);
  const double median = t["edge_ratio"]["median"];
  CHECK(median >= 0.8);
  CHECK(median <= 1.25);
  CHECK(t["edge_ratio"]["share_0p5_2"].get<double>() >= 0.9);
  for (const char* key : {"min", "p05", "p10", "median", "p90", "p95", "max", "mean"}) {
    CHECK(t["edge_ratio"].contains(key));
    CHECK(t["quality"].contains(key));
    CHECK(t["min_dihedral_deg"].contains(key));
    CHECK(t["radius_edge"].contains(key));
  }
  CHECK(t["quality"]["min"].get<double>() > 0);
  CHECK(t["quality"]["max"].get<double>() <= 1);
  CHECK(t["min_dihedral_deg"]["min"].get<double>() > 0);
  CHECK(t["size_factor"].get<double>() > 0);
  CHECK(t["uniform_size"].get<double>() > 0);
  for (const char* key : {"tetgen_s", "tet_coarsen_s", "tet_s"}) CHECK(s["timing"].contains(key));
  CHECK(s["memory"].contains("tet_peak_rss_mb"));

  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName((dir / "tets.vtu").c_str());
  reader->Update();
  vtkUnstructuredGrid* grid = reader->GetOutput();
  REQUIRE(grid->GetNumberOfCells() == elements);
  CHECK(grid->GetNumberOfPoints() == t["nodes"].get<long>());
  CHECK(grid->GetCellType(0) == VTK_TETRA);
  CHECK(grid->GetCellType(elements - 1) == VTK_TETRA);
  for (const char* name : {"quality", "min_dihedral_deg", "max_dihedral_deg", "radius_edge"})
    REQUIRE(grid->GetCellData()->GetArray(name) != nullptr);
  CHECK(grid->GetCellData()->GetArray("quality")->GetRange()[0] ==
        Approx(t["quality"]["min"].get<double>()));
  vtkDataArray* h = grid->GetPointData()->GetArray("target_size");
  REQUIRE(h != nullptr);
  CHECK(h->GetRange()[0] > 0);

  SECTION("uniform mode: the field's smallest size everywhere, more tets") {
    const auto udir = f.t / "uniform";
    std::ofstream(f.t / "uniform.ini") << "[tet]\nuniform = true\n";
    const auto u =
        run_cli("tet " + quote(f.stl) + " --field " + quote(f.dir / "field.omf") + " --out " +
                quote(udir) + " --config " + quote(f.t / "uniform.ini") + " --quiet");
    INFO(u.err);
    REQUIRE(u.exit_code == 0);
    const auto us = read_summary(udir)["tet"];
    CHECK(us["mode"] == "uniform");
    CHECK(us["uniform_size"] == t["uniform_size"]);
    CHECK(us["elements"].get<long>() > elements);
  }
}

TEST_CASE("tet refuses bad options and bad input with one line and leaves nothing") {
  const TorusField& f = torus_field();
  REQUIRE(f.result.exit_code == 0);
  const auto& t = f.t;
  const auto out = t / "bad-out";
  const auto field = " --field " + quote(f.dir / "field.omf");
  const auto input = quote(f.stl);
  std::ofstream(t / "not.omf") << "not a field";
  std::ofstream(t / "junk.stl") << "solid junk\nfacet normal oops\n";
  surface::write_stl_binary(t / "far.stl", shapes::icosphere(1.0, 1, Vec3(100, 0, 0)));
  std::ofstream(t / "bad.ini") << "[tet]\nradius-edge = 0.5\n";
  struct Case {
    std::string args;
    int exit_code;
    std::string names;  ///< the message must contain this
  };
  const std::vector<Case> cases = {
      {"tet " + input + " --out " + quote(out), 2, "--field"},
      {"tet" + field + " --out " + quote(out), 2, "INPUT"},
      {"tet " + input + field, 2, "--out"},
      {"tet " + input + " --field " + quote(t / "not.omf") + " --out " + quote(out), 3, "not.omf"},
      {"tet " + input + " --field " + quote(t / "missing.omf") + " --out " + quote(out), 3,
       "missing.omf"},
      {"tet " + quote(t / "junk.stl") + field + " --out " + quote(out), 3, "junk.stl"},
      {"tet " + quote(t / "none.stl") + field + " --out " + quote(out), 3, "none.stl"},
      {"tet " + quote(t / "far.stl") + field + " --out " + quote(out), 3, "far.stl"},
      {"tet " + input + field + " --out " + quote(out) + " --tet.radius-edge 0.9", 2,
       "--tet.radius-edge"},
      {"tet " + input + field + " --out " + quote(out) + " --tet.size-factor 0", 2,
       "--tet.size-factor"},
      {"tet " + input + field + " --out " + quote(out) + " --tet.coarsen-angle 95", 2,
       "--tet.coarsen-angle"},
      {"tet " + input + field + " --out " + quote(out) + " --config " + quote(t / "bad.ini"), 2,
       "--tet.radius-edge"},
      {"tet " + input + field + " --out " + quote(out) + " --tet.max-elements 100", 4,
       "--tet.max-elements"},
  };
  for (const auto& c : cases) {
    const auto r = run_cli(c.args + " --quiet");
    INFO(c.args << "\n" << r.err);
    CHECK(r.exit_code == c.exit_code);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(r.err.find(c.names) != std::string::npos);
    CHECK(!std::filesystem::exists(out));
  }
  const auto help = run_cli("tet --help");
  CHECK(help.exit_code == 0);
  CHECK(help.out.find("--field") != std::string::npos);
  CHECK(help.out.find("--tet.size-factor") != std::string::npos);
  CHECK(run_cli("--help").out.find("tet INPUT --field FIELD.omf") != std::string::npos);
}
