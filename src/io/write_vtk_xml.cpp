#include "io/write_vtk_xml.hpp"

#include <vtkCellArray.h>
#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkUnsignedCharArray.h>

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

vtkSmartPointer<vtkUnstructuredGrid> hexahedron_grid(vtkPoints* points,
                                                     vtkIdTypeArray* connectivity) {
  return single_type_grid(points, connectivity, VTK_HEXAHEDRON, 8);
}

}  // namespace octometric::io::detail
