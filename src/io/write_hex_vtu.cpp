#include "io/write_hex_vtu.hpp"

#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkNew.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include "io/write_vtk_xml.hpp"

namespace octometric::io {

void write_hex_vtu(const std::filesystem::path& path, const Points& V, const Hexes& H,
                   const std::vector<CellField>& fields) {
  const size_t n = size_t(H.rows());
  detail::check_field_sizes(fields, n, "write_hex_vtu", "hexes");
  const auto grid = detail::cell_grid(V, H.data(), n, VTK_HEXAHEDRON, 8, "write_hex_vtu", "hex");
  detail::add_cell_fields(*grid->GetCellData(), fields, n);

  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  detail::write_vtk_xml(*writer, grid, path);
}

}  // namespace octometric::io
