// The surface stage's figures depend on the surface only: not on the order of the input
// triangles, not on where the vertices sit in the file, not on the thread count.
#include <omp.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <tuple>

#include "core/log.hpp"
#include "pipeline/driver.hpp"
#include "shapes/shapes.hpp"

using namespace octometric;

namespace {

// A soup (three fresh vertices per triangle, as STL gives) with triangles in `order`.
surface::TriangleMesh soup(const surface::TriangleMesh& m, const std::vector<Index>& order) {
  surface::TriangleMesh s;
  s.V.resize(3 * Eigen::Index(order.size()), 3);
  s.F.resize(Eigen::Index(order.size()), 3);
  for (size_t i = 0; i < order.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      s.V.row(Eigen::Index(3 * i + c)) = m.V.row(m.F(order[i], c));
      s.F(Eigen::Index(i), c) = Index(3 * i + c);
    }
  return s;
}

nlohmann::json figures(const Summary& s) {
  auto j = s.json();
  j.erase("timing");
  auto genus = j["surface"]["genus"].get<std::vector<int>>();
  std::sort(genus.begin(), genus.end());  // components are listed by lowest triangle
  j["surface"]["genus"] = genus;
  return j;
}

// Position + normal (rounded): a vertex split between patches has one normal per patch.
using Key = std::tuple<double, double, double, long, long, long>;

// Curvature by (position, normal) so vertex numbering does not matter.
std::map<Key, std::pair<double, double>> curvature_by_position(const pipeline::SurfaceStage& st) {
  std::map<Key, std::pair<double, double>> out;
  const auto& m = st.split.mesh;
  for (Index f = 0; f < m.num_triangles(); ++f)
    for (int c = 0; c < 3; ++c) {
      const Index v = m.F(f, c);
      const auto n = st.curvature.normal.row(v);
      out[{m.V(v, 0), m.V(v, 1), m.V(v, 2), std::lround(n(0) * 1e6), std::lround(n(1) * 1e6),
           std::lround(n(2) * 1e6)}] = {st.curvature.k1[v], st.curvature.k2[v]};
    }
  return out;
}

}  // namespace

TEST_CASE("surface stage figures do not depend on triangle order or thread count") {
  // Two components with features and curved patches: a torus and a box beside it.
  const auto mesh = shapes::concatenate(shapes::torus(3.0, 1.0, 60, 30),
                                        shapes::box(Vec3(5, -1, -1), Vec3(7, 1, 2), 4));
  std::vector<Index> order(size_t(mesh.num_triangles()));
  std::iota(order.begin(), order.end(), 0);
  const auto in_order = soup(mesh, order);
  std::mt19937 rng(12345);
  for (size_t i = order.size() - 1; i > 0; --i) std::swap(order[i], order[rng() % (i + 1)]);
  const auto shuffled = soup(mesh, order);

  set_log_quiet(true);
  pipeline::PipelineOptions options;
  Summary a, b, c;
  omp_set_num_threads(1);
  const auto sa = pipeline::run_surface_stage(in_order, options, "a");
  omp_set_num_threads(2);
  const auto sb = pipeline::run_surface_stage(in_order, options, "b");
  const auto sc = pipeline::run_surface_stage(shuffled, options, "c");
  sa.record(a);
  sb.record(b);
  sc.record(c);

  CHECK(a.at("surface.components") == 2);
  CHECK(a.at("surface.patches") == 7);  // torus + 6 box faces
  CHECK(figures(a) == figures(b));
  CHECK(figures(a).dump() == figures(b).dump());
  // Shuffled: every count is the same; curvature statistics to rounding.
  auto fa = figures(a), fc = figures(c);
  CHECK(fa["surface"] == fc["surface"]);
  for (const char* k : {"abs_k1_median", "abs_k1_p95", "abs_k1_max"})
    CHECK(fa["curvature"][k].get<double>() ==
          Approx(fc["curvature"][k].get<double>()).margin(1e-12));

  // Per vertex: bit-identical across thread counts, equal to rounding across orders.
  CHECK((sa.curvature.k1.array() == sb.curvature.k1.array()).all());
  CHECK((sa.curvature.t1.array() == sb.curvature.t1.array()).all());
  const auto ka = curvature_by_position(sa), kc = curvature_by_position(sc);
  REQUIRE(ka.size() == kc.size());
  double worst = 0;
  for (auto ia = ka.begin(), ic = kc.begin(); ia != ka.end(); ++ia, ++ic) {
    REQUIRE(ia->first == ic->first);
    worst = std::max({worst, std::abs(ia->second.first - ic->second.first),
                      std::abs(ia->second.second - ic->second.second)});
  }
  CAPTURE(worst);
  CHECK(worst < 1e-12);
}
