#include "hexmesh/boundary_fit.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <queue>
#include <utility>

#include "hexmesh/fit_measures.hpp"

namespace octometric::hexmesh {
namespace {

constexpr double kDistanceWeight = 4;  // path cost: length + this × distance to the curve
constexpr double kReach = 2;           // path vertices within this × mean edge of the curve
constexpr double kFacingReach = 3;     // facing triangles sought within this × mean edge

// The boundary's vertex graph (CSR) and quads, from the quads with one hex.
struct BoundaryGraph {
  std::vector<Index> vertices;  ///< ascending
  std::vector<size_t> start;    ///< #V + 1
  std::vector<Index> next;
  Quads quad;                      ///< the boundary quads
  std::vector<size_t> quad_start;  ///< #V + 1: each vertex's boundary quads (CSR)
  std::vector<Index> quads;
  double mean_edge = 0;
};

BoundaryGraph boundary_graph(const HexMesh& mesh) {
  BoundaryGraph g;
  g.quad = boundary_quads(mesh);
  const Index nq = Index(g.quad.rows());
  std::vector<std::pair<Index, Index>> edges;  // directed, both ways
  for (Index q = 0; q < nq; ++q)
    for (int k = 0; k < 4; ++k) {
      const Index u = g.quad(q, k), w = g.quad(q, (k + 1) % 4);
      edges.emplace_back(u, w);
      edges.emplace_back(w, u);
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  g.start.assign(size_t(mesh.vertices()) + 1, 0);
  double total = 0;
  for (const auto& [a, b] : edges) {
    ++g.start[size_t(a) + 1];
    g.next.push_back(b);
    total += (mesh.V.row(a) - mesh.V.row(b)).norm();
  }
  for (size_t v = 0; v < size_t(mesh.vertices()); ++v) {
    if (g.start[v + 1] > 0) g.vertices.push_back(Index(v));
    g.start[v + 1] += g.start[v];
  }
  g.mean_edge = g.next.empty() ? 0 : total / double(g.next.size());
  g.quad_start.assign(size_t(mesh.vertices()) + 1, 0);
  for (Index q = 0; q < nq; ++q)
    for (int k = 0; k < 4; ++k) ++g.quad_start[size_t(g.quad(q, k)) + 1];
  for (size_t v = 0; v < size_t(mesh.vertices()); ++v) g.quad_start[v + 1] += g.quad_start[v];
  g.quads.resize(g.quad_start.back());
  std::vector<size_t> fill(g.quad_start.begin(), g.quad_start.end() - 1);
  for (Index q = 0; q < nq; ++q)
    for (int k = 0; k < 4; ++k) g.quads[fill[size_t(g.quad(q, k))]++] = q;
  return g;
}

// u, v and w are corners of one boundary quad: a chain u → v → w would run along two
// sides of it, a face with a straight angle at v once the chain is on the curve (not taken).
bool one_quad(const BoundaryGraph& g, Index u, Index v, Index w) {
  for (size_t i = g.quad_start[size_t(v)]; i < g.quad_start[size_t(v) + 1]; ++i) {
    const Index q = g.quads[i];
    bool has_u = false, has_w = false;
    for (int k = 0; k < 4; ++k) {
      has_u = has_u || g.quad(q, k) == u;
      has_w = has_w || g.quad(q, k) == w;
    }
    if (has_u && has_w) return true;
  }
  return false;
}

Vec3 point(const HexMesh& mesh, Index v) {
  return mesh.V.row(v).transpose();
}

// The closest point of `tree`'s surface to p among the triangles facing the way n does
// (n_t · n > 0) within `reach` of p; the plain closest point when none does. On a wall
// thinner than the mesh, a vertex then lands on its own side, not on the far face.
spatial::MeshPoint facing_closest(const spatial::TriangleBVH& tree, const Vec3& p, const Vec3& n,
                                  double reach) {
  const spatial::MeshPoint facing = tree.closest_point_facing(p, n, reach);
  return facing.triangle >= 0 ? facing : tree.closest_point(p);
}

// Each boundary vertex's outward normal: the sum of its quads' area vectors, normalised.
std::vector<Vec3> vertex_normals(const HexMesh& mesh, const BoundaryGraph& g) {
  std::vector<Vec3> n(size_t(mesh.vertices()), Vec3::Zero());
  for (Index q = 0; q < Index(g.quad.rows()); ++q) {
    const Vec3 a = point(mesh, g.quad(q, 0)), b = point(mesh, g.quad(q, 1)),
               c = point(mesh, g.quad(q, 2)), d = point(mesh, g.quad(q, 3));
    const Vec3 area = 0.5 * (c - a).cross(d - b);
    for (int k = 0; k < 4; ++k) n[size_t(g.quad(q, k))] += area;
  }
  for (Vec3& v : n)
    if (v.norm() > 0) v.normalize();
  return n;
}

// Step 0: each boundary quad's patch, that of the surface point closest to its centre.
std::vector<Index> quad_patches(const HexMesh& mesh, const BoundaryGraph& g,
                                const spatial::TriangleBVH& bvh, const PatchSurfaces& patches,
                                double reach) {
  std::vector<Index> patch(size_t(g.quad.rows()));
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t q = 0; q < std::ptrdiff_t(g.quad.rows()); ++q) {
    const Vec3 a = point(mesh, g.quad(q, 0)), b = point(mesh, g.quad(q, 1)),
               c = point(mesh, g.quad(q, 2)), d = point(mesh, g.quad(q, 3));
    const Vec3 n = (c - a).cross(d - b);
    const Index t = facing_closest(bvh, (a + b + c + d) / 4, n, reach).triangle;
    patch[size_t(q)] = patches.tri2patch[size_t(t)];
  }
  return patch;
}

// A vertex all of whose boundary quads took one patch keeps to it; else -1.
std::vector<Index> vertex_patches(const HexMesh& mesh, const BoundaryGraph& g,
                                  const std::vector<Index>& quad_patch) {
  std::vector<Index> patch(size_t(mesh.vertices()), -1);
  std::vector<char> mixed(size_t(mesh.vertices()), 0);
  for (Index q = 0; q < Index(g.quad.rows()); ++q)
    for (int k = 0; k < 4; ++k) {
      const Index v = g.quad(q, k);
      if (patch[size_t(v)] < 0 && !mixed[size_t(v)])
        patch[size_t(v)] = quad_patch[size_t(q)];
      else if (patch[size_t(v)] != quad_patch[size_t(q)])
        mixed[size_t(v)] = 1;
    }
  for (size_t v = 0; v < patch.size(); ++v)
    if (mixed[v]) patch[v] = -1;
  return patch;
}

// The free boundary vertex nearest to p (lowest id on a tie), or -1.
Index nearest_free(const HexMesh& mesh, const BoundaryGraph& g, const std::vector<VertexRole>& role,
                   const Vec3& p) {
  Index best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (Index v : g.vertices) {
    if (role[size_t(v)] != VertexRole::surface) continue;
    const double d = (point(mesh, v) - p).squaredNorm();
    if (d < best_d) best_d = d, best = v;
  }
  return best;
}

// The cheapest chain from s to t through surface vertices near the curve (Dijkstra on the
// vertices, ties by vertex id); empty if none. `banned` vertices are not entered (t
// excepted), nor is a step along a second side of the quad the last step ran along
// (checked against the settled predecessor) taken.
std::vector<Index> chain(const HexMesh& mesh, const BoundaryGraph& g,
                         const std::vector<VertexRole>& role, const FeatureCurve& curve, Index s,
                         Index t, const std::vector<char>& banned) {
  const double reach = kReach * g.mean_edge;
  std::vector<double> cost(size_t(mesh.vertices()), std::numeric_limits<double>::infinity());
  std::vector<Index> from(size_t(mesh.vertices()), -1);
  using Item = std::pair<double, Index>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  cost[size_t(s)] = 0;
  queue.emplace(0.0, s);
  while (!queue.empty()) {
    const auto [c, v] = queue.top();
    queue.pop();
    if (c > cost[size_t(v)]) continue;
    if (v == t) break;
    for (size_t k = g.start[size_t(v)]; k < g.start[size_t(v) + 1]; ++k) {
      const Index w = g.next[k];
      if (w != t && (role[size_t(w)] != VertexRole::surface || banned[size_t(w)])) continue;
      const double off = (curve.closest_point(point(mesh, w)) - point(mesh, w)).norm();
      if (w != t && off > reach) continue;
      if (from[size_t(v)] >= 0 && one_quad(g, from[size_t(v)], v, w)) continue;
      const double next = c + (point(mesh, w) - point(mesh, v)).norm() + kDistanceWeight * off;
      if (next < cost[size_t(w)]) {
        cost[size_t(w)] = next;
        from[size_t(w)] = v;
        queue.emplace(next, w);
      }
    }
  }
  std::vector<Index> path;
  if (from[size_t(t)] < 0) return path;
  for (Index v = t; v != s; v = from[size_t(v)]) path.push_back(v);
  path.push_back(s);
  std::reverse(path.begin(), path.end());
  return path;
}

// Puts a captured chain's inner vertices on curve `id`.
void assign_chain(HexMesh& mesh, const std::vector<Index>& path, Index id,
                  const FeatureCurve& curve, BoundaryFit& fit) {
  for (size_t i = 1; i + 1 < path.size(); ++i) {
    const Index v = path[i];
    fit.role[size_t(v)] = VertexRole::curve;
    fit.curve[size_t(v)] = id;
    mesh.V.row(v) = curve.closest_point(point(mesh, v)).transpose();
  }
}

// With the boundary quads' patches and the curve's two sides known: the boundary vertices
// that do not touch a quad of each side, banned from the curve's chain. A chain's vertex
// is where the boundary turns from one side to the other; a vertex of one side only,
// taken, drags that side's face (on two plates across a gap, the side face's middle)
// onto the curve and flattens the hexes between. A curve with no chain left is missed.
std::vector<char> one_sided(const HexMesh& mesh, const BoundaryGraph& g,
                            const std::vector<Index>& quad_patch, const FeatureCurve& curve) {
  std::vector<char> banned(size_t(mesh.vertices()), 0);
  if (quad_patch.empty() || curve.patches[0] < 0 || curve.patches[1] < 0) return banned;
  for (Index v : g.vertices) {
    bool side[2] = {false, false};
    for (size_t i = g.quad_start[size_t(v)]; i < g.quad_start[size_t(v) + 1]; ++i)
      for (int k = 0; k < 2; ++k)
        side[k] = side[k] || quad_patch[size_t(g.quads[i])] == curve.patches[k];
    banned[size_t(v)] = !(side[0] && side[1]);
  }
  return banned;
}

// Captures one curve between its end vertices (or around a loop); false if it cannot.
bool capture_curve(HexMesh& mesh, const BoundaryGraph& g, const std::vector<Index>& quad_patch,
                   const FeatureCurve& curve, Index id, Index s, Index t, BoundaryFit& fit) {
  std::vector<char> banned = one_sided(mesh, g, quad_patch, curve);
  if (s != t) {
    const std::vector<Index> path = chain(mesh, g, fit.role, curve, s, t, banned);
    if (path.size() < 2) return false;
    assign_chain(mesh, path, id, curve, fit);
    return true;
  }
  // A loop: through the vertex nearest its middle and back another way.
  const Index m = nearest_free(mesh, g, fit.role, curve.point_at(curve.length() / 2));
  if (m < 0 || m == s) return false;
  const std::vector<Index> there = chain(mesh, g, fit.role, curve, s, m, banned);
  if (there.size() < 2) return false;
  for (Index v : there) banned[size_t(v)] = banned[size_t(v)] || v != s;
  const std::vector<Index> back = chain(mesh, g, fit.role, curve, m, s, banned);
  if (back.size() < 3) return false;
  assign_chain(mesh, there, id, curve, fit);
  assign_chain(mesh, back, id, curve, fit);
  fit.role[size_t(m)] = VertexRole::curve;
  fit.curve[size_t(m)] = id;
  mesh.V.row(m) = curve.closest_point(point(mesh, m)).transpose();
  return true;
}

// Step 2: each corner to the nearest boundary vertex not yet taken; returns corner → vertex.
std::vector<Index> capture_corners(HexMesh& mesh, const BoundaryGraph& g,
                                   const FeatureSet& features, BoundaryFit& fit) {
  std::vector<Index> vertex_of(features.corners.size(), -1);
  for (size_t c = 0; c < features.corners.size(); ++c) {
    const Index v = nearest_free(mesh, g, fit.role, features.corners[c]);
    if (v < 0) continue;
    vertex_of[c] = v;
    fit.role[size_t(v)] = VertexRole::fixed;
    fit.corner_of[size_t(v)] = Index(c);
    mesh.V.row(v) = features.corners[c].transpose();
    ++fit.corners_captured;
  }
  return vertex_of;
}

}  // namespace

PatchSurfaces patch_surfaces(const surface::TriangleMesh& surface,
                             const surface::Patches& patches) {
  PatchSurfaces p;
  p.tri2patch = patches.tri2patch;
  std::vector<std::vector<Index>> tris(size_t(patches.count));
  for (Index f = 0; f < surface.num_triangles(); ++f)
    tris[size_t(patches.tri2patch[size_t(f)])].push_back(f);
  for (const auto& list : tris) {
    auto m = std::make_unique<surface::TriangleMesh>();
    m->V = surface.V;  // all vertices: the ids stay those of the surface
    m->F.resize(Index(list.size()), 3);
    for (size_t i = 0; i < list.size(); ++i) m->F.row(Index(i)) = surface.F.row(list[i]);
    p.bvh.push_back(std::make_unique<spatial::TriangleBVH>(*m));
    p.mesh.push_back(std::move(m));
  }
  return p;
}

BoundaryFit fit_boundary(HexMesh& mesh, const spatial::TriangleBVH& bvh, const FeatureSet& features,
                         const PatchSurfaces* patches) {
  BoundaryFit fit;
  fit.role.assign(size_t(mesh.vertices()), VertexRole::free);
  fit.curve.assign(size_t(mesh.vertices()), -1);
  const BoundaryGraph g = boundary_graph(mesh);
  fit.boundary_vertices = Index(g.vertices.size());
  std::vector<Index> quad_patch;
  fit.patch.assign(size_t(mesh.vertices()), -1);
  fit.normal = vertex_normals(mesh, g);
  fit.corner_of.assign(size_t(mesh.vertices()), -1);
  fit.captured.assign(features.curves.size(), 0);
  fit.dropped_curve.assign(features.curves.size(), 0);
  fit.reach = kFacingReach * g.mean_edge;
  if (patches && patches->bvh.size() > 1) {
    quad_patch = quad_patches(mesh, g, bvh, *patches, fit.reach);
    fit.patch = vertex_patches(mesh, g, quad_patch);
  }
  std::vector<double> moved(g.vertices.size(), 0);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(g.vertices.size()); ++i) {
    const Index v = g.vertices[size_t(i)];
    const Index patch = fit.patch[size_t(v)];
    const auto& tree = patch >= 0 ? *patches->bvh[size_t(patch)] : bvh;
    const Vec3 p = facing_closest(tree, point(mesh, v), fit.normal[size_t(v)], fit.reach).point;
    moved[size_t(i)] = (p - point(mesh, v)).norm();
    mesh.V.row(v) = p.transpose();
    fit.role[size_t(v)] = VertexRole::surface;
  }
  for (double d : moved) fit.largest_move = std::max(fit.largest_move, d);
  fit.corners = Index(features.corners.size());
  const std::vector<Index> corner_vertex = capture_corners(mesh, g, features, fit);
  fit.curves = Index(features.curves.size());
  for (size_t c = 0; c < features.curves.size(); ++c) {
    const FeatureCurve& curve = features.curves[c];
    const double length = curve.length();
    fit.curves_length += length;
    Index s = curve.first_corner >= 0 ? corner_vertex[size_t(curve.first_corner)] : -1;
    Index t = curve.last_corner >= 0 ? corner_vertex[size_t(curve.last_corner)] : -1;
    if (curve.first_corner < 0) {  // a loop without corners: anchor it at a fixed vertex
      s = t = nearest_free(mesh, g, fit.role, curve.points.front());
      if (s >= 0) {
        fit.role[size_t(s)] = VertexRole::fixed;
        mesh.V.row(s) = curve.points.front().transpose();
      }
    }
    if (s >= 0 && t >= 0 && capture_curve(mesh, g, quad_patch, curve, Index(c), s, t, fit))
      ++fit.curves_captured, fit.captured[c] = 1;
    else
      fit.missed_length += length;
  }
  return fit;
}

// Whether q (in the plane of the triangle a b c with normal n) is farther than `margin`
// inside all three of its edges: the surface is that plane around q, where on an edge or
// a corner of the triangles it is not (a crease).
bool inside_triangle(const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& n,
                     double margin) {
  const Vec3 unit = n.normalized();
  const std::array<Vec3, 3> corner = {a, b, c};
  for (int i = 0; i < 3; ++i) {
    const Vec3 e = corner[size_t((i + 1) % 3)] - corner[size_t(i)];
    const Vec3 inward = unit.cross(e).normalized();
    if (!((q - corner[size_t(i)]).dot(inward) > margin)) return false;
  }
  return true;
}

// The surface a surface vertex keeps to: its patch's, or the whole surface.
const spatial::TriangleBVH& SurfaceProjector::surface_tree(Index vertex) const {
  const Index patch = fit_.patch[size_t(vertex)];
  return patch >= 0 ? *patches_->bvh[size_t(patch)] : bvh_;
}

// The closest point of a surface vertex's surface facing its way.
spatial::MeshPoint SurfaceProjector::surface_point(Index vertex, const Vec3& p) const {
  return facing_closest(surface_tree(vertex), p, fit_.normal[size_t(vertex)], fit_.reach);
}

Mat3 SurfaceProjector::tangents(Index vertex, const Vec3& p, int dims, double step) const {
  if (fit_.role[size_t(vertex)] != VertexRole::surface || dims != 2)
    return VertexProjector::tangents(vertex, p, dims, step);
  const spatial::MeshPoint q = surface_point(vertex, p);
  if (q.triangle < 0) return VertexProjector::tangents(vertex, p, dims, step);
  const surface::TriangleMesh& m = surface_tree(vertex).mesh();
  const Vec3 a = m.corner(q.triangle, 0), b = m.corner(q.triangle, 1), c = m.corner(q.triangle, 2);
  const Vec3 n = (b - a).cross(c - a);
  if (!(n.norm() > 0) || !inside_triangle(q.point, a, b, c, n, step))
    return VertexProjector::tangents(vertex, p, dims, step);
  Mat3 u = Mat3::Zero();
  u.col(0) = n.unitOrthogonal();
  u.col(1) = n.normalized().cross(u.col(0));
  return u;
}

Vec3 SurfaceProjector::project(Index vertex, const Vec3& p) const {
  switch (fit_.role[size_t(vertex)]) {
    case VertexRole::surface:
      return surface_point(vertex, p).point;
    case VertexRole::curve:
      return features_.curves[size_t(fit_.curve[size_t(vertex)])].closest_point(p);
    default:
      return p;
  }
}

}  // namespace octometric::hexmesh
