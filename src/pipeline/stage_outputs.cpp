#include "pipeline/stage_outputs.hpp"

#include <numbers>

#include "core/error.hpp"
#include "io/write_hex_exodus.hpp"
#include "io/write_hex_msh.hpp"
#include "io/write_hex_vtu.hpp"
#include "io/write_surface_vtp.hpp"
#include "io/write_tet_vtu.hpp"

namespace octometric::pipeline {
namespace {

// The values of `f` at the kept ids, in order.
void keep_values(io::CellField& f, const std::vector<Index>& kept) {
  std::vector<double> subset(kept.size());
  for (size_t i = 0; i < kept.size(); ++i) subset[i] = f.values[size_t(kept[i])];
  f.values = std::move(subset);
}

}  // namespace

void write_surface_vtp(const std::filesystem::path& path, const SurfaceStage& surface) {
  io::write_surface_vtp(path, surface.surface, surface.split, surface.curvature);
}

std::vector<io::CellField> octree_fields(const octree::Octree& t) {
  io::CellField cls{"class", 1, {}, true}, sep{"separation_refined", 1, {}, true};
  cls.values.reserve(t.cell_class.size());
  for (auto c : t.cell_class) cls.values.push_back(double(c));
  for (auto s : t.separation_refined) sep.values.push_back(double(s));
  return {cls, sep};
}

std::vector<io::CellField> skeleton_fields(const skeleton::Skeleton& s) {
  io::CellField delta{"delta", 1, s.delta, false}, tau{"thickness", 1, s.thickness, false};
  io::CellField flag{"skeleton", 1, {}, true};
  flag.values.reserve(s.flag.size());
  for (const auto f : s.flag) flag.values.push_back(double(f));
  return {delta, tau, flag};
}

void write_skeleton_vtu(const std::filesystem::path& path, const octree::Octree& octree,
                        const skeleton::Skeleton& s) {
  std::vector<octree::Octant> cells;
  io::CellField delta{"delta", 1, {}, false}, angle{"separation_angle", 1, {}, false};
  io::CellField estimate{"thickness_estimate", 1, {}, false}, pruned{"pruned", 1, {}, true};
  for (size_t k = 0; k < s.cells.size(); ++k) {
    const Index leaf = s.cells[k];
    cells.push_back(octree.tree.leaf(leaf));
    delta.values.push_back(s.delta[size_t(leaf)]);
    angle.values.push_back(s.angle[k] * 180 / std::numbers::pi);
    estimate.values.push_back(s.cell_thickness[k]);
    pruned.values.push_back(s.flag[size_t(leaf)] == skeleton::SkeletonFlag::pruned ? 1 : 0);
  }
  io::write_cells_vtu(path, octree.frame, cells, {delta, angle, estimate, pruned});
}

void write_metric_vtu(const std::filesystem::path& path, const octree::Octree& octree,
                      const skeleton::Skeleton& skeleton, const metric::MetricField& field) {
  const auto& metrics = field.metrics();
  const size_t n = metrics.size();
  io::CellField tensors{"metric", 9, std::vector<double>(9 * n), false};
  io::CellField h1{"h1", 1, std::vector<double>(n), false},
      h2{"h2", 1, std::vector<double>(n), false}, h3{"h3", 1, std::vector<double>(n), false},
      aniso{"anisotropy", 1, std::vector<double>(n), false},
      source{"provenance", 1, std::vector<double>(n), true};
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(n); ++i) {
    metrics[size_t(i)].to_tensor9(&tensors.values[9 * size_t(i)]);
    const Vec3 h = metrics[size_t(i)].sizes();
    h1.values[size_t(i)] = h[0];
    h2.values[size_t(i)] = h[1];
    h3.values[size_t(i)] = h[2];
    aniso.values[size_t(i)] = h[0] / h[2];
    source.values[size_t(i)] = double(field.provenance()[size_t(i)]);
  }
  auto fields = octree_fields(octree);
  for (auto& f : skeleton_fields(skeleton)) fields.push_back(std::move(f));
  for (auto* f : {&tensors, &h1, &h2, &h3, &aniso, &source}) fields.push_back(std::move(*f));
  io::write_octree_vtu(path, octree.frame, octree.tree, fields);
}

void write_hex_outputs(OutputDirectory& out, const HexStage& stage) {
  const auto& mesh = stage.mesh;
  const size_t nh = size_t(mesh.hexes());
  io::CellField sj{"scaled_jacobian", 1, stage.scaled_jacobian, false};
  io::CellField inside{"inside", 1, std::vector<double>(nh), true};
  io::CellField level{"level", 1, std::vector<double>(nh), true};
  for (size_t h = 0; h < nh; ++h) {
    inside.values[h] = stage.inside.inside[h];
    level.values[h] = mesh.level[h];
  }
  io::write_hex_vtu(out.file("overlay.vtu"), mesh.V, mesh.H, {sj, inside, level});

  const hexmesh::HexSubmesh interior = hexmesh::extract_hexes(mesh, stage.inside.inside);
  for (io::CellField* f : {&sj, &inside, &level}) keep_values(*f, interior.hex2old);
  io::write_hex_vtu(out.file("hex_interior.vtu"), interior.V, interior.H, {sj, inside, level});

  const hexmesh::HexSubmesh& before = stage.interior_before;
  const size_t nb = before.scaled_jacobian.size();
  sj.values = before.scaled_jacobian;
  inside.values.assign(nb, 1.0);
  level.values.assign(before.level.begin(), before.level.end());
  io::write_hex_vtu(out.file("hex_interior_before.vtu"), before.V, before.H, {sj, inside, level});
}

// The hexes the untangling could not repair, as hexfit_inverted.vtu (kept although the run
// fails: it shows where), then the failure.
[[noreturn]] void fail_inverted(OutputDirectory& out, const HexFitStage& stage) {
  const auto& fit = stage.fit;
  std::vector<std::uint8_t> bad(fit.scaled_jacobian.size(), 0);
  for (size_t h = 0; h < bad.size(); ++h) bad[h] = fit.scaled_jacobian[h] <= 0;
  const hexmesh::HexSubmesh sub = hexmesh::extract_hexes(fit.mesh, bad, true);
  const std::filesystem::path path = out.path() / "hexfit_inverted.vtu";
  io::write_hex_vtu(path, sub.V, sub.H, {{"scaled_jacobian", 1, sub.scaled_jacobian, false}});
  throw NumericalFailure(out.path().string() + ": the body-fitted mesh has " +
                         std::to_string(stage.stats.inverted) +
                         " hexes the untangling could not repair (they are in " + path.string() +
                         "); no hex_mesh.* written");
}

void write_hexfit_outputs(OutputDirectory& out, const HexFitStage& stage) {
  if (stage.stats.inverted > 0) fail_inverted(out, stage);
  const auto& mesh = stage.fit.mesh;
  const size_t nh = size_t(mesh.hexes());
  io::CellField sj{"scaled_jacobian", 1, stage.fit.scaled_jacobian, false};
  io::CellField layer{"layer", 1, std::vector<double>(nh), true};
  io::CellField core{"core", 1, std::vector<double>(nh), true};
  for (size_t h = 0; h < nh; ++h) {
    layer.values[h] = stage.fit.layer[h];
    core.values[h] = stage.fit.layer[h] == 0;
  }
  io::write_hex_vtu(out.file("hex_mesh.vtu"), mesh.V, mesh.H, {sj, layer, core});
  const Quads boundary = hexmesh::boundary_quads(mesh);
  const io::HexMeshData data{&mesh.V, &mesh.H, &boundary, {sj, layer, core}};
  io::write_hex_msh(out.file("hex_mesh.msh"), data);
  io::write_hex_exodus(out.file("hex_mesh.exo"), data);
}

void write_tet_outputs(OutputDirectory& out, const TetStage& stage) {
  const size_t nt = stage.quality.size();
  io::CellField quality{"quality", 1, std::vector<double>(nt), false};
  io::CellField min_dihedral{"min_dihedral_deg", 1, std::vector<double>(nt), false};
  io::CellField max_dihedral{"max_dihedral_deg", 1, std::vector<double>(nt), false};
  io::CellField radius_edge{"radius_edge", 1, std::vector<double>(nt), false};
  for (size_t t = 0; t < nt; ++t) {
    const tetmesh::TetQuality& q = stage.quality[t];
    quality.values[t] = q.mean_ratio;
    min_dihedral.values[t] = q.min_dihedral_deg;
    max_dihedral.values[t] = q.max_dihedral_deg;
    radius_edge.values[t] = q.radius_edge;
  }
  const io::CellField target{"target_size", 1, stage.node_target, false};
  io::write_tet_vtu(out.file("tets.vtu"), stage.mesh.V, stage.mesh.T,
                    {quality, min_dihedral, max_dihedral, radius_edge}, {target});
}

}  // namespace octometric::pipeline
