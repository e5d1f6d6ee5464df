// The TetGen stage on the torus case's own field (cases/torus: graded sizes, a surface
// much finer than them): the acceptance figures of the `tet` command (edge length / field
// size: median in [0.8, 1.25], 90% in [0.5, 2]), every tet valid, the volume of the
// solid, and the uniform mesh at the field's smallest size with more tets.
#include <catch2/catch.hpp>
#include <filesystem>

#include "metric/field.hpp"
#include "pipeline/commands.hpp"
#include "pipeline/driver.hpp"
#include "temp_dir.hpp"

using namespace octometric;

namespace {

struct TorusCase {
  testing::TempDir t{"tet-torus"};
  std::filesystem::path input =
      std::filesystem::path(OCTOMETRIC_SOURCE_DIR) / "cases" / "torus" / "input.stl";
  pipeline::PipelineOptions options;
  std::unique_ptr<metric::MetricField> field;
  pipeline::SurfaceStage surface;
  TorusCase() {
    options.threads = 2;
    pipeline::run_command(input, t / "run", options);
    field =
        std::make_unique<metric::MetricField>(metric::MetricField::load(t / "run" / "field.omf"));
    Summary s;
    surface =
        std::move(*pipeline::run_pipeline(input, pipeline::Stage::surface, options, s).surface);
  }
};

const TorusCase& torus_case() {
  static const TorusCase c;
  return c;
}

double enclosed_volume(const surface::TriangleMesh& m) {
  double v = 0;
  for (Index f = 0; f < m.num_triangles(); ++f)
    v += Vec3(m.V.row(m.F(f, 0))).dot(Vec3(m.V.row(m.F(f, 1))).cross(Vec3(m.V.row(m.F(f, 2))))) / 6;
  return v;
}

}  // namespace

TEST_CASE("tet stage on the torus case's graded field: the acceptance figures") {
  const TorusCase& c = torus_case();
  Summary summary;
  const pipeline::TetStage stage =
      pipeline::run_tet_stage(c.surface.surface.mesh, *c.field, c.options);
  stage.record(summary);
  const auto& s = stage.stats;
  WARN("torus adapted: " << s.tets << " tets; edge ratio median " << s.edge_ratio.median
                         << ", in [0.5, 2] " << s.ratio_within_half_double << "; min dihedral "
                         << s.min_dihedral_deg.min << "; quality mean " << s.mean_ratio.mean);
  CHECK(s.non_positive == 0);
  CHECK(s.edge_ratio.median >= 0.8);
  CHECK(s.edge_ratio.median <= 1.25);
  CHECK(s.ratio_within_half_double >= 0.9);
  // The coarsened surface is inscribed in the input: less volume, never more; chords of
  // the field's curvature size (θ = π/8 per edge) on the tube of radius 1 lose about 5%.
  const double v = enclosed_volume(c.surface.surface.mesh);
  CHECK(s.volume <= v * (1 + 1e-9));
  CHECK(s.volume >= 0.93 * v);
  // The field is graded (mildly at the nodes: 0.39 on the surface, about 0.52 deep inside).
  const auto [lo, hi] = std::minmax_element(stage.node_target.begin(), stage.node_target.end());
  CHECK(*hi > 1.2 * *lo);
  CHECK(*lo == Approx(stage.uniform_size).epsilon(0.05));
  CHECK(summary.at("tet.elements") == s.tets);

  SECTION("uniform mode at the field's smallest size gives more tets") {
    pipeline::PipelineOptions uniform = c.options;
    uniform.tet.uniform = true;
    Summary us;
    const pipeline::TetStage u = pipeline::run_tet_stage(c.surface.surface.mesh, *c.field, uniform);
    u.record(us);
    WARN("torus uniform at " << u.uniform_size << ": " << u.stats.tets << " tets, median ratio "
                             << u.stats.edge_ratio.median);
    CHECK(u.stats.non_positive == 0);
    CHECK(u.stats.tets > s.tets);
    CHECK(u.stats.edge_ratio.median >= 0.8);
    CHECK(u.stats.edge_ratio.median <= 1.25);
    CHECK(us.at("tet.mode") == "uniform");
  }
}
