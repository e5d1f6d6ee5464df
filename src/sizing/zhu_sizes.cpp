#include "sizing/zhu_sizes.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/assert.hpp"
#include "core/error.hpp"
#include "core/stopwatch.hpp"

namespace octometric::sizing {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double resolve_limit(double limit, const ZhuInputs& inputs) {
  const double l = limit > 0 ? limit : inputs.h_max;
  if (!(l > 0)) throw BadOption("sizing: a limit of 0 needs the octree's h_max (ZhuInputs::h_max)");
  return l;
}

double min_size(const std::vector<SourceEntity>& entities) {
  double m = kInf;
  for (const auto& e : entities) m = std::min(m, e.size);
  return m;
}

// Radiates `entities` onto the lattice's solid leaves and fills the report's common part.
std::vector<double> radiate_onto(const Lattice& lattice, std::vector<SourceEntity> entities,
                                 const Radiation& radiation, ZhuSourceReport& r) {
  r.limit = radiation.limit;
  r.min_size = min_size(entities);
  Stopwatch watch;
  const RadiationField field(std::move(entities), radiation);
  std::vector<double> out = radiate(field, lattice);
  r.radiate_s = watch.seconds();
  r.entities = field.entity_count();
  r.points = Index(std::count(lattice.solid.begin(), lattice.solid.end(), 1));
  return out;
}

}  // namespace

Radiation fixed_radiation(const ZhuInputs& inputs, const ZhuOptions& options) {
  return {options.fixed_growth, resolve_limit(options.fixed_limit, inputs), options.growth_law};
}
Radiation curvature_radiation(const ZhuInputs& inputs, const ZhuOptions& options) {
  return {options.curvature_growth, resolve_limit(options.curvature_limit, inputs),
          options.growth_law};
}
Radiation proximity_radiation(const ZhuInputs& inputs, const ZhuOptions& options) {
  return {options.proximity_growth, resolve_limit(options.proximity_limit, inputs),
          options.growth_law};
}

std::vector<SourceEntity> fixed_size_sources(const ZhuInputs& inputs, const FixedSize& fixed) {
  std::vector<SourceEntity> out;
  switch (fixed.kind) {
    case FixedSize::Kind::patches: {
      Index patches = 0;
      for (const Index p : inputs.tri2patch) patches = std::max(patches, p + 1);
      std::vector<char> chosen(size_t(patches), 0);
      for (const Index p : fixed.patches) {
        if (p < 0 || p >= patches)
          throw BadOption("--sizing.fixed: patch " + std::to_string(p) + " does not exist (" +
                          std::to_string(patches) + " patches, 0 to " +
                          std::to_string(patches - 1) + ")");
        chosen[size_t(p)] = 1;
      }
      const auto& m = inputs.mesh;
      OM_ASSERT(inputs.tri2patch.size() == size_t(m.num_triangles()), "tri2patch size");
      for (Index f = 0; f < m.num_triangles(); ++f)
        if (chosen[size_t(inputs.tri2patch[size_t(f)])])
          out.push_back(
              SourceEntity::triangle(m.corner(f, 0), m.corner(f, 1), m.corner(f, 2), fixed.size));
      break;
    }
    case FixedSize::Kind::box:
      out.push_back(SourceEntity::box(fixed.box, fixed.size));
      break;
    case FixedSize::Kind::points:
      for (const Vec3& p : read_points_file(fixed.file))
        out.push_back(SourceEntity::point(p, fixed.size));
      break;
  }
  return out;
}

std::vector<SourceEntity> curvature_sources(const ZhuInputs& inputs, double angle) {
  const auto& m = inputs.mesh;
  const auto& c = inputs.curvature;
  OM_ASSERT(c.k1.size() == m.num_vertices() && c.k2.size() == m.num_vertices(),
            "curvature_sources: curvature per vertex of the mesh");
  const double chord = 2 * std::sin(angle / 2);
  std::vector<SourceEntity> out(size_t(m.num_triangles()));
  for (Index f = 0; f < m.num_triangles(); ++f) {
    double rho = 0;
    for (int k = 0; k < 3; ++k) {
      const Index v = m.F(f, k);
      rho = std::max({rho, std::abs(c.k1[v]), std::abs(c.k2[v])});
    }
    // A flat triangle radiates nothing below any limit: +infinity, dropped by the field.
    const double s = rho > 0 && std::isfinite(rho) ? chord / rho : kInf;
    out[size_t(f)] = SourceEntity::triangle(m.corner(f, 0), m.corner(f, 1), m.corner(f, 2), s);
  }
  return out;
}

std::vector<double> fixed_size_field(const Lattice& lattice, const ZhuInputs& inputs,
                                     const ZhuOptions& options, ZhuSourceReport* report) {
  ZhuSourceReport r;
  Stopwatch watch;
  std::vector<SourceEntity> entities;
  for (const auto& text : options.fixed) {
    const auto more = fixed_size_sources(inputs, parse_fixed_size(text));
    entities.insert(entities.end(), more.begin(), more.end());
  }
  r.sources_s = watch.seconds();
  std::vector<double> out;
  if (options.fixed.empty()) {
    out.assign(lattice.point.size(), kInf);
  } else {
    out = radiate_onto(lattice, std::move(entities), fixed_radiation(inputs, options), r);
  }
  if (report) *report = r;
  return out;
}

std::vector<double> curvature_size_field(const Lattice& lattice, const ZhuInputs& inputs,
                                         const ZhuOptions& options, ZhuSourceReport* report) {
  ZhuSourceReport r;
  Stopwatch watch;
  auto entities = curvature_sources(inputs, options.curvature_angle);
  r.sources_s = watch.seconds();
  auto out = radiate_onto(lattice, std::move(entities), curvature_radiation(inputs, options), r);
  if (report) *report = r;
  return out;
}

std::vector<double> proximity_size_field(const Lattice& lattice, const ZhuInputs& inputs,
                                         const ZhuOptions& options, ZhuSourceReport* report) {
  ZhuSourceReport r;
  Stopwatch watch;
  auto entities =
      face_proximity_sources(inputs, options.proximity_cells, options.proximity_side, &r);
  if (options.proximity_edges) {
    const auto edges = edge_proximity_sources(inputs, options.proximity_cells);
    r.edge_sources = Index(edges.size());
    entities.insert(entities.end(), edges.begin(), edges.end());
  }
  r.sources_s = watch.seconds();
  auto out = radiate_onto(lattice, std::move(entities), proximity_radiation(inputs, options), r);
  if (report) *report = r;
  return out;
}

std::vector<double> zhu_size_field(const Lattice& lattice, const ZhuInputs& inputs,
                                   const ZhuOptions& options, ZhuReport* report) {
  ZhuReport r;
  std::vector<double> out(lattice.point.size(), kInf);
  auto take = [&](const std::vector<double>& field) {
    for (size_t i = 0; i < out.size(); ++i) out[i] = std::min(out[i], field[i]);
  };
  if (!options.fixed.empty()) take(fixed_size_field(lattice, inputs, options, &r.fixed));
  if (options.curvature) take(curvature_size_field(lattice, inputs, options, &r.curvature));
  if (options.proximity) take(proximity_size_field(lattice, inputs, options, &r.proximity));
  if (report) *report = r;
  return out;
}

}  // namespace octometric::sizing
