// Octree benchmark: surface stage + octree build (curvature refinement, balance,
// classification, separation) on a generated 1M-triangle torus and on a case file at a
// fine h_min; plus 2:1 balance alone on an unbalanced tree refined around the surface.
// Each run is a forked child so its peak RSS is its own.
//   bench_octree [--case cases/wj-narrow/input.stl] [--case-h-min H]
//                [--case-curvature-deg DEG] [--torus-fine-deg DEG] [--out report.json]
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "core/angles.hpp"
#include "core/log.hpp"
#include "core/memory.hpp"
#include "core/stopwatch.hpp"
#include "in_child.hpp"
#include "io/read_surface.hpp"
#include "octree/build_octree.hpp"
#include "pipeline/driver.hpp"
#include "shapes/shapes.hpp"

using namespace octometric;
using nlohmann::json;
using octometric::bench::in_child;

namespace {

json build(const surface::TriangleMesh& mesh, const pipeline::PipelineOptions& options) {
  Summary summary;
  Stopwatch w;
  auto stages = pipeline::run_pipeline(mesh, "bench", pipeline::Stage::surface, options, summary);
  const double surface_s = w.seconds();
  const double rss_before = current_rss_mb();
  w.restart();
  pipeline::continue_pipeline(stages, pipeline::Stage::octree, options, summary);
  const auto& oct = *stages.octree;
  const double octree_s = w.seconds();
  json r = summary.json()["octree"];
  r["timing"] = summary.json()["timing"];
  r["surface_s"] = surface_s;
  r["octree_s"] = octree_s;
  r["leaves_per_s"] = double(oct.octree.tree.size()) / octree_s;
  r["rss_before_octree_mb"] = rss_before;
  r["peak_rss_mb_at_end"] = peak_rss_mb();
  r["bytes_per_leaf_peak"] =
      (peak_rss_mb() - rss_before) * 1024.0 * 1024.0 / double(oct.octree.tree.size());
  r["triangles"] = mesh.num_triangles();
  return r;
}

// Refine every leaf the surface crosses down to `level`, without balancing; then time
// balance(face) alone.
json balance_only(const surface::TriangleMesh& mesh, int level) {
  spatial::TriangleBVH bvh(mesh);
  const auto frame = octree::Frame::around(bounding_box(mesh.V), 0.05);
  octree::LinearOctree tree;
  std::vector<char> crosses{1};
  for (int l = 0; l < level; ++l) {
    std::vector<char> mark(size_t(tree.size()));
    for (Index i = 0; i < tree.size(); ++i) mark[size_t(i)] = crosses[size_t(i)];
    const auto remap = tree.refine(mark);
    crosses.assign(size_t(tree.size()), 0);
    for (Index i = 0; i < tree.size(); ++i)
      if (mark[size_t(remap.new2old[size_t(i)])])
        crosses[size_t(i)] = bvh.any_triangle_overlaps(frame.cell_box(tree.leaf(i)));
  }
  json r;
  r["leaves_before"] = tree.size();
  Stopwatch w;
  tree.balance(octree::Connectivity::face);
  const double s = w.seconds();
  r["balance_s"] = s;
  r["leaves_after"] = tree.size();
  r["leaves_per_s"] = double(tree.size()) / s;
  r["balanced"] = tree.is_balanced(octree::Connectivity::face);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  std::string case_path, out_path = "bench_octree.json";
  double case_h_min = 0, case_curvature_deg = 22.5, torus_fine_deg = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--case")
      case_path = argv[i + 1];
    else if (key == "--case-h-min")
      case_h_min = std::stod(argv[i + 1]);
    else if (key == "--case-curvature-deg")
      case_curvature_deg = std::stod(argv[i + 1]);
    else if (key == "--torus-fine-deg")
      torus_fine_deg = std::stod(argv[i + 1]);
    else if (key == "--out")
      out_path = argv[i + 1];
  }
  set_log_quiet(true);
  json report;
  report["benchmark"] = "octree";
  const auto torus = shapes::torus(3.0, 1.0, 1000, 500);
  pipeline::PipelineOptions defaults;
  report["torus_1m_default"] = in_child([&] { return build(torus, defaults); });
  if (torus_fine_deg > 0) {
    // A large tree driven by curvature alone: θ small, h_min well below θ r.
    pipeline::PipelineOptions fine;
    fine.octree.curvature_angle = to_radians(torus_fine_deg);
    fine.octree.h_min = 0.002;
    report["torus_fine_deg"] = torus_fine_deg;
    report["torus_1m_fine"] = in_child([&] { return build(torus, fine); });
  }
  report["balance_only_torus_level9"] = in_child([&] { return balance_only(torus, 9); });
  if (!case_path.empty()) {
    pipeline::PipelineOptions fine;
    fine.octree.h_min = case_h_min;
    fine.octree.curvature_angle = to_radians(case_curvature_deg);
    report["case_curvature_deg"] = case_curvature_deg;
    report["case"] = case_path;
    report["case_fine"] = in_child([&] { return build(io::read_surface(case_path), fine); });
  }
  std::ofstream(out_path) << report.dump(2) << "\n";
  std::cout << report.dump(2) << "\n";
  return 0;
}
