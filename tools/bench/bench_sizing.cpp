// Size sources and exports benchmark (issue 7): for each input, in its own forked child,
// the surface, octree and skeleton stages (timed, not the subject), then the time of each
// size source alone — Zhu's fixed size (on patch 0), curvature and proximity functions;
// Quadros's skeleton, curvature and curve source points, each with the Lipschitz filter —
// then the metric stage with all of them, the conforming tetrahedralisation of the solid
// leaves and each export format (bytes and seconds; on the first input only: the text
// formats run to gigabytes), with peak RSS.
//   bench_sizing [--inputs FILE[=INI],FILE[=INI],... (cases/wj-narrow/input.stl with its
//                 case.ini, and ../shared/models/horse_loop2_1m5.ply when present)]
//                [--no-exports] [--no-proximity] [--quick] [--out FILE (bench_sizing.json)]
// --no-proximity: leave Zhu's proximity function out (and out of the all-sources metric).
// --quick: cases/wj-wide only, no exports (a check that the driver works).
#include <omp.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "command_line.hpp"
#include "core/log.hpp"
#include "core/stopwatch.hpp"
#include "in_child.hpp"
#include "octree/tetrahedralise.hpp"
#include "pipeline/driver.hpp"
#include "pipeline/export_field.hpp"
#include "sizing/lattice.hpp"
#include "sizing/quadros_size_field.hpp"
#include "sizing/zhu_sizes.hpp"

using namespace octometric;
using nlohmann::json;
using octometric::bench::in_child;
using octometric::bench::rss;

namespace {

struct Input {
  std::filesystem::path file, ini;
};

json zhu_json(const sizing::ZhuSourceReport& r) {
  return {{"entities", r.entities},
          {"points", r.points},
          {"min_source_size", r.min_size},
          {"rays", r.rays},
          {"facets", r.facets},
          {"hits", r.hits},
          {"edge_sources", r.edge_sources},
          {"sources_s", r.sources_s},
          {"radiate_s", r.radiate_s},
          {"seconds", r.sources_s + r.radiate_s}};
}

json bench_input(const Input& input, const pipeline::PipelineOptions& base, bool exports,
                 bool proximity, const std::filesystem::path& scratch) {
  json r;
  r["input"] = input.file.filename().string();
  Summary summary;
  Stopwatch w;
  auto stages = pipeline::run_pipeline(input.file, pipeline::Stage::surface, base, summary);
  const auto& surface = *stages.surface;
  r["triangles"] = surface.surface.mesh.num_triangles();
  r["surface_s"] = w.seconds();
  w.restart();
  pipeline::continue_pipeline(stages, pipeline::Stage::octree, base, summary);
  const auto& oct = *stages.octree;
  r["octree_s"] = w.seconds();
  r["leaves"] = oct.octree.tree.size();
  w.restart();
  pipeline::continue_pipeline(stages, pipeline::Stage::skeleton, base, summary);
  const auto& skel = *stages.skeleton;
  r["skeleton_s"] = w.seconds();
  r["threads"] = omp_get_max_threads();

  w.restart();
  const sizing::Lattice lattice = sizing::make_lattice(oct.octree);
  r["lattice_s"] = w.seconds();
  Index solid = 0;
  for (const char s : lattice.solid) solid += s;
  r["solid_leaves"] = solid;
  r["face_pairs"] = Index(lattice.pairs.size());

  // Zhu, one function at a time.
  const sizing::ZhuInputs inputs{surface.split.mesh, surface.surface.patches.tri2patch,
                                 surface.curvature,  oct.octree.h_max,
                                 stages.bvh.get(),   oct.octree.h_min};
  sizing::ZhuOptions zhu;
  zhu.fixed = {"patch:0:" + std::to_string(2 * oct.octree.h_min)};
  json z;
  {
    sizing::ZhuSourceReport rep;
    sizing::fixed_size_field(lattice, inputs, zhu, &rep);
    z["fixed"] = zhu_json(rep);
  }
  {
    sizing::ZhuSourceReport rep;
    sizing::curvature_size_field(lattice, inputs, zhu, &rep);
    z["curvature"] = zhu_json(rep);
  }
  if (proximity) {
    sizing::ZhuSourceReport rep;
    sizing::proximity_size_field(lattice, inputs, zhu, &rep);
    z["proximity"] = zhu_json(rep);
  }
  r["zhu"] = z;

  // Quadros, one source type at a time (each with interpolation and the Lipschitz filter).
  const sizing::QuadrosGeometry geometry{oct.octree,           skel.skeleton,
                                         surface.surface.mesh, surface.surface.features,
                                         surface.split.mesh,   surface.curvature};
  json q;
  for (const char* type : {"skeleton", "curvature", "curve"}) {
    sizing::QuadrosOptions o;
    o.skeleton_sources = std::string(type) == "skeleton";
    o.curvature_sources = std::string(type) == "curvature";
    o.curve_sources = std::string(type) == "curve";
    sizing::QuadrosReport rep;
    w.restart();
    sizing::quadros_size_field(geometry, o, rep, &lattice);
    q[type] = {{"seconds", w.seconds()},
               {"sources", rep.sources},
               {"curves", rep.curves},
               {"sources_s", rep.sources_s},
               {"interpolate_s", rep.interpolate_s},
               {"lipschitz_s", rep.lipschitz_s},
               {"lipschitz_rounds", rep.lipschitz.rounds},
               {"violations_before", rep.lipschitz.violations_before},
               {"violations_after_filters", rep.lipschitz.violations_after_filters},
               {"exact_step", rep.lipschitz.exact_step},
               {"min_size", rep.min_size},
               {"max_size", rep.max_size}};
  }
  r["quadros"] = q;

  // The metric stage without and with every source.
  w.restart();
  pipeline::continue_pipeline(stages, pipeline::Stage::metric, base, summary);
  r["metric_plain_s"] = w.seconds();
  pipeline::PipelineOptions all = base;
  all.sizing.zhu = zhu;
  all.sizing.zhu.curvature = true;
  all.sizing.zhu.proximity = proximity;
  all.sizing.quadros.skeleton_sources = all.sizing.quadros.curvature_sources =
      all.sizing.quadros.curve_sources = true;
  Summary with;
  w.restart();
  // The same run from its skeleton on, with every source on.
  stages.sizing.reset();
  stages.metric.reset();
  pipeline::continue_pipeline(stages, pipeline::Stage::metric, all, with);
  const auto& met = *stages.metric;
  r["metric_all_sources_s"] = w.seconds();
  r["sizing_s"] = with.at("timing.sizing_s");
  r["provenance"] = with.at("metric.provenance");
  r["lowered_by_sources"] = with.at("metric.lowered_by_sources");

  if (exports) {
    pipeline::ExportOptions e;  // every format, solid leaves, tensors
    Summary s;
    w.restart();
    pipeline::export_field(met.field, scratch / "export", e, s);
    r["export_s"] = w.seconds();
    r["export"] = s.at("export");
    std::filesystem::remove_all(scratch / "export");
  }
  r["after"] = rss();
  return r;
}

std::vector<Input> parse_inputs(const std::string& text) {
  std::vector<Input> out;
  std::stringstream s(text);
  for (std::string item; std::getline(s, item, ',');) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    out.push_back(eq == std::string::npos ? Input{item, {}}
                                          : Input{item.substr(0, eq), item.substr(eq + 1)});
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path root = OCTOMETRIC_SOURCE_DIR;
  std::vector<Input> inputs{
      {root / "cases/wj-narrow/input.stl", root / "cases/wj-narrow/case.ini"}};
  const auto horse = root / "../shared/models/horse_loop2_1m5.ply";
  if (std::filesystem::exists(horse)) inputs.push_back({horse, {}});
  bool exports = true, proximity = true;
  std::string out_path = "bench_sizing.json";
  std::vector<std::string> args(argv + 1, argv + argc);
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& key = args[i];
    if (key == "--no-exports") {
      exports = false;
    } else if (key == "--no-proximity") {
      proximity = false;
    } else if (key == "--quick") {
      inputs = {{root / "cases/wj-wide/input.stl", root / "cases/wj-wide/case.ini"}};
      exports = false;
    } else if (i + 1 < args.size() && key == "--inputs") {
      inputs = parse_inputs(args[++i]);
    } else if (i + 1 < args.size() && key == "--out") {
      out_path = args[++i];
    } else {
      std::cerr << "bench_sizing: unknown option or missing value: " << key << "\n";
      return 2;
    }
  }
  set_log_quiet(true);
  const std::filesystem::path scratch =
      std::filesystem::temp_directory_path() / ("bench_sizing." + std::to_string(getpid()));
  std::filesystem::create_directories(scratch);
  json report;
  report["benchmark"] = "sizing";
  report["hardware_threads"] = int(sysconf(_SC_NPROCESSORS_ONLN));
  json runs = json::array();
  for (const auto& input : inputs) {
    std::cerr << "bench_sizing: " << input.file << "\n";
    // The input's options through the tool's own parser (its INI as --config).
    std::vector<std::string> cli = {"octometric", "run", input.file.string(), "--out", "unused"};
    if (!input.ini.empty()) {
      cli.push_back("--config");
      cli.push_back(input.ini.string());
    }
    std::vector<const char*> cargv;
    for (const auto& s : cli) cargv.push_back(s.c_str());
    json one;
    try {
      const auto inv = app::parse_command_line(int(cargv.size()), cargv.data());
      const bool first = &input == &inputs.front();
      one = in_child(
          [&] { return bench_input(input, inv.options, exports && first, proximity, scratch); });
    } catch (const std::exception& e) {
      one["error"] = e.what();
    }
    runs.push_back(one);
  }
  report["runs"] = runs;
  std::filesystem::remove_all(scratch);
  std::ofstream(out_path) << report.dump(2) << "\n";
  std::cout << report.dump(2) << "\n";
  for (const auto& one : runs)
    if (one.contains("error")) return 1;
  return 0;
}
