// `octometric run --hex.grid` and `octometric hex`: overlay.vtu, hex_interior.vtu and
// hex_interior_before.vtu as VTK reads them, the hex summary keys, the same figures from
// a saved field as from the run and for 1 and 2 threads, and the exit codes and one-line
// errors of bad options and bad input, with nothing left behind.
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_runner.hpp"
#include "metric/field.hpp"
#include "shapes/shapes.hpp"
#include "surface/read_stl.hpp"

using namespace octometric;
using octometric::testing::quote;
using octometric::testing::read_file;
using octometric::testing::read_summary;
using octometric::testing::run_cli;
using octometric::testing::TempDir;

namespace {

// The hex stage's figures without its timings.
nlohmann::json hex_figures(const nlohmann::json& summary) {
  nlohmann::json h = summary["hex"];
  if (h.contains("refinement"))
    for (auto& step : h["refinement"]["steps"]) step.erase("seconds");
  if (h.contains("relocation_levels"))
    for (auto& level : h["relocation_levels"]) level.erase("seconds");
  return h;
}

struct Vtu {
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  vtkUnstructuredGrid* grid = nullptr;
  explicit Vtu(const std::filesystem::path& path) {
    reader->SetFileName(path.c_str());
    reader->Update();
    grid = reader->GetOutput();
  }
};

// A torus, its `run --hex.grid 20` (the metric with the hex stage), shared by the tests.
struct TorusRun {
  TempDir t{"cli-hex"};
  std::filesystem::path stl = t / "torus.stl", dir = t / "run";
  testing::CliResult result;
  TorusRun() {
    surface::write_stl_binary(stl, shapes::torus(2.0, 0.5, 32, 16));
    result = run_cli("run " + quote(stl) + " --out " + quote(dir) +
                     " --hex.grid 20 --metric.gradation 0.3 --threads 2");
  }
};

const TorusRun& torus_run() {
  static const TorusRun run;
  return run;
}

}  // namespace

TEST_CASE("run --hex.grid 20 writes overlay.vtu, hex_interior.vtu and the hex summary keys") {
  const TorusRun& run = torus_run();
  INFO(run.result.err);
  REQUIRE(run.result.exit_code == 0);
  for (const char* f : {"field.omf", "metric.vtu", "overlay.vtu", "hex_interior.vtu",
                        "hex_interior_before.vtu", "summary.json"})
    CHECK(std::filesystem::exists(run.dir / f));
  CHECK(run.result.err.find("[hex]") != std::string::npos);

  const auto s = read_summary(run.dir);
  const auto& h = s["hex"];
  CHECK(h["grid"] == 20);
  CHECK(h["vertices"] == 21 * 21 * 21);
  CHECK(h["elements"] == 20 * 20 * 20);
  const long inside = h["elements_inside"];
  CHECK(inside > 0);
  CHECK(h["elements_inside_before"].get<long>() > 0);
  CHECK(h["inverted_inside"] == 0);
  CHECK(h["min_scaled_jacobian"].get<double>() > 0);
  CHECK(h["mean_scaled_jacobian"].get<double>() >= h["min_scaled_jacobian"].get<double>());
  CHECK(h["mean_scaled_jacobian"].get<double>() <= 1);
  for (const char* key : {"metric_length_in_range", "metric_length_in_range_before"}) {
    CHECK(h[key].get<double>() >= 0);
    CHECK(h[key].get<double>() <= 1);
  }
  CHECK(h["relax_iterations"].get<int>() >= 1);
  CHECK(h.contains("converged"));
  CHECK(h.contains("max_relative_move"));
  CHECK(!h.contains("refinement"));
  CHECK(s["timing"].contains("hex_s"));
  CHECK(s["memory"].contains("hex_peak_rss_mb"));

  const Vtu overlay(run.dir / "overlay.vtu");
  REQUIRE(overlay.grid->GetNumberOfCells() == 8000);
  CHECK(overlay.grid->GetNumberOfPoints() == 9261);
  CHECK(overlay.grid->GetCellType(0) == VTK_HEXAHEDRON);
  CHECK(overlay.grid->GetCellType(7999) == VTK_HEXAHEDRON);
  for (const char* name : {"scaled_jacobian", "inside", "level"})
    REQUIRE(overlay.grid->GetCellData()->GetArray(name) != nullptr);
  long flagged = 0;
  vtkDataArray* flags = overlay.grid->GetCellData()->GetArray("inside");
  for (vtkIdType c = 0; c < 8000; ++c) flagged += long(flags->GetTuple1(c));
  CHECK(flagged == inside);
  CHECK(overlay.grid->GetCellData()->GetArray("level")->GetRange()[1] == 0);

  const Vtu interior(run.dir / "hex_interior.vtu");
  REQUIRE(interior.grid->GetNumberOfCells() == inside);
  CHECK(interior.grid->GetNumberOfPoints() < 9261);
  CHECK(interior.grid->GetCellData()->GetArray("inside")->GetRange()[0] == 1);
  CHECK(interior.grid->GetCellData()->GetArray("scaled_jacobian")->GetRange()[0] ==
        Approx(h["min_scaled_jacobian"].get<double>()));

  // The inside hexes of the grid before relocation: a grid of cubes here.
  const Vtu before(run.dir / "hex_interior_before.vtu");
  REQUIRE(before.grid->GetNumberOfCells() == h["elements_inside_before"].get<long>());
  CHECK(before.grid->GetNumberOfPoints() < 9261);
  CHECK(before.grid->GetCellType(0) == VTK_HEXAHEDRON);
  for (const char* name : {"scaled_jacobian", "inside", "level"})
    REQUIRE(before.grid->GetCellData()->GetArray(name) != nullptr);
  CHECK(before.grid->GetCellData()->GetArray("inside")->GetRange()[0] == 1);
  CHECK(before.grid->GetCellData()->GetArray("scaled_jacobian")->GetRange()[0] ==
        Approx(h["min_scaled_jacobian_before"].get<double>()));
  CHECK(h["min_scaled_jacobian_before"].get<double>() == Approx(1));

  // Without a hex key, `run` stops at the metric as before.
  const auto plain = run_cli("run " + quote(run.stl) + " --out " + quote(run.t / "plain") +
                             " --octree.h-max 1 --quiet");
  REQUIRE(plain.exit_code == 0);
  CHECK(plain.err.empty());
  CHECK(!std::filesystem::exists(run.t / "plain" / "overlay.vtu"));
  CHECK(!read_summary(run.t / "plain").contains("hex"));
}

TEST_CASE("hex from the saved field gives run's figures, the same for 1 and 2 threads") {
  const TorusRun& run = torus_run();
  REQUIRE(run.result.exit_code == 0);
  const auto field = quote(run.dir / "field.omf");
  // The same surface options as the run (none given) and the same hex options.
  for (const int threads : {1, 2}) {
    const auto dir = run.t / ("hex" + std::to_string(threads));
    const auto r = run_cli("hex " + field + " --surface " + quote(run.stl) + " --out " +
                           quote(dir) + " --hex.grid 20 --threads " + std::to_string(threads));
    INFO(threads << " thread(s): " << r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(r.err.find("[hex]") != std::string::npos);
    for (const char* f :
         {"overlay.vtu", "hex_interior.vtu", "hex_interior_before.vtu", "summary.json"})
      CHECK(std::filesystem::exists(dir / f));
    CHECK(!std::filesystem::exists(dir / "field.omf"));
    const auto s = read_summary(dir);
    CHECK(s["threads"] == threads);
    CHECK(hex_figures(s) == hex_figures(read_summary(run.dir)));
    CHECK(read_file(dir / "overlay.vtu") == read_file(run.dir / "overlay.vtu"));
    CHECK(read_file(dir / "hex_interior.vtu") == read_file(run.dir / "hex_interior.vtu"));
    CHECK(read_file(dir / "hex_interior_before.vtu") ==
          read_file(run.dir / "hex_interior_before.vtu"));
  }
}

TEST_CASE("hex --hex.solver: picard by default, jacobi on request, recorded in the summary") {
  const TorusRun& run = torus_run();
  REQUIRE(run.result.exit_code == 0);
  const auto picard = read_summary(run.dir)["hex"];
  CHECK(picard["solver"] == "picard");
  CHECK(picard["converged"] == true);
  CHECK(picard["linear_iterations"].get<long>() > 0);
  CHECK(picard["relocation_history"].size() == picard["relax_iterations"].get<size_t>());
  const auto dir = run.t / "jacobi";
  const auto r = run_cli("hex " + quote(run.dir / "field.omf") + " --surface " + quote(run.stl) +
                         " --out " + quote(dir) + " --hex.grid 20 --hex.solver jacobi --quiet");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto jacobi = read_summary(dir)["hex"];
  CHECK(jacobi["solver"] == "jacobi");
  CHECK(jacobi["linear_iterations"] == 0);
  // The sweep needs many more iterations than the solves (or stops at the cap).
  CHECK(jacobi["relax_iterations"].get<int>() > 5 * picard["relax_iterations"].get<int>());
}

TEST_CASE("hex --hex.refine: a coarse grid pillowed, diced and relocated") {
  const TorusRun& run = torus_run();
  REQUIRE(run.result.exit_code == 0);
  const auto dir = run.t / "refined";
  std::ofstream(run.t / "refine.ini") << "[hex]\nrefine = 1\nmax-iterations = 50\n";
  const auto r = run_cli("hex " + quote(run.dir / "field.omf") + " --surface " + quote(run.stl) +
                         " --out " + quote(dir) + " --config " + quote(run.t / "refine.ini"));
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto s = read_summary(dir);
  const auto& h = s["hex"];
  CHECK(h["grid"] == 5);  // the coarse grid
  CHECK(h["refine"] == 1);
  CHECK(h["relax_iterations"].get<int>() <= 50);
  const auto& ref = h["refinement"];
  CHECK(ref["marked"].get<long>() > 0);
  CHECK(ref["pillowed"].get<long>() > 0);
  CHECK(ref["diced"] == 1);
  CHECK(ref["steps"].size() == 2);  // pillow 1, dice 1
  CHECK(h["elements"] == ref["elements_after"]);
  CHECK(h["elements"].get<long>() == 8 * (125 + ref["pillowed"].get<long>()));
  CHECK(h["elements_inside"].get<long>() > 0);
  const Vtu overlay(dir / "overlay.vtu");
  CHECK(overlay.grid->GetNumberOfCells() == h["elements"].get<long>());
  CHECK(overlay.grid->GetCellData()->GetArray("level")->GetRange()[1] == 1);
}

TEST_CASE("hex refuses bad options and bad input with one line and leaves nothing") {
  const TorusRun& run = torus_run();
  REQUIRE(run.result.exit_code == 0);
  const auto& t = run.t;
  const auto out = t / "bad-out";
  const auto field = quote(run.dir / "field.omf");
  const auto surface = " --surface " + quote(run.stl);
  std::ofstream(t / "not.omf") << "not a field";
  std::ofstream(t / "junk.stl") << "solid junk\nfacet normal oops\n";
  surface::write_stl_binary(t / "far.stl", shapes::icosphere(1.0, 1, Vec3(100, 0, 0)));
  std::ofstream(t / "bad.ini") << "[hex]\nrelax = 0\n";
  struct Case {
    std::string args;
    int exit_code;
    std::string names;  ///< the message must contain this
  };
  const std::vector<Case> cases = {
      {"hex " + field + " --out " + quote(out), 2, "--surface"},
      {"hex" + surface + " --out " + quote(out), 2, "FIELD"},
      {"hex " + field + surface, 2, "--out"},
      {"hex " + quote(t / "not.omf") + surface + " --out " + quote(out), 3, "not.omf"},
      {"hex " + quote(t / "missing.omf") + surface + " --out " + quote(out), 3, "missing.omf"},
      {"hex " + field + " --surface " + quote(t / "junk.stl") + " --out " + quote(out), 3,
       "junk.stl"},
      {"hex " + field + " --surface " + quote(t / "none.stl") + " --out " + quote(out), 3,
       "none.stl"},
      {"hex " + field + " --surface " + quote(t / "far.stl") + " --out " + quote(out), 3,
       "far.stl"},
      {"hex " + field + surface + " --out " + quote(out) + " --hex.relax 0", 2, "--hex.relax"},
      {"hex " + field + surface + " --out " + quote(out) + " --hex.inside middle", 2,
       "--hex.inside"},
      {"hex " + field + surface + " --out " + quote(out) + " --hex.grid -1", 2, "--hex.grid"},
      {"hex " + field + surface + " --out " + quote(out) + " --hex.interpolation cubic", 2,
       "--hex.interpolation"},
      {"hex " + field + surface + " --out " + quote(out) + " --hex.solver newton", 2,
       "--hex.solver"},
      {"hex " + field + surface + " --out " + quote(out) + " --hex.grid-from-field --hex.refine 1",
       2, "--hex.grid-from-field: not with --hex.refine 1"},
      {"hex " + field + surface + " --out " + quote(out) + " --config " + quote(t / "bad.ini"), 2,
       "--hex.relax"},
      {"hex " + field + surface + " --out " + quote(out) + " --hex.refine 1 --hex.max-hexes 500", 4,
       "--hex.max-hexes"},
      {"run " + quote(run.stl) + " --out " + quote(out) + " --hex.grid 801", 2, "--hex.grid"},
      {"hex " + field + surface + " --out " + quote(out) + " --hex.target-elements -5", 2,
       "--hex.target-elements = -5"},
      {"run " + quote(run.stl) + " --out " + quote(out) +
           " --hex.grid 20 --hex.target-elements 900",
       2, "--hex.target-elements: not with a fixed --hex.grid 20"},
  };
  for (const auto& c : cases) {
    const auto r = run_cli(c.args + " --quiet");
    INFO(c.args << "\n" << r.err);
    CHECK(r.exit_code == c.exit_code);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(r.err.find(c.names) != std::string::npos);
    CHECK(!std::filesystem::exists(out));
  }
  const auto help = run_cli("hex --help");
  CHECK(help.exit_code == 0);
  CHECK(help.out.find("--surface") != std::string::npos);
  CHECK(help.out.find("--hex.refine-threshold") != std::string::npos);
  CHECK(run_cli("--help").out.find("hex FIELD.omf --surface INPUT") != std::string::npos);
}

TEST_CASE("run and hex --hex.target-elements land the inside hexes near the target") {
  const TorusRun& run = torus_run();
  REQUIRE(run.result.exit_code == 0);
  const Index target = 3000;
  const auto dir = run.t / "budget";
  // No grid given: target-elements implies the field-sized grid.
  const auto r = run_cli("run " + quote(run.stl) + " --out " + quote(dir) +
                         " --metric.gradation 0.3 --hex.max-iterations 200 --hex.target-elements " +
                         std::to_string(target));
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.find("x the target 3000") != std::string::npos);
  const auto s = read_summary(dir);
  const auto& h = s["hex"];
  const double predicted = s["metric"]["predicted_hexes"].get<double>();
  CHECK(predicted > 0);
  CHECK(h["grid_from_field"] == true);
  CHECK(h["target_elements"] == target);
  const double scale = h["field_scale"].get<double>();
  CHECK(h["predicted_hexes"].get<double>() ==
        Approx(predicted * scale * scale * scale).epsilon(1e-12));
  const double inside = h["elements_inside"].get<double>();
  CHECK(inside / double(target) == Approx(1).margin(0.25));
  CHECK(h["inside_to_target"].get<double>() == Approx(inside / double(target)));
  CHECK(h["inside_to_predicted"].get<double>() ==
        Approx(inside / h["predicted_hexes"].get<double>()));
  CHECK(h["budget_passes"].get<int>() >= 1);
  CHECK(h["budget_passes"].get<int>() <= 3);
  CHECK(h["budget_inside"].back().get<double>() > 0);
  // field.omf is the field the hex stage meshed: its scale recorded.
  const auto field = metric::MetricField::load(dir / "field.omf");
  CHECK(field.scale() == scale);
  // The hex command on the saved (scaled) field, with the target again: it computes N*
  // from the field and the surface, and lands as near; without a target it records the
  // same N* as the run's hex stage.
  const auto again = run.t / "budget-hex";
  const auto rh = run_cli(
      "hex " + quote(dir / "field.omf") + " --surface " + quote(run.stl) + " --out " +
      quote(again) + " --hex.max-iterations 200 --hex.target-elements " + std::to_string(target));
  INFO(rh.err);
  REQUIRE(rh.exit_code == 0);
  const auto sh = read_summary(again);
  CHECK(sh["hex"]["elements_inside"].get<double>() / double(target) == Approx(1).margin(0.25));
  CHECK(sh["hex"]["field_scale"].get<double>() == Approx(1).margin(0.2));
  const auto plain = run.t / "budget-plain";
  const auto rp =
      run_cli("hex " + quote(dir / "field.omf") + " --surface " + quote(run.stl) + " --out " +
              quote(plain) + " --hex.grid-from-field --hex.max-iterations 0");
  REQUIRE(rp.exit_code == 0);
  const auto sp = read_summary(plain);
  CHECK(sp["hex"]["predicted_hexes"].get<double>() ==
        Approx(h["predicted_hexes"].get<double>()).epsilon(1e-9));
  CHECK(sp["hex"]["field_scale"] == 1);
}
