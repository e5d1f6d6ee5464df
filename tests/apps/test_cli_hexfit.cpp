// `--hex.fit true` on the command line: run writes the body-fitted mesh as hex_mesh.vtu
// (scaled_jacobian, layer, core), hex_mesh.msh (read back by Gmsh when it is installed)
// and hex_mesh.exo, and the hexfit.* keys; hex on the saved field gives the same mesh; an
// open surface is refused; a mesh the untangling cannot repair fails with its hexes in
// hexfit_inverted.vtu and no hex_mesh.* left.
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "shapes/shapes.hpp"
#include "surface/read_stl.hpp"

using namespace octometric;
using octometric::testing::quote;
using octometric::testing::read_file;
using octometric::testing::read_summary;
using octometric::testing::run_cli;
using octometric::testing::TempDir;

TEST_CASE("run --hex.fit true writes hex_mesh.vtu, .msh and .exo and the hexfit keys") {
  TempDir t("cli-hexfit");
  const auto stl = t / "cube.stl", dir = t / "run";
  surface::write_stl_binary(stl, shapes::box(Vec3::Zero(), Vec3::Ones(), 8));
  const auto result = run_cli("run " + quote(stl) + " --out " + quote(dir) +
                              " --hex.grid-from-field --metric.gradation 0.3 --hex.fit true");
  REQUIRE(result.exit_code == 0);
  CHECK(result.err.find("[hexfit]") != std::string::npos);
  const auto summary = read_summary(dir);
  const auto& f = summary.at("hexfit");
  const Index elements = f.at("elements").get<Index>();
  CHECK(elements == f.at("core_elements").get<Index>() + f.at("buffer_elements").get<Index>());
  CHECK(f.at("inverted").get<Index>() == 0);
  CHECK(f.at("feature_curves_captured").get<Index>() == 12);
  CHECK(f.at("hausdorff").get<double>() < 1e-12);

  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName((dir / "hex_mesh.vtu").c_str());
  reader->Update();
  vtkUnstructuredGrid* grid = reader->GetOutput();
  CHECK(grid->GetNumberOfCells() == elements);
  for (const char* name : {"scaled_jacobian", "layer", "core"})
    CHECK(grid->GetCellData()->GetArray(name) != nullptr);
  CHECK(std::filesystem::file_size(dir / "hex_mesh.exo") > 0);
  const std::string msh = read_file(dir / "hex_mesh.msh");
  CHECK(msh.rfind("$MeshFormat\n4.1 0 8\n", 0) == 0);
  if (std::system("command -v gmsh > /dev/null 2>&1") == 0) {
    const auto back = t / "back.msh";
    const std::string cmd = "env -u DISPLAY timeout 60 gmsh -nopopup " +
                            quote(dir / "hex_mesh.msh") + " -0 -o " + quote(back) + " > " +
                            quote(t / "gmsh.log") + " 2>&1";
    REQUIRE(std::system(cmd.c_str()) == 0);
    CHECK(read_file(t / "gmsh.log").find("Error") == std::string::npos);
    CHECK(std::filesystem::file_size(back) > 0);
  }

  // The hex command on the saved field: the same body-fitted mesh.
  const auto again = t / "again";
  REQUIRE(run_cli("hex " + quote(dir / "field.omf") + " --surface " + quote(stl) + " --out " +
                  quote(again) + " --hex.grid-from-field --hex.fit true")
              .exit_code == 0);
  CHECK(read_file(again / "hex_mesh.msh") == msh);
}

TEST_CASE("run --hex.fit refuses an open surface, and fails cleanly when hexes stay inverted") {
  TempDir t("cli-hexfit-bad");
  auto open = shapes::box(Vec3::Zero(), Vec3::Ones(), 4);
  open.F.conservativeResize(open.F.rows() - 2, 3);
  surface::write_stl_binary(t / "open.stl", open);
  const auto refused = run_cli("run " + quote(t / "open.stl") + " --out " + quote(t / "o") +
                               " --hex.grid-from-field --hex.fit true");
  CHECK(refused.exit_code == 3);
  CHECK(refused.err.find("open.stl: --hex.fit: the surface is not closed") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(t / "o" / "hex_mesh.vtu"));

  // Two plates across a gap of 0.005, far thinner than the cells, the untangling capped at
  // one sweep per phase: hexes stay inverted (13–15 measured, more than the last resort
  // takes; across a gap of 0.02 the plates now fit even so), and the run fails with them
  // in hexfit_inverted.vtu.
  surface::write_stl_binary(
      t / "plates.stl", shapes::concatenate(shapes::box(Vec3::Zero(), Vec3(4, 4, 0.3), 4),
                                            shapes::box(Vec3(0, 0, 0.305), Vec3(4, 4, 0.605), 4)));
  const auto failed = run_cli("run " + quote(t / "plates.stl") + " --out " + quote(t / "p") +
                              " --hex.grid-from-field --metric.gradation 0.3 --hex.fit true"
                              " --hex.fit-max-iterations 1");
  CHECK(failed.exit_code == 1);
  CHECK(failed.err.find("hexes the untangling could not repair") != std::string::npos);
  CHECK(std::filesystem::exists(t / "p" / "hexfit_inverted.vtu"));
  for (const char* name : {"hex_mesh.vtu", "hex_mesh.msh", "hex_mesh.exo", "summary.json"})
    CHECK_FALSE(std::filesystem::exists(t / "p" / name));
}
