#include "pipeline/run_octree.hpp"

#include <cstdio>

#include "core/log.hpp"
#include "core/output_files.hpp"
#include "core/stopwatch.hpp"
#include "io/write_octree_vtu.hpp"
#include "io/write_surface_vtp.hpp"

namespace octometric::pipeline {
namespace {

std::string hex64(std::uint64_t v) {
  char buf[19];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

}  // namespace

OctreeStage run_octree_stage(const SurfaceStage& surface, const PipelineOptions& options,
                             Summary& summary) {
  Stopwatch watch;
  OctreeStage stage;
  stage.bvh = std::make_unique<spatial::TriangleBVH>(surface.surface.mesh);
  const double bvh_s = watch.seconds();

  // h_min / h_max resolve inside build_octree; the targets are clamped there as well, so
  // pass the curvature-only sizes here (clamped to the diagonal for infinite ones).
  const double diagonal = bounding_box(surface.surface.mesh.V).diagonal();
  const auto targets = octree::triangle_target_sizes(surface.split.mesh, surface.curvature,
                                                     options.octree.curvature_angle, 0.0, diagonal);
  stage.octree = octree::build_octree(*stage.bvh, targets, options.octree, stage.report);
  const auto& t = stage.octree;
  const auto& r = stage.report;

  Index counts[3] = {0, 0, 0};
  for (auto c : t.cell_class) ++counts[int(c)];
  summary.set("octree.leaves", t.tree.size());
  summary.set("octree.levels", t.tree.level_histogram());
  summary.set("octree.boundary", counts[int(octree::CellClass::boundary)]);
  summary.set("octree.interior", counts[int(octree::CellClass::interior)]);
  summary.set("octree.exterior", counts[int(octree::CellClass::exterior)]);
  summary.set("octree.h_min", t.h_min);
  summary.set("octree.h_max", t.h_max);
  summary.set("octree.finest_level", t.finest_level);
  summary.set("octree.coarsest_level", t.coarsest_level);
  summary.set("octree.root_size", t.frame.root_size);
  summary.set("octree.curvature_passes", r.curvature_passes);
  summary.set("octree.separation", options.octree.separation);
  summary.set("octree.separation_iterations", r.separation_iterations);
  summary.set("octree.separation_refined_per_iteration", r.separation_refined_per_iteration);
  summary.set("octree.separation_refined", r.separation_refined);
  summary.set("octree.separation_unresolved", r.separation_unresolved);
  summary.set("octree.max_leaves", r.max_leaves);
  summary.set("octree.checksum", hex64(t.tree.checksum()));
  summary.set("timing.bvh_s", bvh_s);
  summary.set("timing.octree_curvature_s", r.curvature_s);
  summary.set("timing.octree_balance_s", r.balance_s);
  summary.set("timing.octree_classify_s", r.classify_s);
  summary.set("timing.octree_separation_s", r.separation_s);
  summary.set("timing.octree_s", watch.seconds());
  log_line("octree", std::to_string(t.tree.size()) + " leaves (" + std::to_string(counts[2]) +
                         " boundary, " + std::to_string(counts[1]) + " interior, " +
                         std::to_string(counts[0]) + " exterior), " +
                         std::to_string(r.separation_iterations) + " separation iterations");
  return stage;
}

std::vector<io::CellField> octree_fields(const octree::Octree& t) {
  io::CellField cls{"class", 1, {}, true}, sep{"separation_refined", 1, {}, true};
  cls.values.reserve(t.cell_class.size());
  for (auto c : t.cell_class) cls.values.push_back(double(c));
  for (auto s : t.separation_refined) sep.values.push_back(double(s));
  return {cls, sep};
}

void run_octree_command(const std::filesystem::path& input, const std::filesystem::path& out_dir,
                        const PipelineOptions& options) {
  Summary summary;
  Stopwatch total;
  const SurfaceStage surface = read_and_run_surface(input, options, summary);
  const OctreeStage octree = run_octree_stage(surface, options, summary);
  OutputDirectory out(out_dir);
  out.create();
  Stopwatch watch;
  io::write_surface_vtp(out.file("surface.vtp"), surface.surface, surface.split, surface.curvature);
  io::write_octree_vtu(out.file("octree.vtu"), octree.octree.frame, octree.octree.tree,
                       octree_fields(octree.octree));
  finish_command(out, summary, input, total, watch);
}

}  // namespace octometric::pipeline
