#include "io/write_vtk_xml.hpp"

#include <vtkCellArray.h>
#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <string>
#include <system_error>

#include "core/error.hpp"
#include "core/output_files.hpp"

namespace octometric::io::detail {

void write_vtk_xml(vtkXMLWriter& writer, vtkDataObject* data, const std::filesystem::path& path) {
  const auto tmp = temporary_sibling(path);
  writer.SetFileName(tmp.c_str());
  writer.SetInputData(data);
  writer.SetDataModeToAppended();
  writer.EncodeAppendedDataOff();
  if (writer.Write() != 1) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw Error(path.string() + ": cannot write VTK file");
  }
  commit_temporary(tmp, path);
}

void add_cell_fields(vtkDataSetAttributes& cell_data, const std::vector<CellField>& fields,
                     size_t cells) {
  for (const auto& f : fields) {
    if (f.integer) {
      vtkNew<vtkIntArray> a;
      a->SetName(f.name.c_str());
      a->SetNumberOfComponents(f.components);
      a->SetNumberOfTuples(vtkIdType(cells));
      for (size_t v = 0; v < f.values.size(); ++v) a->SetValue(vtkIdType(v), int(f.values[v]));
      cell_data.AddArray(a);
    } else {
      vtkNew<vtkDoubleArray> a;
      a->SetName(f.name.c_str());
      a->SetNumberOfComponents(f.components);
      a->SetNumberOfTuples(vtkIdType(cells));
      for (size_t v = 0; v < f.values.size(); ++v) a->SetValue(vtkIdType(v), f.values[v]);
      if (f.components == 9)
        cell_data.SetTensors(a);
      else
        cell_data.AddArray(a);
    }
  }
}

vtkSmartPointer<vtkUnstructuredGrid> single_type_grid(vtkPoints* points,
                                                      vtkIdTypeArray* connectivity, int cell_type,
                                                      int corners) {
  const vtkIdType n = connectivity->GetNumberOfValues() / corners;
  vtkNew<vtkIdTypeArray> offsets;
  offsets->SetNumberOfValues(n + 1);
  for (vtkIdType i = 0; i <= n; ++i) offsets->SetValue(i, corners * i);
  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, connectivity);
  vtkNew<vtkUnsignedCharArray> types;
  types->SetNumberOfValues(n);
  types->FillValue(static_cast<unsigned char>(cell_type));
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->SetPoints(points);
  grid->SetCells(types, cells);
  return grid;
}

void check_field_sizes(const std::vector<CellField>& fields, size_t n, const char* who,
                       const char* what) {
  for (const auto& f : fields)
    if (f.values.size() != n * size_t(f.components))
      throw InternalError(std::string(who) + ": field '" + f.name + "' has " +
                          std::to_string(f.values.size()) + " values for " + std::to_string(n) +
                          " " + what);
}

vtkSmartPointer<vtkUnstructuredGrid> cell_grid(const Points& V, const Index* ids, size_t cells,
                                               int cell_type, int corners, const char* who,
                                               const char* cell) {
  const size_t n = cells * size_t(corners);
  if (n > 0 && (*std::min_element(ids, ids + n) < 0 || *std::max_element(ids, ids + n) >= V.rows()))
    throw InternalError(std::string(who) + ": a " + cell + " corner is not one of the " +
                        std::to_string(V.rows()) + " points");
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(vtkIdType(V.rows()));
  for (Eigen::Index p = 0; p < V.rows(); ++p) points->SetPoint(p, V(p, 0), V(p, 1), V(p, 2));
  vtkNew<vtkIdTypeArray> connectivity;
  connectivity->SetNumberOfValues(vtkIdType(n));
  for (size_t i = 0; i < n; ++i) connectivity->SetValue(vtkIdType(i), vtkIdType(ids[i]));
  return single_type_grid(points, connectivity, cell_type, corners);
}

vtkSmartPointer<vtkUnstructuredGrid> hexahedron_grid(vtkPoints* points,
                                                     vtkIdTypeArray* connectivity) {
  return single_type_grid(points, connectivity, VTK_HEXAHEDRON, 8);
}

}  // namespace octometric::io::detail
