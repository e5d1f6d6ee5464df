#include "io/read_surface.hpp"

#include <vtkCellArray.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "surface/read_obj.hpp"
#include "surface/read_off.hpp"
#include "surface/read_ply.hpp"
#include "surface/read_stl.hpp"

namespace octometric::io {

void check_input_file(const std::filesystem::path& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw BadInput(path.string() + ": no such file");
  if (std::filesystem::is_directory(status))
    throw BadInput(path.string() + ": is a directory, not a surface file");
  if (!std::filesystem::is_regular_file(status))
    throw BadInput(path.string() + ": not a regular file");
  if (std::filesystem::file_size(path, ec) == 0 || ec)
    throw BadInput(path.string() + ": empty file");
}

surface::TriangleMesh read_vtp(const std::filesystem::path& path) {
  check_input_file(path);
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(path.c_str());
  // VTK reports parse problems through its error observer and leaves an empty output;
  // CanReadFile rejects anything that is not VTK XML PolyData up front.
  if (!reader->CanReadFile(path.c_str()))
    throw BadInput(path.string() + ": not a VTK XML PolyData (.vtp) file");
  reader->GlobalWarningDisplayOff();
  reader->Update();
  if (reader->GetErrorCode() != 0)
    throw BadInput(path.string() + ": VTK XML reader failed (corrupt or truncated file)");
  vtkPolyData* poly = reader->GetOutput();
  if (!poly || !poly->GetPoints()) throw BadInput(path.string() + ": no points in the file");

  surface::TriangleMesh mesh;
  const vtkIdType n_points = poly->GetNumberOfPoints();
  mesh.V.resize(n_points, 3);
  for (vtkIdType i = 0; i < n_points; ++i) {
    double p[3];
    poly->GetPoint(i, p);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw BadInput(path.string() + ": point " + std::to_string(i) +
                     " has a NaN or infinite coordinate");
    mesh.V.row(i) << p[0], p[1], p[2];
  }
  std::vector<Index> tris;
  auto add = [&](Index a, Index b, Index c) {
    tris.push_back(a);
    tris.push_back(b);
    tris.push_back(c);
  };
  auto check_id = [&](vtkIdType id) {
    if (id < 0 || id >= n_points)
      throw BadInput(path.string() + ": cell refers to point " + std::to_string(id) + " of " +
                     std::to_string(n_points));
    return static_cast<Index>(id);
  };
  vtkNew<vtkIdList> ids;
  vtkCellArray* polys = poly->GetPolys();
  for (polys->InitTraversal(); polys->GetNextCell(ids);) {
    const vtkIdType n = ids->GetNumberOfIds();
    for (vtkIdType k = 1; k + 1 < n; ++k)
      add(check_id(ids->GetId(0)), check_id(ids->GetId(k)), check_id(ids->GetId(k + 1)));
  }
  vtkCellArray* strips = poly->GetStrips();
  for (strips->InitTraversal(); strips->GetNextCell(ids);) {
    const vtkIdType n = ids->GetNumberOfIds();
    for (vtkIdType k = 0; k + 2 < n; ++k) {
      const Index a = check_id(ids->GetId(k)), b = check_id(ids->GetId(k + 1)),
                  c = check_id(ids->GetId(k + 2));
      if (k % 2 == 0)
        add(a, b, c);
      else
        add(b, a, c);
    }
  }
  mesh.F = Eigen::Map<Triangles>(tris.data(), Eigen::Index(tris.size() / 3), 3);
  return mesh;
}

surface::TriangleMesh read_surface(const std::filesystem::path& path) {
  check_input_file(path);
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".stl") return surface::read_stl(path);
  if (ext == ".obj") return surface::read_obj(path);
  if (ext == ".off") return surface::read_off(path);
  if (ext == ".ply") return surface::read_ply(path);
  if (ext == ".vtp") return read_vtp(path);
  throw BadInput(path.string() + ": unknown file extension '" + ext +
                 "' (expected .stl, .obj, .off, .ply or .vtp)");
}

}  // namespace octometric::io
