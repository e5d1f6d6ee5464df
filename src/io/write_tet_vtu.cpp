#include "io/write_tet_vtu.hpp"

#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include "io/write_vtk_xml.hpp"

namespace octometric::io {

void write_tet_vtu(const std::filesystem::path& path, const Points& V, const TetCorners& T,
                   const std::vector<CellField>& cell_fields,
                   const std::vector<CellField>& point_fields) {
  const size_t n = size_t(T.rows());
  detail::check_field_sizes(cell_fields, n, "write_tet_vtu", "tets");
  detail::check_field_sizes(point_fields, size_t(V.rows()), "write_tet_vtu", "points");
  const auto grid = detail::cell_grid(V, T.data(), n, VTK_TETRA, 4, "write_tet_vtu", "tet");
  detail::add_cell_fields(*grid->GetCellData(), cell_fields, n);
  detail::add_cell_fields(*grid->GetPointData(), point_fields, size_t(V.rows()));

  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  detail::write_vtk_xml(*writer, grid, path);
}

}  // namespace octometric::io
