#include "pipeline/driver.hpp"

#include <cmath>

#include "core/assert.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "core/option_error.hpp"
#include "core/stopwatch.hpp"
#include "hexmesh/budget.hpp"
#include "io/read_surface.hpp"
#include "metric/predicted_elements.hpp"

namespace octometric::pipeline {
namespace {

// Records a stage's figures and prints its progress line.
template <typename StageResult>
void report(const StageResult& stage, Summary& summary) {
  stage.record(summary);
  stage.log();
}

// The BVH over the prepared surface, built once (records timing.bvh_s).
const spatial::TriangleBVH& bvh_of(PipelineRun& run, Summary& summary) {
  if (!run.bvh) {
    const Stopwatch watch;
    run.bvh = std::make_unique<spatial::TriangleBVH>(run.surface->surface.mesh);
    summary.set("timing.bvh_s", watch.seconds());
  }
  return *run.bvh;
}

// The stages that make the field, up to `last` (at most metric).
void run_field_stages(PipelineRun& run, Stage last, const PipelineOptions& options,
                      Summary& summary) {
  if (last >= Stage::octree && !run.octree) {
    const auto& bvh = bvh_of(run, summary);
    report(run.octree.emplace(run_octree_stage(*run.surface, bvh, options)), summary);
  }
  if (last >= Stage::skeleton && !run.skeleton)
    report(run.skeleton.emplace(run_skeleton_stage(*run.octree, *run.bvh, options)), summary);
  if (last >= Stage::sizing && !run.sizing)
    report(run.sizing.emplace(
               run_sizing_stage(*run.surface, *run.octree, *run.bvh, *run.skeleton, options)),
           summary);
  if (last >= Stage::metric && !run.metric)
    report(run.metric.emplace(run_metric_stage(*run.surface, *run.octree, *run.bvh, *run.skeleton,
                                               *run.sizing, options)),
           summary);
}

// The tet stage; TetGen's complaints about the surface name the input.
TetStage tet_stage_of(const PipelineRun& run, const PipelineOptions& options) {
  try {
    return run_tet_stage(run.surface->surface.mesh, run.field(), options);
  } catch (const BadInput& e) {
    throw BadInput(run.source + ": " + e.what());
  }
}

// The field must have been built on this solid: at least inside its octree's root.
void check_inside_field(const PipelineRun& run, const std::filesystem::path& field_path) {
  const Box3 solid = bounding_box(run.surface->surface.mesh.V);
  const octree::Frame& frame = run.field().frame();
  const Vec3 root_max = frame.origin + Vec3::Constant(frame.root_size);
  if (solid.empty() || (solid.min.array() < frame.origin.array()).any() ||
      (solid.max.array() > root_max.array()).any())
    throw BadInput(run.source + ": the surface's bounding box is not inside the octree of " +
                   field_path.string() + ": not the surface the field was built from");
}

constexpr double kBudgetTolerance = 0.05;  // inside / target within 5 %: no further pass
constexpr int kBudgetPasses = 3;           // hex stages at most for a target

// `to` takes `from`'s field, `from` left empty (a MetricField moves, it is not assigned).
void move_field(std::optional<metric::MetricField>& to, std::optional<metric::MetricField>& from) {
  to.reset();
  if (from) to.emplace(std::move(*from));
  from.reset();
}

// The hex stage on the field scaled by s (s² M in run.scaled_field unless s = 1).
HexStage hex_stage_at(PipelineRun& run, double s, const spatial::TriangleBVH& bvh,
                      const Box3& solid, const PipelineOptions& options, HexBudget budget) {
  run.scaled_field.reset();
  if (s != 1) run.scaled_field.emplace(run.field().scaled_lengths(s));
  budget.predicted *= s * s * s;
  budget.scale = s;
  return run_hex_stage(run.hex_field(), bvh, solid, options, budget);
}

// With hex.target-elements: budget_scale's first guess, then up to kBudgetPasses hex
// stages, each rescaling the last by (target / inside)^(1/3) (the inside count goes as
// s³: the grid's cells per axis and the metric lengths both scale by s), until one is
// within kBudgetTolerance; the closest pass is kept (its field in run.scaled_field).
HexStage budgeted_hex_stage(PipelineRun& run, const metric::PredictedElements& predicted,
                            const spatial::TriangleBVH& bvh, const Box3& solid,
                            const PipelineOptions& options, const Stopwatch& watch) {
  const double target = double(options.hex.target_elements);
  if (!(predicted.count > 0))
    throw BadInput(run.source + ": --hex.target-elements: the field predicts no hexes inside " +
                   "the solid (is the surface closed?)");
  const hexmesh::BudgetScale first =
      hexmesh::budget_scale(run.field(), solid, predicted, options.hex);
  HexBudget budget;
  budget.predicted = predicted.count;
  std::optional<HexStage> best;
  std::optional<metric::MetricField> best_field;
  double s = first.scale;
  for (int pass = 0; pass < kBudgetPasses; ++pass) {
    HexStage stage = hex_stage_at(run, s, bvh, solid, options, budget);
    const double inside = double(stage.after.hexes);
    budget.scales.push_back(s);
    budget.inside.push_back(stage.after.hexes);
    log_line("hex", "budget pass " + std::to_string(pass + 1) + ": field scaled by " +
                        std::to_string(s) + ", " + std::to_string(stage.after.hexes) +
                        " inside for the target " + std::to_string(options.hex.target_elements));
    if (!best || std::abs(std::log(inside / target)) <
                     std::abs(std::log(double(best->after.hexes) / target))) {
      best.emplace(std::move(stage));
      move_field(best_field, run.scaled_field);
    }
    if (std::abs(inside / target - 1) <= kBudgetTolerance) break;
    s *= inside > 0 ? std::cbrt(target / inside) : 2.0;
  }
  move_field(run.scaled_field, best_field);
  best->budget.scales = budget.scales;
  best->budget.inside = budget.inside;
  best->budget.seconds = watch.seconds() - best->seconds;
  return std::move(*best);
}

// The hex stage, after N* (the metric stage's, or computed on a saved field: it needs the
// solid, the BVH) and, with hex.target-elements, on the field scaled to the budget.
HexStage hex_stage_of(PipelineRun& run, const PipelineOptions& options, Summary& summary) {
  const auto& bvh = bvh_of(run, summary);
  const Box3 solid = bounding_box(run.surface->surface.mesh.V);
  const Stopwatch watch;
  const metric::PredictedElements predicted =
      run.metric ? run.metric->predicted : metric::predicted_elements(run.field(), bvh);
  if (options.hex.target_elements > 0)
    return budgeted_hex_stage(run, predicted, bvh, solid, options, watch);
  HexBudget budget;
  budget.predicted = predicted.count;
  budget.seconds = watch.seconds();
  return run_hex_stage(run.field(), bvh, solid, options, budget);
}

// The body-fitted mesh; it needs a closed surface (the projection and the inside test).
HexFitStage hexfit_stage_of(PipelineRun& run, const PipelineOptions& options, Summary& summary) {
  const auto& surface = run.surface->surface;
  if (surface.topology.open_edges > 0 || surface.topology.nonmanifold_edges > 0)
    throw BadInput(run.source + ": --hex.fit: the surface is not closed (" +
                   std::to_string(surface.topology.open_edges) + " open and " +
                   std::to_string(surface.topology.nonmanifold_edges) +
                   " non-manifold edges); a body-fitted mesh needs a closed solid");
  return run_hexfit_stage(run.hex_field(), *run.hex, surface, bvh_of(run, summary), options);
}

}  // namespace

std::string_view to_string(Stage stage) {
  static constexpr EnumName<Stage> kNames[] = {
      {Stage::surface, "surface"}, {Stage::octree, "octree"}, {Stage::skeleton, "skeleton"},
      {Stage::sizing, "sizing"},   {Stage::metric, "metric"}, {Stage::hex, "hex"},
      {Stage::tet, "tet"}};
  return enum_name(kNames, stage);
}

const metric::MetricField& PipelineRun::field() const {
  OM_ASSERT(metric || saved_field, "no field: neither the metric stage nor a saved field");
  return metric ? metric->field : *saved_field;
}

const metric::MetricField& PipelineRun::hex_field() const {
  return scaled_field ? *scaled_field : field();
}

PipelineRun run_pipeline(const surface::TriangleMesh& input, const std::string& source, Stage last,
                         const PipelineOptions& options, Summary& summary) {
  options.validate();
  PipelineRun run;
  run.source = source;
  const Stopwatch watch;
  run.surface = std::make_unique<SurfaceStage>(run_surface_stage(input, options, source));
  report(*run.surface, summary);
  summary.set("timing.surface_s", watch.seconds());
  continue_pipeline(run, last, options, summary);
  return run;
}

PipelineRun run_pipeline(const std::filesystem::path& input, Stage last,
                         const PipelineOptions& options, Summary& summary) {
  options.validate();
  const Stopwatch watch;
  const surface::TriangleMesh mesh = io::read_surface(input);
  const double read_s = watch.seconds();
  summary.set("timing.read_s", read_s);
  log_line("read", input.string() + ": " + std::to_string(mesh.num_triangles()) + " triangles in " +
                       std::to_string(read_s) + " s");
  return run_pipeline(mesh, input.string(), last, options, summary);
}

void continue_pipeline(PipelineRun& run, Stage last, const PipelineOptions& options,
                       Summary& summary) {
  OM_ASSERT(run.surface, "the surface stage runs first");
  const bool consumer = last == Stage::hex || last == Stage::tet;
  if (!(consumer && run.saved_field))
    run_field_stages(run, consumer ? Stage::metric : last, options, summary);
  if (last == Stage::hex && !run.hex)
    report(run.hex.emplace(hex_stage_of(run, options, summary)), summary);
  if (last == Stage::hex && options.hex.fit && !run.hexfit)
    report(run.hexfit.emplace(hexfit_stage_of(run, options, summary)), summary);
  if (last == Stage::tet && !run.tet) report(run.tet.emplace(tet_stage_of(run, options)), summary);
}

PipelineRun run_on_saved_field(const std::filesystem::path& field_path,
                               const std::filesystem::path& surface_path, Stage last,
                               const PipelineOptions& options, Summary& summary) {
  options.validate();
  const Stopwatch watch;
  metric::MetricField field = metric::MetricField::load(field_path);
  summary.set("timing.load_field_s", watch.seconds());
  summary.set("field", field_path.string());
  log_line(to_string(last),
           field_path.string() + ": " + std::to_string(field.tree().size()) + " leaves");
  PipelineRun run = run_pipeline(surface_path, Stage::surface, options, summary);
  run.saved_field.emplace(std::move(field));
  check_inside_field(run, field_path);
  continue_pipeline(run, last, options, summary);
  return run;
}

}  // namespace octometric::pipeline
