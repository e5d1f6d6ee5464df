#include "shapes/shapes.hpp"

#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <tuple>
#include <vector>

#include "core/error.hpp"

namespace octometric::shapes {
namespace {

// Triangle soup welded by exact lattice keys: generators emit shared points through the
// same arithmetic, so rounding to 1e-9 of the shape's size merges them reliably.
class SoupBuilder {
 public:
  explicit SoupBuilder(double scale) : quantum_(1e-9 * scale) {}

  Index vertex(const Vec3& p) {
    const auto key = std::make_tuple(std::llround(p.x() / quantum_), std::llround(p.y() / quantum_),
                                     std::llround(p.z() / quantum_));
    auto [it, inserted] = index_.try_emplace(key, static_cast<Index>(points_.size()));
    if (inserted) points_.push_back(p);
    return it->second;
  }
  void triangle(const Vec3& a, const Vec3& b, const Vec3& c) {
    tris_.push_back({vertex(a), vertex(b), vertex(c)});
  }
  // Grid of n x n quads spanning origin + [0,1] u + [0,1] v; normal along u x v.
  void quad_grid(const Vec3& origin, const Vec3& u, const Vec3& v, int nu, int nv) {
    for (int i = 0; i < nu; ++i)
      for (int j = 0; j < nv; ++j) {
        const Vec3 p00 = origin + u * (double(i) / nu) + v * (double(j) / nv);
        const Vec3 p10 = origin + u * (double(i + 1) / nu) + v * (double(j) / nv);
        const Vec3 p11 = origin + u * (double(i + 1) / nu) + v * (double(j + 1) / nv);
        const Vec3 p01 = origin + u * (double(i) / nu) + v * (double(j + 1) / nv);
        // Alternate the diagonal so grids have no global directional bias.
        if ((i + j) % 2 == 0) {
          triangle(p00, p10, p11);
          triangle(p00, p11, p01);
        } else {
          triangle(p00, p10, p01);
          triangle(p10, p11, p01);
        }
      }
  }
  // Triangle a, b, c (counter-clockwise = outward) subdivided into n^2 triangles.
  void triangle_grid(const Vec3& a, const Vec3& b, const Vec3& c, int n) {
    auto at = [&](int i, int j) {  // i steps toward b, j toward c
      return Vec3(a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n));
    };
    for (int j = 0; j < n; ++j)
      for (int i = 0; i + j < n; ++i) {
        triangle(at(i, j), at(i + 1, j), at(i, j + 1));
        if (i + j + 1 < n) triangle(at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
      }
  }
  surface::TriangleMesh finish() const {
    surface::TriangleMesh m;
    m.V.resize(static_cast<Eigen::Index>(points_.size()), 3);
    for (size_t i = 0; i < points_.size(); ++i) m.V.row(Eigen::Index(i)) = points_[i];
    m.F.resize(static_cast<Eigen::Index>(tris_.size()), 3);
    for (size_t i = 0; i < tris_.size(); ++i)
      for (int c = 0; c < 3; ++c) m.F(Eigen::Index(i), c) = tris_[i][c];
    return m;
  }

 private:
  double quantum_;
  std::map<std::tuple<long long, long long, long long>, Index> index_;
  std::vector<Vec3> points_;
  std::vector<std::array<Index, 3>> tris_;
};

void require(bool ok, const char* what) {
  if (!ok) throw BadOption(std::string("shapes: ") + what);
}

}  // namespace

surface::TriangleMesh icosphere(double radius, int subdivisions, const Vec3& centre) {
  require(radius > 0 && subdivisions >= 0 && subdivisions <= 10, "icosphere parameters");
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> pts = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                           {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                           {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : pts) p.normalize();
  std::vector<std::array<Index, 3>> tris = {
      {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<Index, Index>, Index> mid;
    auto midpoint = [&](Index a, Index b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      pts.push_back((pts[a] + pts[b]).normalized());
      const Index id = static_cast<Index>(pts.size() - 1);
      mid.emplace(key, id);
      return id;
    };
    std::vector<std::array<Index, 3>> next;
    next.reserve(tris.size() * 4);
    for (const auto& f : tris) {
      const Index ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({f[1], bc, ab});
      next.push_back({f[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    tris.swap(next);
  }
  surface::TriangleMesh m;
  m.V.resize(Eigen::Index(pts.size()), 3);
  for (size_t i = 0; i < pts.size(); ++i) m.V.row(Eigen::Index(i)) = centre + radius * pts[i];
  m.F.resize(Eigen::Index(tris.size()), 3);
  for (size_t i = 0; i < tris.size(); ++i) {
    const Vec3 n = (pts[tris[i][1]] - pts[tris[i][0]]).cross(pts[tris[i][2]] - pts[tris[i][0]]);
    const bool outward = n.dot(pts[tris[i][0]]) > 0;
    m.F.row(Eigen::Index(i)) << tris[i][0], outward ? tris[i][1] : tris[i][2],
        outward ? tris[i][2] : tris[i][1];
  }
  return m;
}

surface::TriangleMesh cylinder(double radius, double length, int n_around, int n_along) {
  require(radius > 0 && length > 0 && n_around >= 3 && n_along >= 1, "cylinder parameters");
  SoupBuilder b(std::max(radius, length));
  const double pi = std::numbers::pi;
  auto rim = [&](int i, double r, double z) {
    const double a = 2 * pi * (i % n_around) / n_around;
    return Vec3(r * std::cos(a), r * std::sin(a), z);
  };
  for (int i = 0; i < n_around; ++i)
    for (int j = 0; j < n_along; ++j) {
      const double z0 = length * j / n_along, z1 = length * (j + 1) / n_along;
      const Vec3 p00 = rim(i, radius, z0), p10 = rim(i + 1, radius, z0);
      const Vec3 p11 = rim(i + 1, radius, z1), p01 = rim(i, radius, z1);
      b.triangle(p00, p10, p11);
      b.triangle(p00, p11, p01);
    }
  // Caps: concentric rings so cap triangles stay reasonably shaped.
  const int rings = std::max(1, n_around / 8);
  for (int k = 0; k < rings; ++k) {
    const double r0 = radius * k / rings, r1 = radius * (k + 1) / rings;
    for (int i = 0; i < n_around; ++i) {
      for (int cap = 0; cap < 2; ++cap) {
        const double z = cap ? length : 0.0;
        const Vec3 a0 = rim(i, r0, z), a1 = rim(i + 1, r0, z);
        const Vec3 b0 = rim(i, r1, z), b1 = rim(i + 1, r1, z);
        if (cap) {  // top: counter-clockwise seen from +z
          if (k > 0) b.triangle(a0, b1, a1);
          b.triangle(a0, b0, b1);
        } else {
          if (k > 0) b.triangle(a0, a1, b1);
          b.triangle(a0, b1, b0);
        }
      }
    }
  }
  return b.finish();
}

surface::TriangleMesh torus(double major_radius, double minor_radius, int n_u, int n_v) {
  require(major_radius > minor_radius && minor_radius > 0 && n_u >= 3 && n_v >= 3,
          "torus parameters");
  surface::TriangleMesh m;
  m.V.resize(Eigen::Index(n_u) * n_v, 3);
  m.F.resize(Eigen::Index(2) * n_u * n_v, 3);
  const double pi = std::numbers::pi;
  auto id = [&](int i, int j) { return Index((i % n_u) * n_v + (j % n_v)); };
  for (int i = 0; i < n_u; ++i)
    for (int j = 0; j < n_v; ++j) {
      const double u = 2 * pi * i / n_u, v = 2 * pi * j / n_v;
      const double rr = major_radius + minor_radius * std::cos(v);
      m.V.row(id(i, j)) << rr * std::cos(u), rr * std::sin(u), minor_radius * std::sin(v);
      const Eigen::Index f = 2 * Eigen::Index(id(i, j));
      m.F.row(f) << id(i, j), id(i + 1, j), id(i + 1, j + 1);
      m.F.row(f + 1) << id(i, j), id(i + 1, j + 1), id(i, j + 1);
    }
  return m;
}

surface::TriangleMesh box(const Vec3& lo, const Vec3& hi, int n) {
  require((hi.array() > lo.array()).all() && n >= 1, "box parameters");
  SoupBuilder b((hi - lo).maxCoeff());
  const Vec3 d = hi - lo;
  for (int a = 0; a < 3; ++a) {
    const int ib = (a + 1) % 3, ic = (a + 2) % 3;
    Vec3 eb = Vec3::Zero(), ec = Vec3::Zero();
    eb[ib] = d[ib];
    ec[ic] = d[ic];
    Vec3 o_hi = lo;
    o_hi[a] = hi[a];
    b.quad_grid(o_hi, eb, ec, n, n);  // +a face: eb x ec along +a
    b.quad_grid(lo, ec, eb, n, n);    // -a face
  }
  return b.finish();
}

surface::TriangleMesh wedge(double angle_deg, double leg, double depth, int n) {
  require(angle_deg > 0 && angle_deg < 180 && leg > 0 && depth > 0 && n >= 1, "wedge parameters");
  SoupBuilder b(std::max(leg, depth));
  const double h = angle_deg * std::numbers::pi / 360.0;
  const Vec3 apex(0, 0, 0), p1(leg * std::cos(h), -leg * std::sin(h), 0),
      p2(leg * std::cos(h), leg * std::sin(h), 0);
  const Vec3 z(0, 0, depth);
  b.triangle_grid(apex + z, p1 + z, p2 + z, n);  // top, counter-clockwise from +z
  b.triangle_grid(apex, p2, p1, n);              // bottom
  const std::array<Vec3, 3> poly = {apex, p1, p2};
  for (int e = 0; e < 3; ++e) {
    const Vec3& a = poly[e];
    const Vec3& c = poly[(e + 1) % 3];
    b.quad_grid(a, c - a, z, n, n);  // (c - a) x z points outward for a CCW polygon
  }
  return b.finish();
}

surface::TriangleMesh plate_with_hole(double side, double thickness, double radius, int n_around,
                                      int n_radial, int n_thick) {
  require(side > 0 && thickness > 0 && radius > 0 && 2 * radius < side && n_around >= 8 &&
              n_around % 8 == 0 && n_radial >= 1 && n_thick >= 1,
          "plate_with_hole parameters");
  using Vec2 = Eigen::Vector2d;
  SoupBuilder b(side);
  const double pi = std::numbers::pi;
  // Point k of ray i in the plane z: from the hole (k = 0) to the square (k = n_radial)
  // along the ray at angle 2πi/n_around.
  auto at = [&](int i, int k, double z) {
    const double a = 2 * pi * (i % n_around) / n_around;
    const Vec2 dir(std::cos(a), std::sin(a));
    const Vec2 hole = radius * dir;
    const Vec2 square = (side / 2) * dir / std::max(std::abs(dir.x()), std::abs(dir.y()));
    const Vec2 p = hole + (square - hole) * (double(k) / n_radial);
    return Vec3(p.x(), p.y(), z);
  };
  auto level = [&](int j) { return thickness * j / n_thick; };
  for (int i = 0; i < n_around; ++i) {
    for (int k = 0; k < n_radial; ++k) {
      // Top (+z): radial × tangential is +z.
      b.triangle(at(i, k, thickness), at(i, k + 1, thickness), at(i + 1, k + 1, thickness));
      b.triangle(at(i, k, thickness), at(i + 1, k + 1, thickness), at(i + 1, k, thickness));
      b.triangle(at(i, k, 0), at(i + 1, k + 1, 0), at(i, k + 1, 0));
      b.triangle(at(i, k, 0), at(i + 1, k, 0), at(i + 1, k + 1, 0));
    }
    for (int j = 0; j < n_thick; ++j) {
      const double z0 = level(j), z1 = level(j + 1);
      // Hole wall, outward (out of the solid) towards the axis.
      b.triangle(at(i, 0, z0), at(i, 0, z1), at(i + 1, 0, z1));
      b.triangle(at(i, 0, z0), at(i + 1, 0, z1), at(i + 1, 0, z0));
      // Sides, outward.
      b.triangle(at(i, n_radial, z0), at(i + 1, n_radial, z0), at(i + 1, n_radial, z1));
      b.triangle(at(i, n_radial, z0), at(i + 1, n_radial, z1), at(i, n_radial, z1));
    }
  }
  return b.finish();
}

surface::TriangleMesh concatenate(const surface::TriangleMesh& a, const surface::TriangleMesh& b) {
  surface::TriangleMesh m;
  m.V.resize(a.V.rows() + b.V.rows(), 3);
  m.V << a.V, b.V;
  m.F.resize(a.F.rows() + b.F.rows(), 3);
  m.F.topRows(a.F.rows()) = a.F;
  m.F.bottomRows(b.F.rows()) = b.F.array() + a.num_vertices();
  return m;
}

}  // namespace octometric::shapes
