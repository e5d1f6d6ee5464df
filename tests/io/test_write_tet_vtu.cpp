// write_tet_vtu read back with VTK's own reader: points, one VTK_TETRA per tet with its
// corners in order, cell and point arrays with their types; bad sizes refused before any
// file appears.
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkIdList.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <catch2/catch.hpp>
#include <filesystem>

#include "core/error.hpp"
#include "io/write_tet_vtu.hpp"
#include "temp_dir.hpp"

using namespace octometric;
using octometric::testing::TempDir;

namespace {

// Two tets sharing the face (0, 1, 2): 5 points.
void two_tets(Points& V, io::TetCorners& T) {
  V.resize(5, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1;
  T.resize(2, 4);
  T << 0, 1, 2, 3, 0, 2, 1, 4;
}

}  // namespace

TEST_CASE("write_tet_vtu: tetrahedra, cell and point arrays read back by VTK") {
  TempDir t("io-tet");
  Points V;
  io::TetCorners T;
  two_tets(V, T);
  const auto path = t / "tets.vtu";
  io::write_tet_vtu(path, V, T, {{"quality", 1, {0.8, 0.5}, false}, {"flag", 1, {1, 0}, true}},
                    {{"target_size", 1, {0.1, 0.2, 0.3, 0.4, 0.5}, false}});

  vtkNew<vtkXMLUnstructuredGridReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkUnstructuredGrid* grid = reader->GetOutput();
  REQUIRE(grid->GetNumberOfPoints() == 5);
  REQUIRE(grid->GetNumberOfCells() == 2);
  for (vtkIdType c = 0; c < 2; ++c) {
    CHECK(grid->GetCellType(c) == VTK_TETRA);
    vtkNew<vtkIdList> ids;
    grid->GetCellPoints(c, ids);
    REQUIRE(ids->GetNumberOfIds() == 4);
    for (int k = 0; k < 4; ++k) CHECK(ids->GetId(k) == T(c, k));
  }
  double x[3];
  grid->GetPoint(4, x);
  CHECK(x[2] == -1);
  vtkDataArray* q = grid->GetCellData()->GetArray("quality");
  REQUIRE(q != nullptr);
  CHECK(q->GetDataType() == VTK_DOUBLE);
  CHECK(q->GetTuple1(1) == 0.5);
  CHECK(vtkIntArray::SafeDownCast(grid->GetCellData()->GetArray("flag")) != nullptr);
  vtkDataArray* h = grid->GetPointData()->GetArray("target_size");
  REQUIRE(h != nullptr);
  REQUIRE(h->GetNumberOfTuples() == 5);
  CHECK(h->GetTuple1(3) == 0.4);
}

TEST_CASE("write_tet_vtu: wrong sizes and ids are refused before a file appears") {
  TempDir t("io-tet-bad");
  Points V;
  io::TetCorners T;
  two_tets(V, T);
  const auto path = t / "tets.vtu";
  CHECK_THROWS_AS(io::write_tet_vtu(path, V, T, {{"quality", 1, {1.0}, false}}, {}), InternalError);
  CHECK_THROWS_AS(io::write_tet_vtu(path, V, T, {}, {{"target_size", 1, {1.0, 2.0}, false}}),
                  InternalError);
  T(1, 3) = 5;
  CHECK_THROWS_AS(io::write_tet_vtu(path, V, T, {}, {}), InternalError);
  CHECK(!std::filesystem::exists(path));
  CHECK(std::filesystem::is_empty(t.path()));
}
