// Every shared model builds an octree and a skeleton with default options; its leaf
// count, level histogram, class counts, skeleton counts and median thickness match the
// figures stored in octree_expected.json (written only by tools/bless_models.py),
// within the file's tolerances; τ is positive and finite on every interior and
// boundary leaf and no larger than the bounding-box diagonal; the metric field is SPD on
// every leaf with either diffusion scheme.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/log.hpp"
#include "io/read_surface.hpp"
#include "metric/build_metric.hpp"
#include "pipeline/driver.hpp"

using namespace octometric;

TEST_CASE("every shared model builds its stored octree and skeleton") {
  set_log_quiet(true);
  std::ifstream in(std::filesystem::path(OCTOMETRIC_SOURCE_DIR) /
                   "tests/models/octree_expected.json");
  REQUIRE(in);
  const auto expected = nlohmann::json::parse(in);
  const double tol_leaves = expected["tolerance"]["leaves"];
  const double tol_classes = expected["tolerance"]["classes"];
  const double tol_levels = expected["tolerance"]["levels"];
  const double tol_skeleton = expected["tolerance"]["skeleton"];
  const double tol_thickness = expected["tolerance"]["thickness"];
  auto near = [](double got, double want, double rel) {
    return std::abs(got - want) <= rel * std::max(want, 20.0);
  };
  for (const auto& [name, fig] : expected["models"].items()) {
    INFO(name);
    pipeline::PipelineOptions options;
    Summary summary;
    const auto mesh = io::read_surface(std::filesystem::path(OCTOMETRIC_MODELS_DIR) / name);
    auto run = pipeline::run_pipeline(mesh, name, pipeline::Stage::octree, options, summary);
    const auto& surface = *run.surface;
    const auto& stage = *run.octree;
    const auto got = summary.json()["octree"];
    CHECK(stage.octree.tree.is_valid());
    CHECK(stage.octree.tree.is_balanced(octree::Connectivity::face));
    CHECK(near(got["leaves"], fig["leaves"], tol_leaves));
    for (const char* c : {"boundary", "interior", "exterior"}) {
      INFO(c << ": " << got[c] << " vs " << fig[c]);
      CHECK(near(got[c], fig[c], tol_classes));
    }
    const auto& lv = fig["levels"];
    REQUIRE(got["levels"].size() == lv.size());
    for (size_t l = 0; l < lv.size(); ++l) {
      INFO("level " << l << ": " << got["levels"][l] << " vs " << lv[l]);
      CHECK(near(got["levels"][l], lv[l], tol_levels));
    }

    pipeline::continue_pipeline(run, pipeline::Stage::skeleton, options, summary);
    const auto& skel = *run.skeleton;
    const auto& sj = summary.json();
    for (const auto& [key, where] :
         {std::pair{"skeleton_cells", "cells"}, std::pair{"skeleton_kept", "kept"}}) {
      INFO(key << ": " << sj["skeleton"][where] << " vs " << fig[key]);
      CHECK(near(sj["skeleton"][where], fig[key], tol_skeleton));
    }
    const double median = sj["thickness"]["median"], want = fig["thickness_median"];
    CHECK(std::abs(median - want) <= tol_thickness * want);
    CHECK(sj["skeleton"]["kept"].get<double>() >= 1);
    const double diagonal = bounding_box(mesh.V).diagonal();
    const auto& tau = skel.skeleton.thickness;
    for (size_t i = 0; i < tau.size(); ++i) {
      if (stage.octree.cell_class[i] == octree::CellClass::exterior) continue;
      if (!(std::isfinite(tau[i]) && tau[i] > 0 && tau[i] <= diagonal)) {
        FAIL_CHECK("leaf " << i << ": τ = " << tau[i]);
        break;
      }
    }

    // The metric: SPD on every leaf, with either diffusion scheme.
    const metric::SurfaceGeometry geometry{*run.bvh, surface.split.mesh, surface.curvature};
    for (auto d : {metric::Diffusion::log_euclidean, metric::Diffusion::euclidean}) {
      options.metric.diffusion = d;
      metric::MetricReport report;
      const auto metrics =
          metric::build_metric(stage.octree, geometry, tau, options.metric, report);
      INFO(metric::to_string(d));
      CHECK(report.spd_violations == 0);
      Index not_spd = 0;
      for (const auto& m : metrics) not_spd += !m.is_spd();
      CHECK(not_spd == 0);
    }
  }
}
