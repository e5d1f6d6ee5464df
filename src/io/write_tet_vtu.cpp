#include "io/write_tet_vtu.hpp"

#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <string>

#include "core/error.hpp"
#include "io/write_vtk_xml.hpp"

namespace octometric::io {
namespace {

void check_sizes(const std::vector<CellField>& fields, size_t n, const char* what) {
  for (const auto& f : fields)
    if (f.values.size() != n * size_t(f.components))
      throw InternalError("write_tet_vtu: field '" + f.name + "' has " +
                          std::to_string(f.values.size()) + " values for " + std::to_string(n) +
                          " " + what);
}

}  // namespace

void write_tet_vtu(const std::filesystem::path& path, const Points& V, const TetCorners& T,
                   const std::vector<CellField>& cell_fields,
                   const std::vector<CellField>& point_fields) {
  const size_t n = size_t(T.rows());
  check_sizes(cell_fields, n, "tets");
  check_sizes(point_fields, size_t(V.rows()), "points");
  if (n > 0 && (T.minCoeff() < 0 || T.maxCoeff() >= V.rows()))
    throw InternalError("write_tet_vtu: a tet corner is not one of the " +
                        std::to_string(V.rows()) + " points");

  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(vtkIdType(V.rows()));
  for (Eigen::Index p = 0; p < V.rows(); ++p) points->SetPoint(p, V(p, 0), V(p, 1), V(p, 2));

  vtkNew<vtkIdTypeArray> connectivity;
  connectivity->SetNumberOfValues(vtkIdType(4 * n));
  for (size_t t = 0; t < n; ++t)
    for (int c = 0; c < 4; ++c)
      connectivity->SetValue(vtkIdType(4 * t + size_t(c)), vtkIdType(T(Eigen::Index(t), c)));
  const auto grid = detail::single_type_grid(points, connectivity, VTK_TETRA, 4);
  detail::add_cell_fields(*grid->GetCellData(), cell_fields, n);
  detail::add_cell_fields(*grid->GetPointData(), point_fields, size_t(V.rows()));

  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  detail::write_vtk_xml(*writer, grid, path);
}

}  // namespace octometric::io
