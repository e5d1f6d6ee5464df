#include "pipeline/export_field.hpp"

#include <algorithm>
#include <cstdint>
#include <sstream>
#include <system_error>
#include <utility>

#include "core/compact_vertices.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "core/output_files.hpp"
#include "core/stopwatch.hpp"
#include "io/medit.hpp"
#include "io/write_gmsh.hpp"
#include "io/write_tetgen_background.hpp"
#include "metric/leaf_mean_metrics.hpp"
#include "octree/tetrahedralise.hpp"

namespace octometric::pipeline {
namespace {

// The kept tets over only the nodes they use, renumbered in the order of the old ids.
void drop_unused_nodes(octree::TetMesh& mesh) {
  const auto [old2new, kept] =
      compact_vertices(Index(mesh.nodes.size()), Index(mesh.tets.size()), 4,
                       [&](Index t, int k) { return mesh.tets[size_t(t)][size_t(k)]; });
  Index corners = 0;
  for (size_t v = 0; v < old2new.size(); ++v) {
    if (old2new[v] < 0) continue;
    if (Index(v) < mesh.corner_nodes) ++corners;
    mesh.nodes[size_t(old2new[v])] = mesh.nodes[v];
  }
  mesh.nodes.resize(size_t(kept));
  mesh.corner_nodes = corners;
  for (auto& t : mesh.tets)
    for (Index& v : t) v = old2new[size_t(v)];
}

std::uintmax_t file_bytes(const std::filesystem::path& p) {
  std::error_code ec;
  const auto n = std::filesystem::file_size(p, ec);
  return ec ? 0 : n;
}

// The field on the conforming tetrahedralisation of the kept leaves: the mesh, and per
// node its metric and smallest size.
struct NodeField {
  std::vector<char> keep;  ///< per leaf
  octree::TetMesh mesh;
  std::vector<metric::Metric> metric;  ///< per node
  std::vector<double> size;            ///< per node: h_min of `metric`
};

NodeField tetrahedralise_kept(const metric::MetricField& field, const ExportOptions& options,
                              Summary& summary) {
  Stopwatch watch;
  NodeField f;
  f.keep = options.leaves == ExportOptions::Leaves::solid
               ? solid_leaves(field)
               : std::vector<char>(field.metrics().size(), 1);
  Index kept = 0;
  for (const char k : f.keep) kept += k ? 1 : 0;
  if (kept == 0) throw InternalError("export: no leaf to export (the field has no solid leaf)");
  f.mesh = octree::tetrahedralise(field.tree(), field.frame(), f.keep);
  drop_unused_nodes(f.mesh);
  summary.set("export.leaves", kept);
  summary.set("export.nodes", Index(f.mesh.nodes.size()));
  summary.set("export.tets", Index(f.mesh.tets.size()));
  summary.set("export.tetrahedralise_s", watch.seconds());
  return f;
}

void interpolate_nodes(NodeField& f, const metric::MetricField& field, const ExportOptions& options,
                       Summary& summary) {
  Stopwatch watch;
  const size_t nodes = f.mesh.nodes.size();
  f.metric.resize(nodes);
  if (options.node_values == ExportOptions::NodeValues::kept_leaves)
    f.metric = metric::leaf_mean_metrics(f.mesh, field);
  else
    field.metrics_at(f.mesh.nodes, f.metric, metric::Interpolation::log_euclidean);
  f.size.resize(nodes);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(nodes); ++i)
    f.size[size_t(i)] = f.metric[size_t(i)].h_min();
  summary.set("export.interpolate_s", watch.seconds());
}

// 9 components per item: metric_of(i).to_tensor9 for i < n.
template <typename MetricOf>
std::vector<double> tensors9(size_t n, MetricOf&& metric_of) {
  std::vector<double> v(9 * n);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(n); ++i)
    metric_of(size_t(i)).to_tensor9(&v[9 * size_t(i)]);
  return v;
}

void record_format(Summary& summary, const std::string& format,
                   const std::vector<std::filesystem::path>& files, double seconds) {
  std::uintmax_t bytes = 0;
  for (const auto& f : files) bytes += file_bytes(f);
  summary.set("export." + format + ".bytes", bytes);
  summary.set("export." + format + ".seconds", seconds);
  log_line("export",
           format + ": " + std::to_string(bytes) + " bytes in " + std::to_string(seconds) + " s");
}

// NAME.pos: values constant per leaf need no conformity, so the Kuhn split's six tets
// per leaf (against ~15 per solid leaf for the conforming mesh) keep the text view small.
void write_pos(const metric::MetricField& field, const NodeField& f, OutputDirectory& out,
               const ExportOptions& options, Summary& summary) {
  Stopwatch watch;
  const octree::TetMesh kuhn = octree::kuhn_tetrahedralise(field.tree(), field.frame(), f.keep);
  const size_t kuhn_tets = kuhn.tets.size();
  const auto& leaf_metric = field.metrics();
  auto kuhn_metric = [&](size_t t) -> const metric::Metric& {
    return leaf_metric[size_t(kuhn.tet_leaf[t])];
  };
  std::vector<io::GmshField> views;
  std::vector<double> sizes(kuhn_tets);
  for (size_t t = 0; t < kuhn_tets; ++t) sizes[t] = kuhn_metric(t).h_min();
  views.push_back({"size", 1, std::move(sizes)});
  if (options.tensor) views.push_back({"metric", 9, tensors9(kuhn_tets, kuhn_metric)});
  const auto path = out.file(options.name + ".pos");
  io::write_gmsh_pos(path, kuhn, views);
  summary.set("export.gmsh-pos.tets", Index(kuhn_tets));
  record_format(summary, "gmsh-pos", {path}, watch.seconds());
}

void write_msh(const NodeField& f, OutputDirectory& out, const ExportOptions& options,
               Summary& summary) {
  Stopwatch watch;
  std::vector<io::GmshField> data;
  data.push_back({"size", 1, f.size});
  if (options.tensor)
    data.push_back({"metric", 9, tensors9(f.metric.size(), [&](size_t i) -> const metric::Metric& {
                      return f.metric[i];
                    })});
  const auto path = out.file(options.name + ".msh");
  io::write_gmsh_msh(path, f.mesh, data);
  record_format(summary, "gmsh-msh", {path}, watch.seconds());
}

void write_mmg(const NodeField& f, OutputDirectory& out, const ExportOptions& options,
               Summary& summary) {
  Stopwatch watch;
  const auto mesh_path = out.file(options.name + ".mesh");
  const auto sol_path = out.file(options.name + ".sol");
  io::write_medit_mesh(mesh_path, f.mesh.nodes, f.mesh.tets);
  if (options.tensor)
    io::write_medit_sol(sol_path, std::span<const metric::Metric>(f.metric));
  else
    io::write_medit_sol(sol_path, std::span<const double>(f.size));
  record_format(summary, "mmg", {mesh_path, sol_path}, watch.seconds());
}

void write_tetgen(const NodeField& f, OutputDirectory& out, const ExportOptions& options,
                  Summary& summary) {
  Stopwatch watch;
  std::vector<std::filesystem::path> files;
  for (const char* suffix : {".b.node", ".b.ele", ".b.mtr"})
    files.push_back(out.file(io::tetgen_background_file(options.name, suffix).string()));
  io::write_tetgen_background(out.path() / options.name, f.mesh, f.size);
  record_format(summary, "tetgen", files, watch.seconds());
}

}  // namespace

void export_into(const metric::MetricField& field, OutputDirectory& out,
                 const ExportOptions& options, Summary& summary) {
  options.validate();
  NodeField f = tetrahedralise_kept(field, options, summary);
  interpolate_nodes(f, field, options, summary);
  if (options.gmsh_pos) write_pos(field, f, out, options, summary);
  if (options.gmsh_msh) write_msh(f, out, options, summary);
  if (options.mmg) write_mmg(f, out, options, summary);
  if (options.tetgen) write_tetgen(f, out, options, summary);
}

void ExportOptions::validate() const {
  if (!(gmsh_pos || gmsh_msh || mmg || tetgen))
    throw BadOption("export: no format chosen (--export.formats gmsh-pos,gmsh-msh,mmg,tetgen)");
  if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos ||
      name.find('\\') != std::string::npos || name.find('\0') != std::string::npos)
    throw BadOption("export: the base name '" + name + "' is not a plain file name");
}

void ExportOptions::set_formats(const std::string& list) {
  bool pos = false, msh = false, medit = false, tg = false;
  std::stringstream s(list);
  std::string item;
  int count = 0;
  while (std::getline(s, item, ',')) {
    const auto first = item.find_first_not_of(" \t");
    const auto last = item.find_last_not_of(" \t");
    item = first == std::string::npos ? std::string() : item.substr(first, last - first + 1);
    if (item == "gmsh-pos")
      pos = true;
    else if (item == "gmsh-msh")
      msh = true;
    else if (item == "mmg")
      medit = true;
    else if (item == "tetgen")
      tg = true;
    else if (item == "all")
      pos = msh = medit = tg = true;
    else
      throw BadOption("export: unknown format '" + item +
                      "' (choose from gmsh-pos, gmsh-msh, mmg, tetgen, all)");
    ++count;
  }
  if (count == 0) throw BadOption("export: empty format list");
  gmsh_pos = pos;
  gmsh_msh = msh;
  mmg = medit;
  tetgen = tg;
}

std::vector<char> solid_leaves(const metric::MetricField& field) {
  const auto& metrics = field.metrics();
  const auto& provenance = field.provenance();
  const metric::Metric outside = metric::Metric::identity_scaled(field.h_inf());
  std::vector<char> keep(metrics.size());
  for (size_t i = 0; i < metrics.size(); ++i) {
    const bool recorded = i < provenance.size() && provenance[i] != metric::Provenance::unknown;
    keep[i] = recorded ? provenance[i] != metric::Provenance::exterior : !(metrics[i] == outside);
  }
  return keep;
}

void export_field(const metric::MetricField& field, const std::filesystem::path& out_dir,
                  const ExportOptions& options, Summary& summary) {
  OutputDirectory out(out_dir);
  out.create();
  export_into(field, out, options, summary);
  out.commit();
}

}  // namespace octometric::pipeline
