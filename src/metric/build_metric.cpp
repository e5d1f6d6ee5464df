#include "metric/build_metric.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <queue>
#include <utility>

#include "core/assert.hpp"
#include "core/stopwatch.hpp"
#include "octree/build_steps.hpp"
#include "skeleton/cell_graph.hpp"

namespace octometric::metric {
namespace {

Vec3 row(const Points& p, Index i) {
  return p.row(i).transpose();
}

// An orthonormal pair spanning the plane orthogonal to the unit vector n.
std::pair<Vec3, Vec3> tangent_basis(const Vec3& n) {
  const Vec3 a = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 e1 = (a - a.dot(n) * n).normalized();
  return {e1, n.cross(e1)};
}

// Metric repaired to SPD: eigenvalues clamped to [h_max⁻², h_min⁻²].
Metric clamp_sizes(const Metric& m, double h_min, double h_max) {
  const auto e = m.eigen();
  Vec3 h;
  for (int k = 0; k < 3; ++k) {
    const double lambda = std::isfinite(e.values[k]) ? e.values[k] : 0.0;
    h[k] = lambda > 0 ? std::clamp(1 / std::sqrt(lambda), h_min, h_max) : h_max;
  }
  return Metric::from_sizes(e.vectors, h);
}

}  // namespace

SurfaceFrame surface_frame(const SurfaceGeometry& surface, const Vec3& p) {
  const auto hit = surface.bvh.closest_point(p);
  const auto& mesh = surface.split;
  const auto& c = surface.curvature;
  SurfaceFrame f;
  f.point = hit.point;
  Vec3 n = Vec3::Zero();
  Mat3 shape = Mat3::Zero();  // Σ b_k (κ1 t1 t1ᵀ + κ2 t2 t2ᵀ) at the triangle's corners
  for (int k = 0; k < 3; ++k) {
    const Index v = mesh.F(hit.triangle, k);
    const double b = hit.barycentric[k];
    const Vec3 t1 = row(c.t1, v), t2 = row(c.t2, v);
    n += b * row(c.normal, v);
    shape += b * (c.k1[v] * t1 * t1.transpose() + c.k2[v] * t2 * t2.transpose());
  }
  if (!(n.norm() > 1e-12)) {  // opposite corner normals cancel: the face's own normal
    const Vec3 a = mesh.corner(hit.triangle, 0), b = mesh.corner(hit.triangle, 1),
               d = mesh.corner(hit.triangle, 2);
    n = (b - a).cross(d - a);
  }
  f.n = n.normalized();
  // Principal curvatures and directions of the tensor restricted to the tangent plane.
  const auto [e1, e2] = tangent_basis(f.n);
  Eigen::Matrix2d s;
  s << e1.dot(shape * e1), e1.dot(shape * e2), e2.dot(shape * e1), e2.dot(shape * e2);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(s);
  const int first = std::abs(eig.eigenvalues()[1]) >= std::abs(eig.eigenvalues()[0]) ? 1 : 0;
  f.k1 = eig.eigenvalues()[first];
  f.k2 = eig.eigenvalues()[1 - first];
  const Eigen::Vector2d d1 = eig.eigenvectors().col(first);
  f.t1 = (d1[0] * e1 + d1[1] * e2).normalized();
  f.t2 = f.n.cross(f.t1);
  return f;
}

Metric boundary_metric(const SurfaceFrame& f, double tau, const Options& options, double h_min,
                       double h_max) {
  auto curvature_size = [&](double k) {
    return std::abs(k) > 0 ? std::clamp(options.curvature_angle / std::abs(k), h_min, h_max)
                           : h_max;
  };
  Mat3 r;
  r.col(0) = f.n;
  r.col(1) = f.t1;
  r.col(2) = f.t2;
  const double h_tau = std::clamp(tau / options.cells_across, h_min, h_max);
  return Metric::from_sizes(r, h_tau, curvature_size(f.k1), curvature_size(f.k2));
}

namespace {

// One exact front (Dijkstra over the face graph): h_j ← min(h_j, min_i h_i + r·l_ij),
// each leaf settled once, in increasing h; lowered[j] set where h_j went down. Returns
// the leaves it took off the queue.
std::int64_t grade_sizes(const octree::detail::Adjacency& faces, const std::vector<Vec3>& centre,
                         double rate, std::vector<double>& h, std::vector<char>& lowered) {
  using Entry = std::pair<double, Index>;  // (size, leaf): ties by leaf id
  std::vector<Entry> heap(h.size());
  for (size_t i = 0; i < h.size(); ++i) heap[i] = {h[i], Index(i)};
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue(std::greater<>{},
                                                                       std::move(heap));
  std::vector<char> settled(h.size(), 0);
  std::int64_t pops = 0;
  while (!queue.empty()) {
    const auto [hi, i] = queue.top();
    queue.pop();
    if (settled[size_t(i)] || hi != h[size_t(i)]) continue;  // stale
    settled[size_t(i)] = 1;
    ++pops;
    for (const Index j : faces.of(size_t(i))) {
      if (settled[size_t(j)]) continue;
      const double bound = hi + rate * (centre[size_t(j)] - centre[size_t(i)]).norm();
      if (bound < h[size_t(j)]) {
        h[size_t(j)] = bound;
        lowered[size_t(j)] = 1;
        queue.emplace(bound, j);
      }
    }
  }
  return pops;
}

}  // namespace

Index apply_gradation(const octree::Octree& octree, std::vector<Metric>& metrics, double rate,
                      GradationReport* report, std::vector<char>* smallest_lowered) {
  GradationReport r;
  if (smallest_lowered) smallest_lowered->assign(metrics.size(), 0);
  if (!(rate > 0)) {
    if (report) *report = r;
    return 0;
  }
  const auto& tree = octree.tree;
  const Index n = tree.size();
  std::vector<Index> all(static_cast<size_t>(n));
  std::iota(all.begin(), all.end(), Index(0));
  const octree::detail::Adjacency faces =
      octree::detail::leaf_neighbours(tree, all, octree::Connectivity::face);
  all = {};
  std::vector<Vec3> centre(static_cast<size_t>(n));
  // The three sorted sizes of every leaf, largest first, as three scalar fields.
  std::array<std::vector<double>, 3> h;
  for (auto& v : h) v.resize(static_cast<size_t>(n));
#pragma omp parallel for schedule(static) if (n >= 65536)
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(n); ++i) {
    centre[size_t(i)] = octree.frame.cell_centre(tree.leaf(Index(i)));
    const Vec3 s = metrics[size_t(i)].sizes();
    for (int k = 0; k < 3; ++k) h[size_t(k)][size_t(i)] = s[k];
  }
  // Independent fronts, one per sorted size; min-plus propagation keeps their order
  // (h1 ≥ h2 ≥ h3 before means after), so they stay the sizes of one metric.
  std::array<std::int64_t, 3> pops{};
  std::array<std::vector<char>, 3> lowered;
  for (auto& v : lowered) v.assign(static_cast<size_t>(n), 0);
#pragma omp parallel for schedule(dynamic, 1) if (n >= 65536)
  for (int k = 0; k < 3; ++k)
    pops[size_t(k)] = grade_sizes(faces, centre, rate, h[size_t(k)], lowered[size_t(k)]);
  r.pops = pops[0] + pops[1] + pops[2];
  r.tests = 3 * std::int64_t(faces.ids.size());
  std::vector<char> changed(static_cast<size_t>(n), 0);
#pragma omp parallel for schedule(static) if (n >= 65536)
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(n); ++i) {
    if (!(lowered[0][size_t(i)] || lowered[1][size_t(i)] || lowered[2][size_t(i)])) continue;
    const Vec3 s(h[0][size_t(i)], h[1][size_t(i)], h[2][size_t(i)]);
    // The same axes (the decomposition is deterministic), the graded sizes in their order.
    const EigenDecomposition e = metrics[size_t(i)].eigen();
    metrics[size_t(i)] = Metric::from_sizes(e.vectors, s);
    changed[size_t(i)] = 1;
  }
  r.changed = Index(std::count(changed.begin(), changed.end(), 1));
  r.updates = r.changed;
  if (smallest_lowered) *smallest_lowered = std::move(lowered[2]);
  if (report) *report = r;
  return r.changed;
}

namespace {

// Interior leaves (not fixed) take the label of the nearest fixed leaf of the solid,
// breadth-first over the cell graph from every fixed node in node order.
void label_interior(const skeleton::CellGraph& graph, const std::vector<char>& fixed,
                    std::vector<Provenance>& label) {
  const Index n = graph.size();
  std::vector<char> seen(size_t(n), 0);
  std::vector<Index> queue;
  queue.reserve(size_t(n));
  for (Index v = 0; v < n; ++v)
    if (fixed[size_t(graph.leaf[size_t(v)])]) {
      seen[size_t(v)] = 1;
      queue.push_back(v);
    }
  for (size_t head = 0; head < queue.size(); ++head) {
    const Index v = queue[head];
    for (const Index w : graph.of(v)) {
      if (seen[size_t(w)]) continue;
      seen[size_t(w)] = 1;
      label[size_t(graph.leaf[size_t(w)])] = label[size_t(graph.leaf[size_t(v)])];
      queue.push_back(w);
    }
  }
}

}  // namespace

Index diffuse_metrics(const octree::Octree& octree, const skeleton::CellGraph& graph,
                      std::vector<Metric>& metrics, const std::vector<char>& fixed_leaf,
                      Diffusion diffusion, double tolerance, double h_min, double h_max,
                      skeleton::SolveReport& worst) {
  worst = {};
  std::vector<char> fixed(size_t(graph.size()));
  for (Index k = 0; k < graph.size(); ++k)
    fixed[size_t(k)] = fixed_leaf[size_t(graph.leaf[size_t(k)])];
  const skeleton::Laplacian laplacian = skeleton::assemble_laplacian(octree, graph, fixed);
  if (laplacian.rows == 0) return 0;
  const bool log_space = diffusion == Diffusion::log_euclidean;
  std::vector<std::vector<double>> value(6, std::vector<double>(size_t(graph.size()), 0.0));
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t k = 0; k < std::ptrdiff_t(graph.size()); ++k) {
    if (!fixed[size_t(k)]) continue;
    const Metric& m = metrics[size_t(graph.leaf[size_t(k)])];
    const Packed p = log_space ? m.log_packed() : m.m;
    for (int c = 0; c < 6; ++c) value[size_t(c)][size_t(k)] = p[size_t(c)];
  }
  std::vector<Eigen::VectorXd> solution(6);
  for (int c = 0; c < 6; ++c)
    solution[size_t(c)] = skeleton::laplacian_start(laplacian, value[size_t(c)], 0.0);
  // The unit of the convergence measure per row: log-sizes are relative already; plain
  // components are measured against the start metric's mean eigenvalue (trace / 3).
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(laplacian.rows);
  if (!log_space)
    for (Index r = 0; r < laplacian.rows; ++r)
      scale[r] =
          std::max((solution[xx][r] + solution[yy][r] + solution[zz][r]) / 3, 1 / (h_max * h_max));
  const skeleton::LaplacianSolver solver(laplacian);
  for (int c = 0; c < 6; ++c) {
    const Eigen::VectorXd b = skeleton::laplacian_rhs(laplacian, value[size_t(c)]);
    skeleton::SolveReport r;
    solver.solve(b, solution[size_t(c)], scale, tolerance, r);
    if (c == 0 || r.iterations > worst.iterations) worst = r;
  }
  std::vector<char> violation(size_t(laplacian.rows), 0);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t r = 0; r < std::ptrdiff_t(laplacian.rows); ++r) {
    Packed p;
    for (int c = 0; c < 6; ++c) p[size_t(c)] = solution[size_t(c)][r];
    Metric m = log_space ? Metric::exp(p) : Metric{p};
    if (!m.is_spd()) {
      violation[size_t(r)] = 1;
      m = clamp_sizes(m, h_min, h_max);
    }
    metrics[size_t(graph.leaf[size_t(laplacian.node[size_t(r)])])] = m;
  }
  return Index(std::count(violation.begin(), violation.end(), 1));
}

namespace {

// Boundary leaves (Tchon Eq. 3): M from the closest surface frame; label h_τ or h_κ1, the smaller.
void boundary_metrics(const octree::Octree& octree, const SurfaceGeometry& surface,
                      const std::vector<double>& thickness, const Options& options,
                      std::vector<Metric>& metrics, std::vector<Provenance>& provenance) {
  const auto& tree = octree.tree;
  const Index leaves = tree.size();
#pragma omp parallel for schedule(dynamic, 256)
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(leaves); ++i) {
    if (octree.cell_class[size_t(i)] != octree::CellClass::boundary) continue;
    const auto frame = surface_frame(surface, octree.frame.cell_centre(tree.leaf(Index(i))));
    metrics[size_t(i)] =
        boundary_metric(frame, thickness[size_t(i)], options, octree.h_min, octree.h_max);
    const double h_tau = thickness[size_t(i)] / options.cells_across;
    const double h_kappa = std::abs(frame.k1) > 0 ? options.curvature_angle / std::abs(frame.k1)
                                                  : std::numeric_limits<double>::infinity();
    provenance[size_t(i)] = h_tau <= h_kappa ? Provenance::thickness : Provenance::curvature;
  }
}

// The report's leaf counts per cell class (boundary, interior, exterior).
void count_classes(const octree::Octree& octree, MetricReport& report) {
  for (const auto c : octree.cell_class) {
    if (c == octree::CellClass::boundary) ++report.boundary;
    if (c == octree::CellClass::interior) ++report.interior;
    if (c == octree::CellClass::exterior) ++report.exterior;
  }
}

// Diffusion into the interior leaves (Tchon Eq. 4) and their labels; a null graph is built.
void diffuse_interior(const octree::Octree& octree, const skeleton::CellGraph* graph,
                      const Options& options, std::vector<Metric>& metrics,
                      std::vector<Provenance>& provenance, MetricReport& report) {
  const Index leaves = octree.tree.size();
  Stopwatch watch;
  skeleton::CellGraph built;
  if (!graph) {
    built = skeleton::build_cell_graph(octree);
    graph = &built;
  }
  OM_ASSERT(graph->node.size() == size_t(leaves), "the cell graph is of another tree");
  std::vector<char> fixed(size_t(leaves), 0);
  for (Index i = 0; i < leaves; ++i)
    fixed[size_t(i)] = octree.cell_class[size_t(i)] != octree::CellClass::interior;
  report.spd_violations =
      diffuse_metrics(octree, *graph, metrics, fixed, options.diffusion, options.solver_tolerance,
                      octree.h_min, std::max(octree.h_max, report.h_inf), report.solve);
  report.diffusion_s = watch.seconds();
  label_interior(*graph, fixed, provenance);
}

// Labels clamp the solid's leaves whose smallest size sits at h_min or h_max.
void label_clamped(const octree::Octree& octree, const std::vector<Metric>& metrics,
                   std::vector<Provenance>& provenance) {
  const Index leaves = octree.tree.size();
#pragma omp parallel for schedule(static) if (leaves >= 65536)
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(leaves); ++i) {
    if (octree.cell_class[size_t(i)] == octree::CellClass::exterior) continue;
    const double h3 = metrics[size_t(i)].h_min();
    if (h3 <= octree.h_min * (1 + 1e-9) || h3 >= octree.h_max * (1 - 1e-9))
      provenance[size_t(i)] = Provenance::clamp;
  }
}

// Size sources (beyond Tchon): M ∩ I/s², the smallest source winning (the first on ties).
void intersect_sources(const octree::Octree& octree, std::span<const SizeSource> sources,
                       std::vector<Metric>& metrics, std::vector<Provenance>& provenance,
                       MetricReport& report) {
  const Index leaves = octree.tree.size();
  for (const auto& source : sources)
    OM_ASSERT(source.size.size() == size_t(leaves), "a size source of another tree");
  if (!sources.empty()) {
    std::vector<char> lowered(size_t(leaves), 0);
#pragma omp parallel for schedule(static) if (leaves >= 65536)
    for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(leaves); ++i) {
      if (octree.cell_class[size_t(i)] == octree::CellClass::exterior) continue;
      double s = std::numeric_limits<double>::infinity();
      Provenance label = Provenance::unknown;
      for (const auto& source : sources)
        if (source.size[size_t(i)] < s) {
          s = source.size[size_t(i)];
          label = source.provenance;
        }
      Metric& m = metrics[size_t(i)];
      if (!(s > 0) || !(s < m.h_min())) continue;
      const auto e = m.eigen();
      Vec3 h;
      for (int k = 0; k < 3; ++k) h[k] = std::min(1 / std::sqrt(e.values[k]), s);
      m = Metric::from_sizes(e.vectors, h);
      provenance[size_t(i)] = label;
      lowered[size_t(i)] = 1;
    }
    report.lowered_by_sources = Index(std::count(lowered.begin(), lowered.end(), 1));
  }
}

// Gradation (beyond Tchon) at options.gradation, labelling the solid's leaves it lowered.
void grade(const octree::Octree& octree, const Options& options, std::vector<Metric>& metrics,
           std::vector<Provenance>& provenance, MetricReport& report) {
  const Index leaves = octree.tree.size();
  Stopwatch watch;
  std::vector<char> graded;
  report.graded = apply_gradation(octree, metrics, options.gradation, nullptr, &graded);
  for (Index i = 0; i < leaves; ++i)  // exterior leaves stay exterior, graded or not
    if (graded[size_t(i)] && octree.cell_class[size_t(i)] != octree::CellClass::exterior)
      provenance[size_t(i)] = Provenance::gradation;
  report.gradation_s = watch.seconds();
}

}  // namespace

std::vector<Metric> build_metric(const octree::Octree& octree, const SurfaceGeometry& surface,
                                 const std::vector<double>& thickness, const Options& options,
                                 MetricReport& report, const skeleton::CellGraph* graph,
                                 std::span<const SizeSource> sources,
                                 std::vector<Provenance>* provenance_out) {
  options.validate();
  report = {};
  const Index leaves = octree.tree.size();
  const double diagonal = bounding_box(surface.bvh.mesh().V).diagonal();
  report.h_inf = options.h_inf > 0 ? options.h_inf : diagonal;
  std::vector<Metric> metrics(size_t(leaves), Metric::identity_scaled(report.h_inf));
  std::vector<Provenance> provenance(size_t(leaves), Provenance::exterior);

  Stopwatch watch;
  boundary_metrics(octree, surface, thickness, options, metrics, provenance);
  count_classes(octree, report);
  report.boundary_s = watch.seconds();
  diffuse_interior(octree, graph, options, metrics, provenance, report);
  label_clamped(octree, metrics, provenance);
  intersect_sources(octree, sources, metrics, provenance, report);
  grade(octree, options, metrics, provenance, report);
  for (const auto p : provenance) ++report.provenance[size_t(p)];
  if (provenance_out) *provenance_out = std::move(provenance);
  return metrics;
}

}  // namespace octometric::metric
