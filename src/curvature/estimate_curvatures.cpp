#include "curvature/estimate_curvatures.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace octometric::curvature {
namespace {

// Every loop below writes only the outputs of its own face or vertex and reads inputs
// in a fixed order, so results are bit-identical for any number of OpenMP threads.

/// Vertex -> incident (face, corner) pairs in increasing face order (CSR).
struct VertexFaces {
  std::vector<std::size_t> offset;   ///< #V + 1
  std::vector<Index> face;           ///< 3 #F
  std::vector<std::uint8_t> corner;  ///< 3 #F, which corner of `face` the vertex is
};

VertexFaces vertex_faces(const surface::TriangleMesh& mesh) {
  const Index nv = mesh.num_vertices(), nf = mesh.num_triangles();
  VertexFaces vf;
  vf.offset.assign(std::size_t(nv) + 1, 0);
  for (Index f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) ++vf.offset[std::size_t(mesh.F(f, c)) + 1];
  for (Index v = 0; v < nv; ++v) vf.offset[std::size_t(v) + 1] += vf.offset[std::size_t(v)];
  vf.face.resize(std::size_t(nf) * 3);
  vf.corner.resize(std::size_t(nf) * 3);
  std::vector<std::size_t> next(vf.offset.begin(), vf.offset.end() - 1);
  for (Index f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) {
      const std::size_t k = next[std::size_t(mesh.F(f, c))]++;
      vf.face[k] = f;
      vf.corner[k] = std::uint8_t(c);
    }
  return vf;
}

/// Symmetric 3x3 tensor (a second fundamental form written in world coordinates).
struct Sym3 {
  double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;

  /// xᵀ S y.
  double form(const Vec3& x, const Vec3& y) const {
    return x.x() * (xx * y.x() + xy * y.y() + xz * y.z()) +
           x.y() * (xy * y.x() + yy * y.y() + yz * y.z()) +
           x.z() * (xz * y.x() + yz * y.y() + zz * y.z());
  }
};

/// Right-handed orthonormal basis (b1, b2, n) of the plane normal to unit n, a smooth
/// function of n except across n.z = 0 (Duff et al., JCGT 6(1), 2017).
void tangent_basis(const Vec3& n, Vec3& b1, Vec3& b2) {
  const double sign = std::copysign(1.0, n.z());
  const double a = -1.0 / (sign + n.z());
  const double b = n.x() * n.y() * a;
  b1 = Vec3(1.0 + sign * n.x() * n.x() * a, sign * b, -sign * n.x());
  b2 = Vec3(b, sign + n.y() * n.y() * a, -n.y());
}

/// Minimal rotation taking unit `from` to unit `to`, applied to x ⟂ `from`
/// (Rusinkiewicz's rotate_coord_sys). False when the normals are (nearly) opposite and
/// the rotation is undefined.
bool rotate_tangent(const Vec3& from, const Vec3& to, Vec3& x) {
  const double one_plus_cos = 1.0 + from.dot(to);
  if (!(one_plus_cos > 1e-10)) return false;
  x -= (to.dot(x) / one_plus_cos) * (from + to);
  return true;
}

/// 2x2 symmetric tensor [a b; b c] in a vertex's (b1, b2) basis.
struct Sym2 {
  double a = 0, b = 0, c = 0;
};

/// Tensor `t` of a vertex with normal `n_from` and basis (f1, f2), expressed in the basis
/// (t1, t2) of a vertex with normal `n_to`. False if the normals are opposite.
bool transfer(const Sym2& t, const Vec3& n_from, const Vec3& f1, const Vec3& f2, const Vec3& n_to,
              const Vec3& t1, const Vec3& t2, Sym2& out) {
  Vec3 x1 = t1, x2 = t2;  // the target basis carried into the source tangent plane
  if (!rotate_tangent(n_to, n_from, x1) || !rotate_tangent(n_to, n_from, x2)) return false;
  const double p1 = x1.dot(f1), p2 = x1.dot(f2), q1 = x2.dot(f1), q2 = x2.dot(f2);
  out.a = p1 * (t.a * p1 + t.b * p2) + p2 * (t.b * p1 + t.c * p2);
  out.b = p1 * (t.a * q1 + t.b * q2) + p2 * (t.b * q1 + t.c * q2);
  out.c = q1 * (t.a * q1 + t.b * q2) + q2 * (t.b * q1 + t.c * q2);
  return true;
}

/// Mean length of the edges at each vertex (each interior edge seen from both faces).
std::vector<double> mean_edge_length(const surface::TriangleMesh& mesh, const VertexFaces& vf) {
  const Index nv = mesh.num_vertices();
  std::vector<double> mean(static_cast<std::size_t>(nv), 0.0);
#pragma omp parallel for schedule(static)
  for (Index v = 0; v < nv; ++v) {
    const std::size_t first = vf.offset[std::size_t(v)], last = vf.offset[std::size_t(v) + 1];
    if (first == last) continue;
    const Vec3 p = mesh.vertex(v);
    double sum = 0;
    for (std::size_t k = first; k < last; ++k) {
      const int c = vf.corner[k];
      sum += (mesh.corner(vf.face[k], (c + 1) % 3) - p).norm() +
             (mesh.corner(vf.face[k], (c + 2) % 3) - p).norm();
    }
    mean[std::size_t(v)] = sum / double(2 * (last - first));
  }
  return mean;
}

/// Per-face geometry: unit normal, the weight of the face normal in each corner's vertex
/// normal, and each corner's mixed Voronoi area (Meyer et al. 2003).
///
/// Normal weights after Max (JGT 4(2), 1999), as Rusinkiewicz uses: sin α / (|e1| |e2|)
/// for the corner angle α between edges e1, e2. Exact for vertices on a sphere and about
/// twice as accurate as angle weights on irregular meshes of other shapes. Edge lengths
/// are floored at 1/10 of the vertex's mean edge so a sliver with a tiny, noisy edge
/// cannot dominate the normal.
struct FaceGeometry {
  std::vector<Vec3> normal;                   ///< #F unit normals (zero if degenerate)
  std::vector<std::array<double, 3>> weight;  ///< #F normal weight per corner
  std::vector<std::array<double, 3>> area;    ///< #F mixed Voronoi area per corner
};

FaceGeometry face_geometry(const surface::TriangleMesh& mesh, const std::vector<double>& edge) {
  const Index nf = mesh.num_triangles();
  FaceGeometry g;
  g.normal.resize(std::size_t(nf));
  g.weight.resize(std::size_t(nf));
  g.area.resize(std::size_t(nf));
#pragma omp parallel for schedule(static)
  for (Index f = 0; f < nf; ++f) {
    const Vec3 p[3] = {mesh.corner(f, 0), mesh.corner(f, 1), mesh.corner(f, 2)};
    const Vec3 e[3] = {p[2] - p[1], p[0] - p[2], p[1] - p[0]};  // e[i] opposite corner i
    const Vec3 cross = e[2].cross(-e[1]);
    const double twice_area = cross.norm();
    auto& weight = g.weight[std::size_t(f)];
    auto& area = g.area[std::size_t(f)];
    if (!(twice_area > 0) || !std::isfinite(twice_area)) {
      g.normal[std::size_t(f)] = Vec3::Zero();
      weight = {0, 0, 0};
      area = {0, 0, 0};
      continue;
    }
    g.normal[std::size_t(f)] = cross / twice_area;
    double l2[3], d[3];  // squared edge lengths; dot of the two edges leaving corner i
    for (int i = 0; i < 3; ++i) l2[i] = e[i].squaredNorm();
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3, k = (i + 2) % 3;
      d[i] = -e[j].dot(e[k]);
      const double floor = 0.01 * edge[std::size_t(mesh.F(f, i))] * edge[std::size_t(mesh.F(f, i))];
      weight[std::size_t(i)] = twice_area / (std::max(l2[j], floor) * std::max(l2[k], floor));
    }
    const double a = 0.5 * twice_area;
    int obtuse = -1;
    for (int i = 0; i < 3; ++i)
      if (d[i] < 0) obtuse = i;
    if (obtuse >= 0) {
      for (int i = 0; i < 3; ++i) area[std::size_t(i)] = i == obtuse ? 0.5 * a : 0.25 * a;
    } else {
      // Voronoi: (|e_ij|² cot α_k + |e_ik|² cot α_j) / 8, cot α_m = d_m / (2 A).
      for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        area[std::size_t(i)] = (l2[k] * d[k] + l2[j] * d[j]) / (8.0 * twice_area);
      }
    }
  }
  return g;
}

/// Second fundamental form of face f fitted by least squares to the normal differences
/// along its three edges (Rusinkiewicz 2004, eq. 3), in world coordinates.
/// False for a degenerate face.
bool face_tensor(const surface::TriangleMesh& mesh, const Points& vertex_normal, Index f,
                 const Vec3& face_normal, Sym3& out) {
  Vec3 p[3], n[3];
  for (int c = 0; c < 3; ++c) {
    p[c] = mesh.corner(f, c);
    n[c] = vertex_normal.row(mesh.F(f, c)).transpose();
    if (n[c].squaredNorm() == 0) return false;
  }
  if (face_normal.squaredNorm() == 0) return false;
  const Vec3 u = (p[1] - p[0]).normalized();
  const Vec3 v = face_normal.cross(u);
  // Normal equations of [eu ev 0; 0 eu ev] (a b c)ᵀ = (dn·u, dn·v) over the three edges.
  double m00 = 0, m01 = 0, m11 = 0, m12 = 0, m22 = 0, r0 = 0, r1 = 0, r2 = 0;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    const Vec3 e = p[k] - p[j], dn = n[k] - n[j];
    const double eu = e.dot(u), ev = e.dot(v), du = dn.dot(u), dv = dn.dot(v);
    m00 += eu * eu;
    m01 += eu * ev;
    m11 += eu * eu + ev * ev;
    m22 += ev * ev;
    r0 += eu * du;
    r1 += ev * du + eu * dv;
    r2 += ev * dv;
  }
  m12 = m01;
  // M = [m00 m01 0; m01 m11 m12; 0 m12 m22], solved by its adjugate.
  const double c00 = m11 * m22 - m12 * m12, c01 = -m01 * m22, c02 = m01 * m12;
  const double det = m00 * c00 + m01 * c01;
  const double scale = m11 * m11 * m11;  // m11 = Σ|e|², so det / m11³ is scale-free
  if (!(std::abs(det) > 1e-12 * scale)) return false;
  const double c11 = m00 * m22, c12 = -m00 * m12, c22 = m00 * m11 - m01 * m01;
  const double a = (c00 * r0 + c01 * r1 + c02 * r2) / det;
  const double b = (c01 * r0 + c11 * r1 + c12 * r2) / det;
  const double c = (c02 * r0 + c12 * r1 + c22 * r2) / det;
  // S = a uuᵀ + b (uvᵀ + vuᵀ) + c vvᵀ
  out.xx = a * u.x() * u.x() + 2 * b * u.x() * v.x() + c * v.x() * v.x();
  out.yy = a * u.y() * u.y() + 2 * b * u.y() * v.y() + c * v.y() * v.y();
  out.zz = a * u.z() * u.z() + 2 * b * u.z() * v.z() + c * v.z() * v.z();
  out.xy = a * u.x() * u.y() + b * (u.x() * v.y() + v.x() * u.y()) + c * v.x() * v.y();
  out.xz = a * u.x() * u.z() + b * (u.x() * v.z() + v.x() * u.z()) + c * v.x() * v.z();
  out.yz = a * u.y() * u.z() + b * (u.y() * v.z() + v.y() * u.z()) + c * v.y() * v.z();
  return true;
}

/// Unique 1-ring neighbours of every vertex (CSR, ascending).
void vertex_neighbours(const surface::TriangleMesh& mesh, const VertexFaces& vf,
                       std::vector<std::size_t>& offset, std::vector<Index>& neighbour) {
  const Index nv = mesh.num_vertices();
  auto collect = [&](Index v, std::vector<Index>& out) {
    out.clear();
    for (std::size_t k = vf.offset[std::size_t(v)]; k < vf.offset[std::size_t(v) + 1]; ++k) {
      const Index f = vf.face[k];
      const int c = vf.corner[k];
      out.push_back(mesh.F(f, (c + 1) % 3));
      out.push_back(mesh.F(f, (c + 2) % 3));
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    // A vertex listed twice in a (degenerate) face would be its own neighbour.
    out.erase(std::remove(out.begin(), out.end(), v), out.end());
  };
  offset.assign(std::size_t(nv) + 1, 0);
#pragma omp parallel
  {
    std::vector<Index> scratch;
#pragma omp for schedule(static)
    for (Index v = 0; v < nv; ++v) {
      collect(v, scratch);
      offset[std::size_t(v) + 1] = scratch.size();
    }
  }
  for (Index v = 0; v < nv; ++v) offset[std::size_t(v) + 1] += offset[std::size_t(v)];
  neighbour.resize(offset.back());
#pragma omp parallel
  {
    std::vector<Index> scratch;
#pragma omp for schedule(static)
    for (Index v = 0; v < nv; ++v) {
      collect(v, scratch);
      std::copy(scratch.begin(), scratch.end(),
                neighbour.begin() + std::ptrdiff_t(offset[std::size_t(v)]));
    }
  }
}

/// True for vertices on an open edge (an edge of exactly one triangle).
std::vector<std::uint8_t> boundary_vertices(const surface::TriangleMesh& mesh,
                                            const VertexFaces& vf) {
  const Index nv = mesh.num_vertices();
  std::vector<std::uint8_t> boundary(static_cast<std::size_t>(nv), 0);
#pragma omp parallel
  {
    std::vector<Index> ends;  // far end of every edge at v, once per triangle using it
#pragma omp for schedule(static)
    for (Index v = 0; v < nv; ++v) {
      ends.clear();
      for (std::size_t k = vf.offset[std::size_t(v)]; k < vf.offset[std::size_t(v) + 1]; ++k) {
        const Index f = vf.face[k];
        const int c = vf.corner[k];
        ends.push_back(mesh.F(f, (c + 1) % 3));
        ends.push_back(mesh.F(f, (c + 2) % 3));
      }
      std::sort(ends.begin(), ends.end());
      for (std::size_t i = 0; i < ends.size(); ++i)
        if ((i == 0 || ends[i - 1] != ends[i]) && (i + 1 == ends.size() || ends[i + 1] != ends[i]))
          boundary[std::size_t(v)] = 1;
    }
  }
  return boundary;
}

// Vertex normal: the face normals with Max's weights (see FaceGeometry), unit, or zero
// for a vertex of no non-degenerate face.
Vec3 average_normal(const VertexFaces& vf, const FaceGeometry& geometry, Index v) {
  Vec3 n = Vec3::Zero();
  for (std::size_t k = vf.offset[std::size_t(v)], end = vf.offset[std::size_t(v) + 1]; k < end;
       ++k) {
    const auto f = std::size_t(vf.face[k]);
    n += geometry.weight[f][vf.corner[k]] * geometry.normal[f];
  }
  const double len = n.norm();
  return len > 0 && std::isfinite(len) ? Vec3(n / len) : Vec3(Vec3::Zero());
}

// The per-face and per-vertex tensors of the estimate, over the current vertex normals;
// each update rewrites only its own face's or vertex's entries.
struct TensorEstimate {
  const surface::TriangleMesh& mesh;
  const VertexFaces& vf;
  const FaceGeometry& geometry;
  const Points& normal;                 ///< #V by 3 vertex normals
  std::vector<Sym3> tensor;             ///< #F, world coordinates
  std::vector<std::uint8_t> tensor_ok;  ///< #F: tensor is defined
  std::vector<Sym2> vertex_tensor;      ///< #V, in the vertex basis (b1, b2)
  std::vector<double> vertex_area;      ///< #V: total mixed Voronoi weight

  TensorEstimate(const surface::TriangleMesh& m, const VertexFaces& faces, const FaceGeometry& g,
                 const Points& n)
      : mesh(m),
        vf(faces),
        geometry(g),
        normal(n),
        tensor(std::size_t(m.num_triangles())),
        tensor_ok(std::size_t(m.num_triangles())),
        vertex_tensor(std::size_t(m.num_vertices())),
        vertex_area(std::size_t(m.num_vertices()), 0.0) {}

  // Face f's second fundamental form from the normal differences along its edges
  // (Rusinkiewicz 2004, eq. 3).
  void update_face(Index f) {
    tensor_ok[std::size_t(f)] =
        face_tensor(mesh, normal, f, geometry.normal[std::size_t(f)], tensor[std::size_t(f)]);
  }

  // Vertex v's tensor in its basis (b1, b2): the face tensors restricted to the face
  // plane, carried into the vertex tangent plane by the minimal rotation n_f -> n_v,
  // weighted by the vertex's mixed Voronoi area in the face (Rusinkiewicz 2004).
  void update_vertex(Index v) {
    const Vec3 n = normal.row(v).transpose();
    vertex_tensor[std::size_t(v)] = {};
    vertex_area[std::size_t(v)] = 0;
    if (n.squaredNorm() == 0) return;
    Vec3 b1, b2;
    tangent_basis(n, b1, b2);
    Sym2 sum;
    double weight = 0;
    for (std::size_t k = vf.offset[std::size_t(v)], end = vf.offset[std::size_t(v) + 1]; k < end;
         ++k) {
      const auto f = std::size_t(vf.face[k]);
      if (!tensor_ok[f]) continue;
      Vec3 x1 = b1, x2 = b2;
      if (!rotate_tangent(n, geometry.normal[f], x1) || !rotate_tangent(n, geometry.normal[f], x2))
        continue;
      const double w = geometry.area[f][vf.corner[k]];
      const Sym3& s = tensor[f];
      sum.a += w * s.form(x1, x1);
      sum.b += w * s.form(x1, x2);
      sum.c += w * s.form(x2, x2);
      weight += w;
    }
    if (weight > 0)
      vertex_tensor[std::size_t(v)] = {sum.a / weight, sum.b / weight, sum.c / weight};
    vertex_area[std::size_t(v)] = weight;
  }
};

// The vertices on an open edge, the faces touching them, and those faces' vertices: what
// the boundary normal correction rewrites.
struct BoundaryRegion {
  std::vector<Index> boundary, faces, vertices;  ///< ascending
};

BoundaryRegion boundary_region(const surface::TriangleMesh& mesh, const VertexFaces& vf) {
  const Index nv = mesh.num_vertices(), nf = mesh.num_triangles();
  const std::vector<std::uint8_t> boundary = boundary_vertices(mesh, vf);
  BoundaryRegion r;
  for (Index v = 0; v < nv; ++v)
    if (boundary[std::size_t(v)]) r.boundary.push_back(v);
  if (!r.boundary.empty()) {
    std::vector<std::uint8_t> near(static_cast<std::size_t>(nv), 0);
    for (Index f = 0; f < nf; ++f)
      if (boundary[std::size_t(mesh.F(f, 0))] || boundary[std::size_t(mesh.F(f, 1))] ||
          boundary[std::size_t(mesh.F(f, 2))]) {
        r.faces.push_back(f);
        for (int c = 0; c < 3; ++c) near[std::size_t(mesh.F(f, c))] = 1;
      }
    for (Index v = 0; v < nv; ++v)
      if (near[std::size_t(v)]) r.vertices.push_back(v);
  }
  return r;
}

// A boundary vertex's measured average normal rotated back by the tilt its one-sided fan
// gives it, the tilt predicted from the vertex's osculating paraboloid (current normal
// and tensor); the measured normal when the prediction cannot be trusted.
Vec3 refined_normal(const TensorEstimate& est, Index v) {
  const surface::TriangleMesh& mesh = est.mesh;
  const VertexFaces& vf = est.vf;
  const Vec3 measured = average_normal(vf, est.geometry, v);
  const Vec3 n = est.normal.row(v).transpose();
  if (n.squaredNorm() == 0 || est.vertex_area[std::size_t(v)] == 0) return measured;
  Vec3 b1, b2;
  tangent_basis(n, b1, b2);
  const Sym2& t = est.vertex_tensor[std::size_t(v)];
  const Vec3 p = mesh.vertex(v);
  auto lift = [&](const Vec3& q) {  // q on the paraboloid, n·x = -x_tᵀ S x_t / 2
    const Vec3 d = q - p;
    const double x = d.dot(b1), y = d.dot(b2);
    return Vec3(x * b1 + y * b2 - 0.5 * (t.a * x * x + 2 * t.b * x * y + t.c * y * y) * n);
  };
  Vec3 predicted = Vec3::Zero();
  for (std::size_t k = vf.offset[std::size_t(v)], end = vf.offset[std::size_t(v) + 1]; k < end;
       ++k) {
    const auto f = std::size_t(vf.face[k]);
    const int c = vf.corner[k];
    const Vec3 face =
        lift(mesh.corner(Index(f), (c + 1) % 3)).cross(lift(mesh.corner(Index(f), (c + 2) % 3)));
    const double len = face.norm();
    if (len > 0) predicted += est.geometry.weight[f][std::size_t(c)] * (face / len);
  }
  const double len = predicted.norm();
  if (!(len > 0) || !std::isfinite(len)) return measured;
  predicted /= len;
  // Trust the prediction only for a tilt of a few tens of degrees (coarse or odd fans).
  if (predicted.dot(n) < 0.9) return measured;
  // Rotation taking `predicted` to n, applied to `measured`.
  const Vec3 s = predicted + n;
  const Vec3 r =
      measured + 2 * predicted.dot(measured) * n - (s.dot(measured) / (1 + predicted.dot(n))) * s;
  return r.normalized();
}

// Boundary normals. The fan of a boundary vertex is one-sided, so its average normal is
// tilted toward the interior by O(h κ), which the edge normal differences turn into an
// O(1) error of κ across the boundary (-44% on a sphere cap). Each pass rotates the
// measured normals back by the predicted tilt (refined_normal) and re-estimates the
// faces and vertices nearby; a fixed point iteration, contracting by about the relative
// error of the tensor at each pass. Stops when no normal moves by more than 1e-6 (the max
// is exact, hence deterministic).
void correct_boundary_normals(const BoundaryRegion& region, Points& normal, TensorEstimate& est) {
  constexpr int max_boundary_passes = 8;
  const std::vector<Index>& boundary = region.boundary;
  for (int pass = 0; pass < max_boundary_passes && !boundary.empty(); ++pass) {
    std::vector<Vec3> refined(boundary.size());
    double largest_move = 0;
#pragma omp parallel for schedule(static) reduction(max : largest_move)
    for (std::size_t i = 0; i < boundary.size(); ++i) {
      refined[i] = refined_normal(est, boundary[i]);
      largest_move =
          std::max(largest_move, (refined[i] - normal.row(boundary[i]).transpose()).norm());
    }
    for (std::size_t i = 0; i < boundary.size(); ++i)
      normal.row(boundary[i]) = refined[i].transpose();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < region.faces.size(); ++i) est.update_face(region.faces[i]);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < region.vertices.size(); ++i) est.update_vertex(region.vertices[i]);
    if (largest_move < 1e-6) break;
  }
}

// Optional smoothing: `rings` passes of area-weighted averaging over the 1-ring, each
// neighbour tensor carried into the vertex frame first; the support of the result is
// the rings-ring neighbourhood.
void smooth_vertex_tensors(const surface::TriangleMesh& mesh, const VertexFaces& vf,
                           const Points& normal, const std::vector<double>& vertex_area, int rings,
                           std::vector<Sym2>& vertex_tensor) {
  const Index nv = mesh.num_vertices();
  std::vector<std::size_t> offset;
  std::vector<Index> neighbour;
  vertex_neighbours(mesh, vf, offset, neighbour);
  std::vector<Sym2> next(static_cast<std::size_t>(nv));
  for (int pass = 0; pass < rings; ++pass) {
#pragma omp parallel for schedule(static)
    for (Index v = 0; v < nv; ++v) {
      const double own = vertex_area[std::size_t(v)];
      next[std::size_t(v)] = vertex_tensor[std::size_t(v)];
      if (!(own > 0)) continue;
      const Vec3 n = normal.row(v).transpose();
      Vec3 b1, b2;
      tangent_basis(n, b1, b2);
      const Sym2& t = vertex_tensor[std::size_t(v)];
      Sym2 sum{own * t.a, own * t.b, own * t.c};
      double weight = own;
      for (std::size_t k = offset[std::size_t(v)]; k < offset[std::size_t(v) + 1]; ++k) {
        const Index w = neighbour[k];
        const double aw = vertex_area[std::size_t(w)];
        if (!(aw > 0)) continue;
        const Vec3 nw = normal.row(w).transpose();
        Vec3 w1, w2;
        tangent_basis(nw, w1, w2);
        Sym2 moved;
        if (!transfer(vertex_tensor[std::size_t(w)], nw, w1, w2, n, b1, b2, moved)) continue;
        sum.a += aw * moved.a;
        sum.b += aw * moved.b;
        sum.c += aw * moved.c;
        weight += aw;
      }
      next[std::size_t(v)] = {sum.a / weight, sum.b / weight, sum.c / weight};
    }
    vertex_tensor.swap(next);
  }
}

// Principal curvatures and directions of each vertex tensor [a b; b c] in closed form,
// k1 the one of larger magnitude; vertices with a zero normal are left at zero.
void principal_curvatures(const std::vector<Sym2>& vertex_tensor, VertexCurvature& out) {
  const Index nv = Index(out.normal.rows());
#pragma omp parallel for schedule(static)
  for (Index v = 0; v < nv; ++v) {
    const Vec3 n = out.normal.row(v).transpose();
    if (n.squaredNorm() == 0) continue;
    Vec3 b1, b2;
    tangent_basis(n, b1, b2);
    const Sym2& t = vertex_tensor[std::size_t(v)];
    const double mean = 0.5 * (t.a + t.c), half_diff = 0.5 * (t.a - t.c);
    const double radius = std::hypot(half_diff, t.b);
    const double theta = 0.5 * std::atan2(t.b, half_diff);  // direction of mean + radius
    const double cs = std::cos(theta), sn = std::sin(theta);
    const double k_max = mean + radius, k_min = mean - radius;
    Vec3 d1;
    if (std::abs(k_max) >= std::abs(k_min)) {
      out.k1[v] = k_max;
      out.k2[v] = k_min;
      d1 = cs * b1 + sn * b2;
    } else {
      out.k1[v] = k_min;
      out.k2[v] = k_max;
      d1 = -sn * b1 + cs * b2;
    }
    d1.normalize();
    out.t1.row(v) = d1.transpose();
    out.t2.row(v) = n.cross(d1).transpose();
  }
}

}  // namespace

VertexCurvature estimate_curvatures(const surface::TriangleMesh& mesh, const Options& options) {
  options.validate();
  const Index nv = mesh.num_vertices(), nf = mesh.num_triangles();
  const VertexFaces vf = vertex_faces(mesh);
  VertexCurvature out;
  out.normal.setZero(nv, 3);
  out.k1.setZero(nv);
  out.k2.setZero(nv);
  out.t1.setZero(nv, 3);
  out.t2.setZero(nv, 3);
  std::vector<Sym2> vertex_tensor;
  std::vector<double> vertex_area;
  {
    const FaceGeometry geometry = face_geometry(mesh, mean_edge_length(mesh, vf));
#pragma omp parallel for schedule(static)
    for (Index v = 0; v < nv; ++v) out.normal.row(v) = average_normal(vf, geometry, v).transpose();
    TensorEstimate est(mesh, vf, geometry, out.normal);
#pragma omp parallel for schedule(static)
    for (Index f = 0; f < nf; ++f) est.update_face(f);
#pragma omp parallel for schedule(static)
    for (Index v = 0; v < nv; ++v) est.update_vertex(v);
    correct_boundary_normals(boundary_region(mesh, vf), out.normal, est);
    vertex_tensor = std::move(est.vertex_tensor);
    vertex_area = std::move(est.vertex_area);
  }  // the face tensors and the face geometry are freed here
  if (options.smoothing_rings > 0)
    smooth_vertex_tensors(mesh, vf, out.normal, vertex_area, options.smoothing_rings,
                          vertex_tensor);
  principal_curvatures(vertex_tensor, out);
  return out;
}

}  // namespace octometric::curvature
