#include "io/write_surface_vtp.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>

#include <vector>

#include "core/error.hpp"
#include "io/write_vtk_xml.hpp"

namespace octometric::io {
namespace {

vtkNew<vtkDoubleArray> vector_array(const char* name, const Points& values) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(3);
  a->SetNumberOfTuples(values.rows());
  for (Eigen::Index i = 0; i < values.rows(); ++i)
    a->SetTuple3(i, values(i, 0), values(i, 1), values(i, 2));
  return a;
}

vtkNew<vtkDoubleArray> scalar_array(const char* name, const Eigen::VectorXd& values) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfTuples(values.size());
  for (Eigen::Index i = 0; i < values.size(); ++i) a->SetValue(i, values[i]);
  return a;
}

}  // namespace

void write_surface_vtp(const std::filesystem::path& path, const surface::PreparedSurface& surf,
                       const surface::PatchSplit& split,
                       const curvature::VertexCurvature& curvature) {
  const auto& mesh = split.mesh;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(mesh.V.rows());
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i)
    points->SetPoint(i, mesh.V(i, 0), mesh.V(i, 1), mesh.V(i, 2));

  // Feature edges are given on the welded vertices; draw each on the first split copy.
  std::vector<Index> vertex2split(surf.mesh.V.rows(), -1);
  for (Index s = Index(split.split2vertex.size()) - 1; s >= 0; --s)
    vertex2split[split.split2vertex[s]] = s;

  vtkNew<vtkCellArray> lines;
  const auto& fe = surf.features.edges;
  for (Eigen::Index e = 0; e < fe.rows(); ++e) {
    const vtkIdType ids[2] = {vertex2split[fe(e, 0)], vertex2split[fe(e, 1)]};
    lines->InsertNextCell(2, ids);
  }
  vtkNew<vtkCellArray> polys;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const vtkIdType ids[3] = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
    polys->InsertNextCell(3, ids);
  }

  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetLines(lines);
  poly->SetPolys(polys);

  auto normals = vector_array("Normals", curvature.normal);
  poly->GetPointData()->SetNormals(normals);
  poly->GetPointData()->AddArray(scalar_array("k1", curvature.k1));
  poly->GetPointData()->AddArray(scalar_array("k2", curvature.k2));
  poly->GetPointData()->AddArray(vector_array("t1", curvature.t1));
  poly->GetPointData()->AddArray(vector_array("t2", curvature.t2));
  vtkNew<vtkIntArray> source;
  source->SetName("vertex_id");
  source->SetNumberOfTuples(Eigen::Index(split.split2vertex.size()));
  for (size_t i = 0; i < split.split2vertex.size(); ++i)
    source->SetValue(vtkIdType(i), split.split2vertex[i]);
  poly->GetPointData()->AddArray(source);

  // Cell order in vtkPolyData: lines first, then polygons.
  const vtkIdType n_cells = fe.rows() + mesh.F.rows();
  vtkNew<vtkIntArray> patch;
  patch->SetName("patch");
  patch->SetNumberOfTuples(n_cells);
  vtkNew<vtkDoubleArray> dihedral;
  dihedral->SetName("feature_angle_deg");
  dihedral->SetNumberOfTuples(n_cells);
  for (vtkIdType e = 0; e < fe.rows(); ++e) {
    patch->SetValue(e, -1);
    dihedral->SetValue(e, surf.features.angle_deg[size_t(e)]);
  }
  for (vtkIdType f = 0; f < mesh.F.rows(); ++f) {
    patch->SetValue(fe.rows() + f, surf.patches.tri2patch[size_t(f)]);
    dihedral->SetValue(fe.rows() + f, 0.0);
  }
  poly->GetCellData()->AddArray(patch);
  poly->GetCellData()->AddArray(dihedral);

  vtkNew<vtkXMLPolyDataWriter> writer;
  detail::write_vtk_xml(*writer, poly, path);
}

}  // namespace octometric::io
