#include "hexmesh/fit_measures.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "core/compact_vertices.hpp"
#include "core/error.hpp"

namespace octometric::hexmesh {
namespace {

// Elements per chunk of a reduction: the partial results are per chunk, whatever the
// threads, and are combined in chunk order.
constexpr std::ptrdiff_t kVolumeChunk = 4096;
constexpr std::ptrdiff_t kDistanceChunk = 64;

Vec3 point(const Points& V, Index v) {
  return V.row(v).transpose();
}

double triple(const Vec3& a, const Vec3& b, const Vec3& c) {
  return a.dot(b.cross(c));
}

/// Σ_{i<n} term(i): partial sums over fixed chunks, added in chunk order.
template <class Term>
double chunked_sum(std::ptrdiff_t n, Term&& term) {
  const std::ptrdiff_t chunks = (n + kVolumeChunk - 1) / kVolumeChunk;
  std::vector<double> partial(size_t(chunks), 0.0);
#pragma omp parallel for schedule(static) if (chunks > 1)
  for (std::ptrdiff_t c = 0; c < chunks; ++c) {
    double s = 0;
    for (std::ptrdiff_t i = c * kVolumeChunk; i < std::min(n, (c + 1) * kVolumeChunk); ++i)
      s += term(i);
    partial[size_t(c)] = s;
  }
  double total = 0;
  for (const double s : partial) total += s;
  return total;
}

// One direction's figures over a run of elements: the largest sample distance (the first
// sample reaching it keeps it) and the area-weighted sum of the elements' mean distances.
struct Directed {
  double max = -1;
  Vec3 worst = Vec3::Zero();
  double weighted = 0;  ///< Σ area · mean sample distance
  double area = 0;      ///< Σ area
};

/// a then b, in that order: max with the earlier sample winning ties, sums added.
void append(Directed& a, const Directed& b) {
  if (b.max > a.max) {
    a.max = b.max;
    a.worst = b.worst;
  }
  a.weighted += b.weighted;
  a.area += b.area;
}

/// The sample x with distance d to the other side, into an element's figures.
void add_sample(Directed& e, const Vec3& x, double d) {
  if (d > e.max) {
    e.max = d;
    e.worst = x;
  }
  e.weighted += d;
}

/// append(element(0), …, element(n − 1)) over fixed chunks, in parallel.
template <class Element>
Directed chunked_directed(std::ptrdiff_t n, Element&& element) {
  const std::ptrdiff_t chunks = (n + kDistanceChunk - 1) / kDistanceChunk;
  std::vector<Directed> partial(static_cast<size_t>(chunks));
#pragma omp parallel for schedule(dynamic, 1)
  for (std::ptrdiff_t c = 0; c < chunks; ++c)
    for (std::ptrdiff_t i = c * kDistanceChunk; i < std::min(n, (c + 1) * kDistanceChunk); ++i)
      append(partial[size_t(c)], element(Index(i)));
  Directed total;
  for (const Directed& d : partial) append(total, d);
  return total;
}

/// Quad q sampled at u, v = i/(s−1) of x = (1−u)(1−v)p0 + u(1−v)p1 + uv p2 + (1−u)v p3,
/// weighted by its vector area |(p2 − p0) × (p3 − p1)|/2.
Directed quad_samples(const Points& V, const Quads& quads, Index q, const spatial::TriangleBVH& bvh,
                      int s) {
  const Vec3 p0 = point(V, quads(q, 0)), p1 = point(V, quads(q, 1)), p2 = point(V, quads(q, 2)),
             p3 = point(V, quads(q, 3));
  Directed e;
  for (int j = 0; j < s; ++j)
    for (int i = 0; i < s; ++i) {
      const double u = double(i) / (s - 1), v = double(j) / (s - 1);
      const Vec3 x = (1 - u) * (1 - v) * p0 + u * (1 - v) * p1 + u * v * p2 + (1 - u) * v * p3;
      add_sample(e, x, bvh.closest_point(x).distance);
    }
  e.area = 0.5 * (p2 - p0).cross(p3 - p1).norm();
  e.weighted *= e.area / (s * s);
  return e;
}

/// Triangle f sampled at x = ((n−i−j)a + i b + j c)/n, i + j ≤ n, weighted by its area
/// |(b − a) × (c − a)|/2; the corners' distances from `corner_distance` (per vertex of m).
Directed triangle_samples(const surface::TriangleMesh& m, Index f, const spatial::TriangleBVH& bvh,
                          int n, const std::vector<double>& corner_distance) {
  const Vec3 a = m.corner(f, 0), b = m.corner(f, 1), c = m.corner(f, 2);
  Directed e;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i + j <= n; ++i) {
      const Vec3 x = (double(n - i - j) * a + double(i) * b + double(j) * c) / n;
      const int corner = i + j == 0 ? 0 : i == n ? 1 : j == n ? 2 : -1;
      add_sample(
          e, x,
          corner >= 0 ? corner_distance[size_t(m.F(f, corner))] : bvh.closest_point(x).distance);
    }
  e.area = 0.5 * (b - a).cross(c - a).norm();
  e.weighted *= e.area / ((n + 1) * (n + 2) / 2);
  return e;
}

/// Per vertex of m, its distance to bvh's surface (one query each, in parallel).
std::vector<double> vertex_distances(const surface::TriangleMesh& m,
                                     const spatial::TriangleBVH& bvh) {
  std::vector<double> d(size_t(m.V.rows()));
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t v = 0; v < std::ptrdiff_t(d.size()); ++v)
    d[size_t(v)] = bvh.closest_point(m.V.row(v).transpose()).distance;
  return d;
}

/// The lattice intervals of a triangle of longest edge `longest` against spacing h per
/// interval: ⌈longest / h⌉, within [1, s − 1].
int triangle_intervals(double longest, double h, int s) {
  if (!(h > 0)) return s - 1;
  return int(std::clamp(std::ceil(longest / h), 1.0, double(s - 1)));
}

/// The mean length of the quads' edges.
double mean_quad_edge(const Points& V, const Quads& quads) {
  double sum = 0;
  for (Index q = 0; q < Index(quads.rows()); ++q)
    for (int k = 0; k < 4; ++k)
      sum += (point(V, quads(q, k)) - point(V, quads(q, (k + 1) % 4))).norm();
  return quads.rows() > 0 ? sum / (4 * double(quads.rows())) : 0.0;
}

double longest_edge(const surface::TriangleMesh& m, Index f) {
  const Vec3 a = m.corner(f, 0), b = m.corner(f, 1), c = m.corner(f, 2);
  return std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
}

/// The quads split along the diagonal p0–p2 into (p0, p1, p2), (p0, p2, p3), over the
/// vertices they use (compacted, in ascending old id).
surface::TriangleMesh triangulate_quads(const Points& V, const Quads& quads) {
  const Index nq = Index(quads.rows());
  const VertexCompaction c =
      compact_vertices(Index(V.rows()), nq, 4, [&](Index q, int k) { return quads(q, k); });
  surface::TriangleMesh out;
  out.V.resize(c.kept, 3);
  for (Index v = 0; v < Index(V.rows()); ++v)
    if (c.old2new[size_t(v)] >= 0) out.V.row(c.old2new[size_t(v)]) = V.row(v);
  out.F.resize(2 * nq, 3);
  const auto id = [&](Index q, int k) { return c.old2new[size_t(quads(q, k))]; };
  for (Index q = 0; q < nq; ++q) {
    out.F.row(2 * q) << id(q, 0), id(q, 1), id(q, 2);
    out.F.row(2 * q + 1) << id(q, 0), id(q, 2), id(q, 3);
  }
  return out;
}

double area_mean(const Directed& d) {
  return d.area > 0 ? d.weighted / d.area : d.max;
}

}  // namespace

Quads boundary_quads(const HexMesh& mesh) {
  const HexFaces faces = build_faces(mesh);
  Index count = 0;
  for (Index q = 0; q < Index(faces.quad.rows()); ++q) count += faces.face2hex(q, 1) < 0;
  Quads out(count, 4);
  Index b = 0;
  for (Index q = 0; q < Index(faces.quad.rows()); ++q)
    if (faces.face2hex(q, 1) < 0) out.row(b++) = faces.quad.row(q);
  return out;
}

double bilinear_cone_volume(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3) {
  const Vec3 b = p1 - p0, c = p3 - p0, d = p0 - p1 + p2 - p3;
  return (triple(p0, b, c) + 0.5 * (triple(p0, b, d) + triple(p0, d, c)) - 0.25 * triple(b, c, d)) /
         3;
}

double hex_volume(const HexMesh& mesh, Index h) {
  const Vec3 origin = point(mesh.V, mesh.H(h, 0));
  double v = 0;
  for (const auto& face : kHexFace) {
    Vec3 p[4];
    for (int k = 0; k < 4; ++k) p[k] = point(mesh.V, mesh.H(h, face[k])) - origin;
    v += bilinear_cone_volume(p[0], p[1], p[2], p[3]);
  }
  return v;
}

double mesh_volume(const HexMesh& mesh) {
  return chunked_sum(mesh.hexes(), [&](std::ptrdiff_t h) { return hex_volume(mesh, Index(h)); });
}

double enclosed_volume(const surface::TriangleMesh& surface) {
  const Vec3 o = bounding_box(surface.V).center();
  return chunked_sum(surface.num_triangles(),
                     [&](std::ptrdiff_t f) {
                       const Index t = Index(f);
                       return triple(surface.corner(t, 0) - o, surface.corner(t, 1) - o,
                                     surface.corner(t, 2) - o);
                     }) /
         6;
}

HausdorffReport hausdorff(const HexMesh& mesh, const spatial::TriangleBVH& surface_bvh,
                          const surface::TriangleMesh& surface, int samples_per_edge) {
  const int s = samples_per_edge;
  if (s < 2)
    throw BadOption("hausdorff: samples per edge must be at least 2, not " + std::to_string(s));
  if (surface.num_triangles() == 0 ||
      Index(surface_bvh.leaf_order().size()) != surface.num_triangles())
    throw BadInput("hausdorff: the surface is empty or its BVH is built over another mesh");
  const Quads quads = boundary_quads(mesh);
  if (quads.rows() == 0) throw BadInput("hausdorff: the hex mesh has no boundary quads");

  const Directed to_surface = chunked_directed(
      quads.rows(), [&](Index q) { return quad_samples(mesh.V, quads, q, surface_bvh, s); });
  const surface::TriangleMesh boundary = triangulate_quads(mesh.V, quads);
  const spatial::TriangleBVH boundary_bvh(boundary);
  const std::vector<double> corner_distance = vertex_distances(surface, boundary_bvh);
  const double spacing = mean_quad_edge(mesh.V, quads) / (s - 1);
  const Directed to_mesh = chunked_directed(surface.num_triangles(), [&](Index f) {
    return triangle_samples(surface, f, boundary_bvh,
                            triangle_intervals(longest_edge(surface, f), spacing, s),
                            corner_distance);
  });

  HausdorffReport r;
  r.mesh_to_surface_max = to_surface.max;
  r.mesh_to_surface_mean = area_mean(to_surface);
  r.surface_to_mesh_max = to_mesh.max;
  r.surface_to_mesh_mean = area_mean(to_mesh);
  r.worst_on_mesh = to_surface.max >= to_mesh.max;
  r.hausdorff = r.worst_on_mesh ? to_surface.max : to_mesh.max;
  r.worst_point = r.worst_on_mesh ? to_surface.worst : to_mesh.worst;
  return r;
}

std::array<double, 3> share_below(std::span<const double> values,
                                  const std::array<double, 3>& thresholds) {
  std::array<double, 3> share = {0, 0, 0};
  if (values.empty()) return share;
  for (const double v : values)
    for (size_t k = 0; k < 3; ++k) share[k] += v < thresholds[k];
  for (double& x : share) x /= double(values.size());
  return share;
}

}  // namespace octometric::hexmesh
