#pragma once
// Internal to io: writes a VTK data object with an XML writer, atomically (a temporary
// file beside `path`, renamed into place), binary appended data.
#include <vtkDataObject.h>
#include <vtkDataSetAttributes.h>
#include <vtkIdTypeArray.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLWriter.h>

#include <filesystem>
#include <vector>

#include "core/types.hpp"
#include "io/write_octree_vtu.hpp"

namespace octometric::io::detail {

/// Throws octometric::Error naming `path` if the writer fails; leaves no temporary.
void write_vtk_xml(vtkXMLWriter& writer, vtkDataObject* data, const std::filesystem::path& path);

/// Adds every field to `cell_data` as an array of `cells` tuples: Int32 for integer
/// fields, Float64 otherwise, a 9-component Float64 field as the Tensors. The sizes must
/// have been checked by the caller.
void add_cell_fields(vtkDataSetAttributes& cell_data, const std::vector<CellField>& fields,
                     size_t cells);

/// An unstructured grid of cells of one VTK type with `corners` points each:
/// `connectivity` holds `corners` point ids per cell, VTK order.
vtkSmartPointer<vtkUnstructuredGrid> single_type_grid(vtkPoints* points,
                                                      vtkIdTypeArray* connectivity, int cell_type,
                                                      int corners);

/// Throws InternalError "<who>: field '<name>' has <k> values for <n> <what>" unless every
/// field holds n × components values.
void check_field_sizes(const std::vector<CellField>& fields, size_t n, const char* who,
                       const char* what);

/// An unstructured grid over the points `V` of `cells` cells of one VTK type with
/// `corners` points each, cell c's point ids at ids[corners · c, corners · (c + 1)) (the
/// data of a row-major #cells × corners matrix), VTK order. Throws InternalError
/// "<who>: a <cell> corner is not one of the <#V> points" for an id out of range.
vtkSmartPointer<vtkUnstructuredGrid> cell_grid(const Points& V, const Index* ids, size_t cells,
                                               int cell_type, int corners, const char* who,
                                               const char* cell);

/// An unstructured grid of hexahedra: `connectivity` holds 8 point ids per cell, VTK order.
vtkSmartPointer<vtkUnstructuredGrid> hexahedron_grid(vtkPoints* points,
                                                     vtkIdTypeArray* connectivity);

}  // namespace octometric::io::detail
