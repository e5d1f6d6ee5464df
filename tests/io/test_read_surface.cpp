#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <catch2/catch.hpp>
#include <fstream>

#include "core/error.hpp"
#include "curvature/estimate_curvatures.hpp"
#include "io/read_surface.hpp"
#include "io/write_surface_vtp.hpp"
#include "shapes/shapes.hpp"
#include "surface/prepare_surface.hpp"
#include "surface/read_stl.hpp"
#include "temp_dir.hpp"

using namespace octometric;
using octometric::testing::TempDir;

TEST_CASE("read_surface dispatches by extension, case-insensitively") {
  TempDir t("io-dispatch");
  const auto sphere = shapes::icosphere(1.0, 2);
  surface::write_stl_binary(t / "s.STL", sphere);
  const auto m = io::read_surface(t / "s.STL");
  CHECK(m.num_triangles() == sphere.num_triangles());
  std::ofstream(t / "s.step") << "ISO-10303-21;";
  CHECK_THROWS_AS(io::read_surface(t / "s.step"), BadInput);
  CHECK_THROWS_WITH(io::read_surface(t / "s.step"),
                    Catch::Contains("s.step") && Catch::Contains("extension"));
  CHECK_THROWS_AS(io::read_surface(t / "none.stl"), BadInput);
  CHECK_THROWS_AS(io::read_surface(t.path()), BadInput);
}

TEST_CASE("surface.vtp round-trips through VTK and read_vtp") {
  TempDir t("io-vtp");
  const auto box = shapes::box(Vec3(0, 0, 0), Vec3(1, 2, 3), 2);
  const auto prepared = surface::prepare_surface(box, surface::Options{}, "box");
  const auto split = surface::split_patches(prepared.mesh, prepared.patches);
  const auto k = curvature::estimate_curvatures(split.mesh);
  const auto path = t / "surface.vtp";
  io::write_surface_vtp(path, prepared, split, k);

  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkPolyData* poly = reader->GetOutput();
  REQUIRE(poly != nullptr);
  CHECK(poly->GetNumberOfPoints() == split.mesh.num_vertices());
  CHECK(poly->GetNumberOfPolys() == box.num_triangles());
  CHECK(poly->GetNumberOfLines() == prepared.features.edges.rows());
  for (const char* name : {"Normals", "k1", "k2", "t1", "t2", "vertex_id"})
    CHECK(poly->GetPointData()->GetArray(name) != nullptr);
  REQUIRE(poly->GetCellData()->GetArray("patch") != nullptr);
  CHECK(poly->GetCellData()->GetArray("patch")->GetRange()[1] == 5);
  // A box split into its faces is flat everywhere.
  CHECK(poly->GetPointData()->GetArray("k1")->GetRange()[1] < 1e-9);

  const auto back = io::read_vtp(path);
  CHECK(back.num_triangles() == box.num_triangles());
  CHECK((back.V - split.mesh.V).cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE("read_vtp refuses files that are not VTK PolyData") {
  TempDir t("io-vtp-bad");
  std::ofstream(t / "junk.vtp") << "<VTKFile type=\"PolyData\"><garbage";
  CHECK_THROWS_AS(io::read_vtp(t / "junk.vtp"), BadInput);
  std::ofstream(t / "text.vtp") << "not xml at all\n";
  CHECK_THROWS_WITH(io::read_vtp(t / "text.vtp"), Catch::Contains("text.vtp"));
}
