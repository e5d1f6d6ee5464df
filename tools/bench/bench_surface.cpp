// Surface-stage benchmark: read + weld + curvature on a generated 1M-triangle torus
// (binary STL), against VTK's vtkSTLReader + vtkCleanPolyData on the same file in the
// same run. Each variant runs in a forked child so its peak RSS is its own; each is
// repeated and the median reported.
//   bench_surface [--triangles N] [--repeat K] [--out report.json]
#include <sys/wait.h>
#include <unistd.h>
#include <vtkCleanPolyData.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkSTLReader.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "core/memory.hpp"
#include "core/stopwatch.hpp"
#include "curvature/estimate_curvatures.hpp"
#include "in_child.hpp"
#include "shapes/shapes.hpp"
#include "surface/clean.hpp"
#include "surface/read_stl.hpp"
#include "surface/weld.hpp"

using namespace octometric;
using nlohmann::json;
using octometric::bench::in_child;

namespace {

json run_octometric(const std::filesystem::path& stl) {
  json r;
  Stopwatch total, w;
  auto mesh = surface::read_stl(stl);
  r["read_s"] = w.seconds();
  w.restart();
  const double diag = bounding_box(mesh.V).diagonal();
  auto welded = surface::weld_vertices(mesh, 1e-7 * diag);
  surface::remove_degenerate_triangles(welded.mesh, 1e-20 * diag * diag);
  r["weld_s"] = w.seconds();
  r["peak_rss_read_weld_mb"] = peak_rss_mb();
  w.restart();
  const auto k = curvature::estimate_curvatures(welded.mesh);
  r["curvature_s"] = w.seconds();
  r["total_s"] = total.seconds();
  r["vertices"] = welded.mesh.num_vertices();
  r["triangles"] = welded.mesh.num_triangles();
  r["k1_check"] = k.k1.size() ? k.k1[0] : 0.0;
  return r;
}

json run_vtk(const std::filesystem::path& stl) {
  json r;
  Stopwatch total, w;
  vtkNew<vtkSTLReader> reader;
  reader->SetFileName(stl.c_str());
  reader->MergingOff();  // welding is timed separately, by vtkCleanPolyData
  reader->Update();
  r["read_s"] = w.seconds();
  w.restart();
  vtkNew<vtkCleanPolyData> clean;
  clean->SetInputConnection(reader->GetOutputPort());
  clean->ToleranceIsAbsoluteOff();
  clean->SetTolerance(1e-7);
  clean->Update();
  r["weld_s"] = w.seconds();
  r["total_s"] = total.seconds();
  r["peak_rss_read_weld_mb"] = peak_rss_mb();
  r["vertices"] = clean->GetOutput()->GetNumberOfPoints();
  r["triangles"] = clean->GetOutput()->GetNumberOfPolys();
  return r;
}

double median_of(const json& runs, const char* key) {
  std::vector<double> v;
  for (const auto& r : runs) v.push_back(r.at(key).get<double>());
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  long triangles = 1'000'000;
  int repeat = 3;
  std::string out_path = "bench_surface.json";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--triangles")
      triangles = std::stol(argv[i + 1]);
    else if (key == "--repeat")
      repeat = std::stoi(argv[i + 1]);
    else if (key == "--out")
      out_path = argv[i + 1];
  }
  // Torus with n_u = 2 n_v: 2 n_u n_v = triangles.
  const int n_v = std::max(3, int(std::lround(std::sqrt(double(triangles) / 4.0))));
  const int n_u = 2 * n_v;
  const auto stl = std::filesystem::temp_directory_path() /
                   ("octometric-bench-torus-" + std::to_string(getpid()) + ".stl");
  surface::write_stl_binary(stl, shapes::torus(3.0, 1.0, n_u, n_v));

  json ours = json::array(), vtk = json::array();
  for (int k = 0; k < repeat; ++k) {
    ours.push_back(in_child([&] { return run_octometric(stl); }));
    vtk.push_back(in_child([&] { return run_vtk(stl); }));
  }
  std::filesystem::remove(stl);

  const long tris = ours[0]["triangles"].get<long>();
  json report;
  report["benchmark"] = "surface";
  report["input"] = {{"shape", "torus R=3 r=1"}, {"n_u", n_u}, {"n_v", n_v}, {"triangles", tris}};
  report["repeat"] = repeat;
  report["octometric"] = {{"read_s", median_of(ours, "read_s")},
                          {"weld_s", median_of(ours, "weld_s")},
                          {"curvature_s", median_of(ours, "curvature_s")},
                          {"total_s", median_of(ours, "total_s")},
                          {"read_weld_s", median_of(ours, "read_s") + median_of(ours, "weld_s")},
                          {"triangles_per_s", double(tris) / median_of(ours, "total_s")},
                          {"peak_rss_mb", median_of(ours, "peak_rss_mb")},
                          {"peak_rss_read_weld_mb", median_of(ours, "peak_rss_read_weld_mb")},
                          {"vertices", ours[0]["vertices"]},
                          {"runs", ours}};
  report["vtk"] = {{"read_s", median_of(vtk, "read_s")},
                   {"weld_s", median_of(vtk, "weld_s")},
                   {"read_weld_s", median_of(vtk, "total_s")},
                   {"peak_rss_mb", median_of(vtk, "peak_rss_mb")},
                   {"peak_rss_read_weld_mb", median_of(vtk, "peak_rss_read_weld_mb")},
                   {"vertices", vtk[0]["vertices"]},
                   {"runs", vtk}};
  report["ratio_peak_rss_read_weld_octometric_over_vtk"] =
      median_of(ours, "peak_rss_read_weld_mb") / median_of(vtk, "peak_rss_read_weld_mb");
  report["ratio_vtk_over_octometric_read_weld"] =
      median_of(vtk, "total_s") / (median_of(ours, "read_s") + median_of(ours, "weld_s"));
  std::ofstream(out_path) << report.dump(2) << "\n";
  std::cout << report.dump(2) << "\n";
  return 0;
}
