#include "pipeline/run_export.hpp"

#include <algorithm>
#include <cstdint>
#include <sstream>
#include <system_error>
#include <utility>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/output_files.hpp"
#include "core/stopwatch.hpp"
#include "io/medit.hpp"
#include "io/write_gmsh.hpp"
#include "io/write_tetgen_background.hpp"
#include "octree/tetrahedralise.hpp"
#include "pipeline/run_surface.hpp"

namespace octometric::pipeline {
namespace {

// The kept tets over only the nodes they use, renumbered in the order of the old ids.
void drop_unused_nodes(octree::TetMesh& mesh) {
  std::vector<Index> old2new(mesh.nodes.size(), -1);
  for (const auto& t : mesh.tets)
    for (const Index v : t) old2new[size_t(v)] = 0;
  Index next = 0, corners = 0;
  for (size_t v = 0; v < old2new.size(); ++v) {
    if (old2new[v] < 0) continue;
    if (Index(v) < mesh.corner_nodes) ++corners;
    mesh.nodes[size_t(next)] = mesh.nodes[v];
    old2new[v] = next++;
  }
  mesh.nodes.resize(size_t(next));
  mesh.corner_nodes = corners;
  for (auto& t : mesh.tets)
    for (Index& v : t) v = old2new[size_t(v)];
}

// Per node, exp of the mean of log M over the distinct leaves of the tets around it.
std::vector<metric::Metric> leaf_mean_metrics(const octree::TetMesh& mesh,
                                              const metric::MetricField& field) {
  std::vector<std::pair<Index, Index>> node_leaf;  // (node, leaf)
  node_leaf.reserve(4 * mesh.tets.size());
  for (size_t t = 0; t < mesh.tets.size(); ++t)
    for (const Index v : mesh.tets[t]) node_leaf.emplace_back(v, mesh.tet_leaf[t]);
  std::sort(node_leaf.begin(), node_leaf.end());
  node_leaf.erase(std::unique(node_leaf.begin(), node_leaf.end()), node_leaf.end());
  std::vector<char> used(field.metrics().size(), 0);
  for (const auto& nl : node_leaf) used[size_t(nl.second)] = 1;
  std::vector<metric::Packed> leaf_log(field.metrics().size());
  const std::ptrdiff_t leaves = std::ptrdiff_t(leaf_log.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < leaves; ++i)
    if (used[size_t(i)]) leaf_log[size_t(i)] = field.metrics()[size_t(i)].log_packed();
  std::vector<size_t> first(mesh.nodes.size() + 1, 0);  // CSR over node_leaf
  for (const auto& nl : node_leaf) ++first[size_t(nl.first) + 1];
  for (size_t v = 0; v < mesh.nodes.size(); ++v) first[v + 1] += first[v];
  std::vector<metric::Metric> out(mesh.nodes.size());
  const std::ptrdiff_t n = std::ptrdiff_t(mesh.nodes.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t v = 0; v < n; ++v) {
    const size_t b = first[size_t(v)], e = first[size_t(v) + 1];
    metric::Packed mean{};
    for (size_t k = b; k < e; ++k)
      for (int q = 0; q < 6; ++q)
        mean[size_t(q)] += leaf_log[size_t(node_leaf[k].second)][size_t(q)];
    for (auto& c : mean) c /= double(e - b);
    out[size_t(v)] =
        e - b == 1 ? field.metrics()[size_t(node_leaf[b].second)] : metric::Metric::exp(mean);
  }
  return out;
}

std::uintmax_t file_bytes(const std::filesystem::path& p) {
  std::error_code ec;
  const auto n = std::filesystem::file_size(p, ec);
  return ec ? 0 : n;
}

// Exports into `out` (registered there, so a failure later removes them too).
void export_into(const metric::MetricField& field, OutputDirectory& out,
                 const ExportOptions& options, Summary& summary) {
  options.validate();
  Stopwatch watch;
  const std::vector<char> keep = options.leaves == ExportOptions::Leaves::solid
                                     ? solid_leaves(field)
                                     : std::vector<char>(field.metrics().size(), 1);
  Index kept = 0;
  for (const char k : keep) kept += k ? 1 : 0;
  if (kept == 0) throw InternalError("export: no leaf to export (the field has no solid leaf)");
  octree::TetMesh mesh = octree::tetrahedralise(field.tree(), field.frame(), keep);
  drop_unused_nodes(mesh);
  summary.set("export.leaves", kept);
  summary.set("export.nodes", Index(mesh.nodes.size()));
  summary.set("export.tets", Index(mesh.tets.size()));
  summary.set("export.tetrahedralise_s", watch.seconds());

  watch.restart();
  const size_t nodes = mesh.nodes.size();
  std::vector<metric::Metric> node_metric(nodes);
  if (options.node_values == ExportOptions::NodeValues::kept_leaves)
    node_metric = leaf_mean_metrics(mesh, field);
  else
    field.metrics_at(mesh.nodes, node_metric, metric::Interpolation::log_euclidean);
  std::vector<double> node_size(nodes);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(nodes); ++i)
    node_size[size_t(i)] = node_metric[size_t(i)].h_min();
  summary.set("export.interpolate_s", watch.seconds());

  const auto& leaf_metric = field.metrics();
  auto tensors9 = [&](size_t n, auto&& metric_of) {
    std::vector<double> v(9 * n);
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(n); ++i)
      metric_of(size_t(i)).to_tensor9(&v[9 * size_t(i)]);
    return v;
  };

  auto record = [&](const std::string& format, const std::vector<std::filesystem::path>& files,
                    double seconds) {
    std::uintmax_t bytes = 0;
    for (const auto& f : files) bytes += file_bytes(f);
    summary.set("export." + format + ".bytes", bytes);
    summary.set("export." + format + ".seconds", seconds);
    log_line("export",
             format + ": " + std::to_string(bytes) + " bytes in " + std::to_string(seconds) + " s");
  };

  if (options.gmsh_pos) {
    // Values constant per leaf need no conformity: the Kuhn split's six tets per leaf
    // (against ~16 for the conforming mesh) keep the text view small.
    watch.restart();
    const octree::TetMesh kuhn = octree::kuhn_tetrahedralise(field.tree(), field.frame(), keep);
    const size_t kuhn_tets = kuhn.tets.size();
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
    record("gmsh-pos", {path}, watch.seconds());
  }
  if (options.gmsh_msh) {
    watch.restart();
    std::vector<io::GmshField> data;
    data.push_back({"size", 1, node_size});
    if (options.tensor)
      data.push_back({"metric", 9, tensors9(nodes, [&](size_t i) -> const metric::Metric& {
                        return node_metric[i];
                      })});
    const auto path = out.file(options.name + ".msh");
    io::write_gmsh_msh(path, mesh, data);
    record("gmsh-msh", {path}, watch.seconds());
  }
  if (options.mmg) {
    watch.restart();
    const auto mesh_path = out.file(options.name + ".mesh");
    const auto sol_path = out.file(options.name + ".sol");
    io::write_medit_mesh(mesh_path, mesh.nodes, mesh.tets);
    if (options.tensor)
      io::write_medit_sol(sol_path, std::span<const metric::Metric>(node_metric));
    else
      io::write_medit_sol(sol_path, std::span<const double>(node_size));
    record("mmg", {mesh_path, sol_path}, watch.seconds());
  }
  if (options.tetgen) {
    watch.restart();
    const auto base = out.path() / options.name;
    std::vector<std::filesystem::path> files;
    for (const char* suffix : {".b.node", ".b.ele", ".b.mtr"})
      files.push_back(out.file(io::tetgen_background_file(options.name, suffix).string()));
    io::write_tetgen_background(base, mesh, node_size);
    record("tetgen", files, watch.seconds());
  }
}

}  // namespace

void ExportOptions::validate() const {
  if (!(gmsh_pos || gmsh_msh || mmg || tetgen))
    throw BadOption("export: no format chosen (--format gmsh-pos,gmsh-msh,mmg,tetgen)");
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

void export_command(const std::filesystem::path& field_path, const std::filesystem::path& out_dir,
                    const ExportOptions& options) {
  options.validate();
  Summary summary;
  Stopwatch total;
  const metric::MetricField field = metric::MetricField::load(field_path);
  OutputDirectory out(out_dir);
  out.create();
  Stopwatch watch;
  export_into(field, out, options, summary);
  finish_command(out, summary, field_path, total, watch);
}

}  // namespace octometric::pipeline
