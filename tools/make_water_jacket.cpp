// Writes a water-jacket-like solid with known dimensions as a test case: the coolant volume
// around a row of cylinder bores, as in Tchon's water jacket.
//
//   make_water_jacket --variant wide|medium|narrow --out DIR [overrides]
//   make_water_jacket --width W --out DIR [overrides]
//
// Geometry (all lengths in model units, bores along z, row along x, centred at 0):
//   - k bores at x_i = (i - (k-1)/2) d, y = 0. Around bore i the coolant channel is the
//     annulus r_in < rho_i < r_out = r_in + w, |z| < H/2 (rho_i = distance to axis i,
//     r_in = bore radius + liner wall). The bore pitch d = 2 r_in + w makes the outer
//     circles of neighbours overlap, so the channels merge; between two bores the web of
//     coolant is exactly w wide on the line of centres. r_in follows from the length:
//     the solid spans x in [-L/2, L/2], i.e. 2 k r_in + (k + 1) w = L.
//   - A passage slab of thickness w_p at the top (z in [H/2 - w_p, H/2]) along the +y
//     side, x in [x_1, x_k], y in [0, r_out + P], merged with the channels.
//   - Holes: one vertical hole through the slab between each pair of bores, and one
//     radial hole through the channel wall of each end bore on the -y side (a hole
//     through a thin shell, the core-print holes of a cast jacket). Each adds one handle:
//     genus = k + (k - 1) + 2.
//   - Every edge is rounded with radius r_f: the concave vertical edges where two outer
//     circles meet by an exact rolling-ball fillet in the footprint (exact 2D distance to
//     its boundary arcs), the others by hg_sdf round union/intersection/difference
//     (circular for the perpendicular surfaces met here). The surface is smooth (C1), so
//     a correct mesh of it has no sharp feature and no chamfer.
// The implicit function (negative inside) is sampled on a vtkImageData, contoured with
// vtkFlyingEdges3D, welded with vtkCleanPolyData, its vertices projected onto the zero
// set (Newton steps along the numerical gradient). That mesh is then remeshed on the zero
// set with an anisotropic, curvature-based metric (see Remesher): the chord error stays
// below a bound, neighbouring triangles turn by less than 20-odd degrees (so no edge of
// the smooth surface looks like a feature at feature-angle 40), and long thin triangles
// follow the fillets instead of thousands of small ones. vtkQuadricDecimation was tried
// first: it leaves needles (min angle 1e-4 degrees, 20% of triangles below 10 degrees)
// that fold when projected. The result is checked (closed, manifold, consistently
// oriented outward, one component, the expected genus, probe widths on the mesh) after a
// round trip through the STL file. Writes DIR/input.stl, DIR/truth.json (dimensions,
// probes on channel mid-surfaces), DIR/README.md. Exit codes: 0 success, 1 a check
// failed, 2 bad arguments.
#include <vtkCellArray.h>
#include <vtkCleanPolyData.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <queue>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/output_files.hpp"
#include "core/stopwatch.hpp"
#include "surface/read_stl.hpp"
#include "surface/topology.hpp"
#include "surface/triangle_mesh.hpp"
#include "surface/weld.hpp"

namespace {

using octometric::Index;
using octometric::Vec3;
namespace surface = octometric::surface;

struct BadArgs : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct CheckFailed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// ---------------------------------------------------------------------------------------
// Rounded CSG on distance-like functions (negative inside), after hg_sdf (Mercury).
// With r = 0 they are plain min / max.

double op_union(double a, double b, double r) {
  if (r <= 0) return std::min(a, b);
  const double ua = std::max(r - a, 0.0), ub = std::max(r - b, 0.0);
  return std::max(r, std::min(a, b)) - std::sqrt(ua * ua + ub * ub);
}

double op_intersection(double a, double b, double r) {
  if (r <= 0) return std::max(a, b);
  const double ua = std::max(r + a, 0.0), ub = std::max(r + b, 0.0);
  return std::min(-r, std::max(a, b)) + std::sqrt(ua * ua + ub * ub);
}

double op_difference(double a, double b, double r) {
  return op_intersection(a, -b, r);
}

/// Exact SDF of the box [lo, hi] with its edges rounded by r (r < half the smallest side).
double rounded_box(const Vec3& p, const Vec3& lo, const Vec3& hi, double r) {
  const Vec3 c = 0.5 * (lo + hi);
  const Vec3 q = (p - c).cwiseAbs() - (0.5 * (hi - lo) - Vec3::Constant(r));
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0) - r;
}

/// Exact signed distance in the xy plane to the triangle (p0, p1, p2) (Inigo Quilez).
double triangle_2d(double px, double py, const std::array<double, 6>& t) {
  const double e[3][2] = {
      {t[2] - t[0], t[3] - t[1]}, {t[4] - t[2], t[5] - t[3]}, {t[0] - t[4], t[1] - t[5]}};
  const double s = (e[0][0] * e[2][1] - e[0][1] * e[2][0]) > 0 ? 1.0 : -1.0;
  double dmin = std::numeric_limits<double>::infinity(),
         side = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const double vx = px - t[2 * i], vy = py - t[2 * i + 1];
    const double ee = e[i][0] * e[i][0] + e[i][1] * e[i][1];
    const double h = std::clamp((vx * e[i][0] + vy * e[i][1]) / ee, 0.0, 1.0);
    const double qx = vx - e[i][0] * h, qy = vy - e[i][1] * h;
    dmin = std::min(dmin, qx * qx + qy * qy);
    side = std::min(side, s * (vx * e[i][1] - vy * e[i][0]));
  }
  return side < 0 ? std::sqrt(dmin) : -std::sqrt(dmin);
}

// ---------------------------------------------------------------------------------------

struct Params {
  std::string variant;  // "" when --width is given without a variant
  double length = 100;
  int bores = 3;
  double width = 0;        // channel width w
  double passage = 0;      // slab thickness w_p (default 0.8 w)
  double height = 0;       // H (default 0.4 L)
  double wall = 0;         // liner wall s between bore and channel (default 0.2 r_in)
  double fillet = -1;      // r_f (default 0.4 min(w, w_p))
  double hole = 0;         // slab hole radius (default max(2 w, 3))
  double radial_hole = 0;  // radial hole radius (default min(slab hole radius, r_in / 2))
  double spacing = 0;      // sampling step (default min(w, w_p) / 5)
  int triangles = 80000;   // at most, after remeshing
  double chord_error = 0;  // remeshing chord error, fraction of w
  double max_edge = 0;     // remeshing longest edge
  double turn = 20;        // remeshing: degrees of surface turn per edge at most
  double aspect = 6;       // remeshing: longest / shortest target edge at a point
  double grade = 0.4;      // remeshing: metric gradation
};

struct Hole {
  std::string kind;  // "slab" (vertical) or "radial" (along -y through a channel wall)
  bool vertical;
  Vec3 center;  // a point on the axis
  Vec3 axis;
  double radius;
};

struct Probe {
  std::string name;
  Vec3 point;
  double width;
  Vec3 normal;
};

struct Jacket {
  Params p;
  double r_in = 0, r_out = 0, pitch = 0, slab_y1 = 0, margin = 0;
  std::vector<double> xs;  // bore centres
  // Cusp fillers: where two outer circles meet, the triangle (O_i, O_i+1, C) minus the
  // disk of radius r_f around C, C at r_out + r_f from both centres: an exact rolling-ball
  // fillet of the concave edge (a round-union blend is far tighter than r_f in the ~30
  // degree wedge of the narrow variant).
  std::vector<std::array<double, 6>> cusp_tri;
  std::vector<std::array<double, 2>> cusp_centre;
  struct Arc {
    double cx, cy, radius, start, sweep;  // counter-clockwise from `start`
  };
  std::vector<Arc> outline;  // boundary of the channels' footprint (outer circles + fillets)
  std::vector<Hole> holes;
  std::vector<Probe> probes;
  Vec3 box_lo, box_hi;  // bounding box of the solid

  explicit Jacket(const Params& params) : p(params) {
    const int k = p.bores;
    const double w = p.width, wp = p.passage;
    r_in = (p.length - (k + 1) * w) / (2.0 * k);
    r_out = r_in + w;
    pitch = 2 * r_in + w;
    for (int i = 0; i < k; ++i) xs.push_back((i - 0.5 * (k - 1)) * pitch);
    {
      const double pi = std::numbers::pi, rf = p.fillet;
      const double yc = std::sqrt(std::pow(r_out + rf, 2) - std::pow(0.5 * pitch, 2));
      const double al = std::atan2(yc, 0.5 * pitch);  // tangent points seen from a centre
      for (int i = 0; i < k; ++i) {
        if (i == 0)
          outline.push_back({xs[i], 0, r_out, al, 2 * pi - 2 * al});
        else if (i == k - 1)
          outline.push_back({xs[i], 0, r_out, pi + al, 2 * pi - 2 * al});
        else {
          outline.push_back({xs[i], 0, r_out, al, pi - 2 * al});
          outline.push_back({xs[i], 0, r_out, pi + al, pi - 2 * al});
        }
      }
      for (int i = 0; i + 1 < k; ++i) {
        const double xm = 0.5 * (xs[i] + xs[i + 1]);
        for (double sy : {1.0, -1.0}) {
          cusp_tri.push_back({xs[i], 0.0, xs[i + 1], 0.0, xm, sy * yc});
          cusp_centre.push_back({xm, sy * yc});
        }
        if (rf > 0) {
          outline.push_back({xm, yc, rf, -pi + al, pi - 2 * al});
          outline.push_back({xm, -yc, rf, al, pi - 2 * al});
        }
      }
    }
    margin = std::max(wp, 2.0) + p.fillet;
    const double P = 2 * p.hole + 2 * margin;  // slab extent beyond the channels in y
    slab_y1 = r_out + P;
    const double yh = r_out + 0.5 * P;  // slab holes on the slab's centre line
    for (int i = 0; i + 1 < k; ++i)
      holes.push_back(
          {"slab", true, Vec3(0.5 * (xs[i] + xs[i + 1]), yh, 0), Vec3(0, 0, 1), p.hole});
    holes.push_back({"radial", false, Vec3(xs.front(), 0, 0), Vec3(0, -1, 0), p.radial_hole});
    holes.push_back({"radial", false, Vec3(xs.back(), 0, 0), Vec3(0, -1, 0), p.radial_hole});

    const double rm = r_in + 0.5 * w;
    for (int i = 0; i < k; ++i) {
      // Away from the merge zones, the holes and the slab: outward along x for the end
      // bores, -y for the inner ones.
      const double theta = i == 0 ? std::numbers::pi : (i == k - 1 ? 0.0 : -0.5 * std::numbers::pi);
      const Vec3 n(std::cos(theta), std::sin(theta), 0);
      probes.push_back(
          {"annulus-" + std::to_string(i + 1) + "-mid", Vec3(xs[i], 0, 0) + rm * n, w, n});
    }
    for (int i = 0; i + 1 < k; ++i)
      probes.push_back({"web-" + std::to_string(i + 1) + "-" + std::to_string(i + 2) + "-mid",
                        Vec3(0.5 * (xs[i] + xs[i + 1]), 0, 0), w, Vec3(1, 0, 0)});
    // Passage: on the slab's mid-plane, halfway between two slab holes' x (over a bore
    // centre), on the holes' centre line.
    probes.push_back(
        {"passage-mid", Vec3(xs[k / 2], yh, 0.5 * p.height - 0.5 * wp), wp, Vec3(0, 0, 1)});

    box_lo = Vec3(-0.5 * p.length, -r_out, -0.5 * p.height);
    box_hi = Vec3(0.5 * p.length, slab_y1, 0.5 * p.height);
  }

  double radius_xy(const Vec3& q, double cx, double cy) const {
    const double dx = q.x() - cx, dy = q.y() - cy;
    return std::sqrt(dx * dx + dy * dy);
  }

  /// Exact signed distance in the xy plane to the channels' footprint: the union of the
  /// outer disks and, where two meet, the filler that rounds the cusp with radius r_f.
  double footprint(double x, double y) const {
    double d = std::numeric_limits<double>::infinity();
    for (const Arc& a : outline) {
      const double dx = x - a.cx, dy = y - a.cy;
      const double rho = std::sqrt(dx * dx + dy * dy);
      if (std::abs(rho - a.radius) >= d) continue;  // the whole circle is no nearer
      const double phi = std::atan2(dy, dx);
      const double rel = std::fmod(phi - a.start + 4 * std::numbers::pi, 2 * std::numbers::pi);
      if (rel <= a.sweep) {
        d = std::min(d, std::abs(rho - a.radius));
      } else {
        for (double t : {a.start, a.start + a.sweep}) {
          const double ex = a.cx + a.radius * std::cos(t) - x,
                       ey = a.cy + a.radius * std::sin(t) - y;
          d = std::min(d, std::sqrt(ex * ex + ey * ey));
        }
      }
    }
    bool inside = false;
    for (double xc : xs) inside = inside || (x - xc) * (x - xc) + y * y < r_out * r_out;
    for (size_t c = 0; c < cusp_tri.size() && !inside && p.fillet > 0; ++c)
      inside = std::pow(x - cusp_centre[c][0], 2) + std::pow(y - cusp_centre[c][1], 2) >
                   p.fillet * p.fillet &&
               triangle_2d(x, y, cusp_tri[c]) < 0;
    return inside ? -d : d;
  }

  /// Distance-like implicit function, negative inside the coolant.
  double sdf(const Vec3& q) const {
    const double r = p.fillet, H = p.height;
    const double col = footprint(q.x(), q.y());
    const Vec3 slab_lo(xs.front(), 0, 0.5 * H - p.passage), slab_hi(xs.back(), slab_y1, 1.5 * H);
    double f = op_union(col, rounded_box(q, slab_lo, slab_hi, r), r);
    f = op_intersection(f, q.z() - 0.5 * H, r);
    f = op_intersection(f, -0.5 * H - q.z(), r);
    double bore = radius_xy(q, xs[0], 0) - r_in;  // disjoint (gap w): a plain min is exact
    for (size_t i = 1; i < xs.size(); ++i) bore = std::min(bore, radius_xy(q, xs[i], 0) - r_in);
    f = op_difference(f, bore, r);
    for (const Hole& h : holes) {
      double d;
      if (h.vertical) {
        d = radius_xy(q, h.center.x(), h.center.y()) - h.radius;
      } else {
        const double dx = q.x() - h.center.x(), dz = q.z() - h.center.z();
        d = std::max(std::sqrt(dx * dx + dz * dz) - h.radius, q.y());  // half: y <= 0
      }
      f = op_difference(f, d, r);
    }
    return f;
  }

  Vec3 gradient(const Vec3& q) const {
    const double e = 1e-6 * p.length;
    Vec3 g;
    for (int a = 0; a < 3; ++a) {
      Vec3 qp = q, qm = q;
      qp[a] += e;
      qm[a] -= e;
      g[a] = (sdf(qp) - sdf(qm)) / (2 * e);
    }
    return g;
  }

  /// Newton steps onto the zero set along the gradient.
  Vec3 project(Vec3 q) const {
    for (int it = 0; it < 10; ++it) {
      const double f = sdf(q);
      if (std::abs(f) < 1e-12 * p.length) break;
      const Vec3 g = gradient(q);
      const double g2 = g.squaredNorm();
      if (g2 < 1e-12) break;
      q -= (f / g2) * g;
    }
    return q;
  }

  int expected_genus() const { return p.bores + (p.bores - 1) + 2; }
};

// ---------------------------------------------------------------------------------------

double parse_number(const std::string& opt, const std::string& s) {
  size_t pos = 0;
  double v = 0;
  try {
    v = std::stod(s, &pos);
  } catch (const std::exception&) {
    pos = 0;
  }
  if (pos != s.size() || s.empty() || !std::isfinite(v))
    throw BadArgs(opt + " expects a number, got '" + s + "'");
  return v;
}

int parse_int(const std::string& opt, const std::string& s) {
  const double v = parse_number(opt, s);
  if (v != std::floor(v) || std::abs(v) > 1e9)
    throw BadArgs(opt + " expects an integer, got '" + s + "'");
  return static_cast<int>(v);
}

const char* kUsage =
    "usage: make_water_jacket (--variant wide|medium|narrow | --width W) --out DIR\n"
    "         [--length L] [--bores K] [--passage WP] [--height H] [--wall S] [--fillet RF]\n"
    "         [--hole-radius RH] [--radial-hole-radius RR] [--spacing DX] [--chord-error E]\n"
    "         [--max-edge LMAX] [--turn DEG] [--aspect A] [--grade G] [--triangles N]\n"
    "  wide: W = 5, medium: W = 2.5, narrow: W = 1. Defaults: L = 100, K = 3, WP = 0.8 W,\n"
    "  H = 0.4 L, S = 0.2 r_in, RF = 0.4 min(W, WP), RH = max(2 W, 3) (vertical slab holes),\n"
    "  RR = min(RH, r_in / 2) (radial holes), DX = min(W, WP) / 5 (sampling step).\n"
    "  Remeshing: chord error E = 0.01 W (raised until the mesh has at most N = 80000\n"
    "  triangles), edges at most LMAX = L / 30, the surface turning at most DEG = 20 degrees\n"
    "  per edge, A = 6 (longest / shortest edge at a point), G = 0.4 (size gradation).\n"
    "  r_in = (L - (K + 1) W) / 2K is the channel's inner radius.\n"
    "  Writes DIR/input.stl, DIR/truth.json, DIR/README.md.\n";

Params parse_args(const std::vector<std::string>& a, std::filesystem::path& out) {
  Params p;
  std::map<std::string, std::string> v;
  for (size_t i = 0; i < a.size(); ++i) {
    static const std::vector<std::string> known = {"--variant",
                                                   "--out",
                                                   "--length",
                                                   "--bores",
                                                   "--width",
                                                   "--passage",
                                                   "--height",
                                                   "--wall",
                                                   "--fillet",
                                                   "--hole-radius",
                                                   "--spacing",
                                                   "--triangles",
                                                   "--radial-hole-radius",
                                                   "--chord-error",
                                                   "--max-edge",
                                                   "--turn",
                                                   "--aspect",
                                                   "--grade"};
    if (std::find(known.begin(), known.end(), a[i]) == known.end())
      throw BadArgs("unknown argument '" + a[i] + "' (see --help)");
    if (i + 1 >= a.size()) throw BadArgs(a[i] + " needs a value");
    if (v.count(a[i])) throw BadArgs(a[i] + " given twice");
    v[a[i]] = a[i + 1];
    ++i;
  }
  if (!v.count("--out")) throw BadArgs("--out DIR is required");
  out = v["--out"];
  if (v.count("--variant")) {
    p.variant = v["--variant"];
    if (p.variant == "wide")
      p.width = 5;
    else if (p.variant == "medium")
      p.width = 2.5;
    else if (p.variant == "narrow")
      p.width = 1;
    else
      throw BadArgs("--variant must be wide, medium or narrow, got '" + p.variant + "'");
  }
  if (v.count("--length")) p.length = parse_number("--length", v["--length"]);
  if (v.count("--width")) p.width = parse_number("--width", v["--width"]);
  if (p.width == 0 && !v.count("--width")) throw BadArgs("give --variant or --width");
  if (v.count("--bores")) p.bores = parse_int("--bores", v["--bores"]);
  if (!(p.length > 0)) throw BadArgs("--length must be positive");
  if (!(p.width > 0)) throw BadArgs("--width must be positive");
  if (p.bores < 3 || p.bores > 12) throw BadArgs("--bores must be between 3 and 12");
  p.passage = v.count("--passage") ? parse_number("--passage", v["--passage"]) : 0.8 * p.width;
  p.height = v.count("--height") ? parse_number("--height", v["--height"]) : 0.4 * p.length;
  const double thin = std::min(p.width, p.passage);
  p.fillet = v.count("--fillet") ? parse_number("--fillet", v["--fillet"]) : 0.4 * thin;
  p.hole = v.count("--hole-radius") ? parse_number("--hole-radius", v["--hole-radius"])
                                    : std::max(2 * p.width, 3.0);
  p.spacing = v.count("--spacing") ? parse_number("--spacing", v["--spacing"]) : thin / 5;
  if (v.count("--triangles")) p.triangles = parse_int("--triangles", v["--triangles"]);
  p.chord_error =
      v.count("--chord-error") ? parse_number("--chord-error", v["--chord-error"]) : 0.01;
  if (v.count("--turn")) p.turn = parse_number("--turn", v["--turn"]);
  if (v.count("--aspect")) p.aspect = parse_number("--aspect", v["--aspect"]);
  if (v.count("--grade")) p.grade = parse_number("--grade", v["--grade"]);
  p.max_edge = v.count("--max-edge") ? parse_number("--max-edge", v["--max-edge"]) : p.length / 30;
  const double r_in = (p.length - (p.bores + 1) * p.width) / (2.0 * p.bores);
  p.wall = v.count("--wall") ? parse_number("--wall", v["--wall"]) : 0.2 * r_in;

  if (!(p.passage > 0)) throw BadArgs("--passage must be positive");
  if (!(r_in > 2 * p.width))
    throw BadArgs("channels too wide for the length: inner radius (L - (K+1) W) / 2K = " +
                  std::to_string(r_in) + " must exceed 2 W");
  if (!(p.wall > 0 && p.wall < r_in)) throw BadArgs("--wall must be in (0, inner radius)");
  if (!(p.fillet > 0 && p.fillet < 0.5 * thin))
    throw BadArgs("--fillet must be in (0, min(W, WP) / 2)");
  if (!(p.turn >= 5 && p.turn <= 35)) throw BadArgs("--turn must be in [5, 35] degrees");
  if (!(p.aspect >= 1 && p.aspect <= 20)) throw BadArgs("--aspect must be in [1, 20]");
  if (!(p.grade > 0 && p.grade <= 2)) throw BadArgs("--grade must be in (0, 2]");
  if (!(p.chord_error > 0 && p.chord_error <= 0.2))
    throw BadArgs("--chord-error must be in (0, 0.2] (a fraction of W)");
  if (!(p.max_edge > 0)) throw BadArgs("--max-edge must be positive");
  p.radial_hole = v.count("--radial-hole-radius")
                      ? parse_number("--radial-hole-radius", v["--radial-hole-radius"])
                      : std::min(p.hole, 0.5 * r_in);
  if (!(p.hole > 0 && p.hole < 0.5 * (2 * r_in + p.width) - p.fillet - p.passage))
    throw BadArgs("--hole-radius must be positive and below d/2 - RF - WP");
  if (!(p.radial_hole > 0 && p.radial_hole + 2 * p.fillet < 0.8 * r_in))
    throw BadArgs("--radial-hole-radius must be positive and below 0.8 r_in - 2 RF = " +
                  std::to_string(0.8 * r_in - 2 * p.fillet));
  if (!(p.height > 2 * (p.radial_hole + p.fillet) + 2 * p.passage + 2 * p.width))
    throw BadArgs("--height too small for the radial holes and the passage");
  if (!(p.spacing > 0 && p.spacing <= thin / 3))
    throw BadArgs("--spacing must be in (0, min(W, WP) / 3] (at least 3 samples across)");
  if (p.triangles < 1000 || p.triangles > 10000000)
    throw BadArgs("--triangles must be between 1000 and 10000000");
  return p;
}

// ---------------------------------------------------------------------------------------

surface::TriangleMesh to_mesh(vtkPolyData* poly) {
  surface::TriangleMesh m;
  const vtkIdType nv = poly->GetNumberOfPoints();
  m.V.resize(nv, 3);
  for (vtkIdType i = 0; i < nv; ++i) {
    double x[3];
    poly->GetPoint(i, x);
    m.V.row(i) << x[0], x[1], x[2];
  }
  vtkCellArray* polys = poly->GetPolys();
  m.F.resize(polys->GetNumberOfCells(), 3);
  vtkIdType npts = 0;
  const vtkIdType* pts = nullptr;
  Index f = 0;
  for (polys->InitTraversal(); polys->GetNextCell(npts, pts);) {
    if (npts != 3) throw CheckFailed("non-triangle cell in the contour");
    m.F.row(f++) << static_cast<Index>(pts[0]), static_cast<Index>(pts[1]),
        static_cast<Index>(pts[2]);
  }
  m.F.conservativeResize(f, 3);
  return m;
}

void project_all(const Jacket& j, surface::TriangleMesh& m) {
  const Index n = m.num_vertices();
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) m.V.row(i) = j.project(m.vertex(i)).transpose();
}

double max_abs_sdf_vertices(const Jacket& j, const surface::TriangleMesh& m) {
  double e = 0;
  const Index n = m.num_vertices();
#pragma omp parallel for reduction(max : e)
  for (Index i = 0; i < n; ++i) e = std::max(e, std::abs(j.sdf(m.vertex(i))));
  return e;
}

/// Max |sdf| at triangle centroids and edge midpoints: the chordal error between vertices.
double max_abs_sdf_between(const Jacket& j, const surface::TriangleMesh& m) {
  double e = 0;
  const Index n = m.num_triangles();
#pragma omp parallel for reduction(max : e)
  for (Index f = 0; f < n; ++f) {
    const Vec3 a = m.corner(f, 0), b = m.corner(f, 1), c = m.corner(f, 2);
    for (const Vec3& q :
         {Vec3((a + b + c) / 3), Vec3(0.5 * (a + b)), Vec3(0.5 * (b + c)), Vec3(0.5 * (c + a))})
      e = std::max(e, std::abs(j.sdf(q)));
  }
  return e;
}

/// Triangles whose normal points against the gradient of the sdf at their centroid.
Index count_flipped(const Jacket& j, const surface::TriangleMesh& m) {
  Index bad = 0;
  const Index n = m.num_triangles();
#pragma omp parallel for reduction(+ : bad)
  for (Index f = 0; f < n; ++f) {
    const Vec3 a = m.corner(f, 0), b = m.corner(f, 1), c = m.corner(f, 2);
    const Vec3 nrm = (b - a).cross(c - a);
    if (nrm.dot(j.gradient((a + b + c) / 3)) <= 0) ++bad;
  }
  return bad;
}

double signed_volume(const surface::TriangleMesh& m) {
  double v = 0;
  for (Index f = 0; f < m.num_triangles(); ++f)
    v += m.corner(f, 0).dot(m.corner(f, 1).cross(m.corner(f, 2)));
  return v / 6;
}

struct Quality {
  double min_angle_deg = 180;
  double frac_below_10 = 0;
  double frac_below_20 = 0;
};

Quality triangle_quality(const surface::TriangleMesh& m) {
  Quality q;
  Index below10 = 0, below20 = 0;
  for (Index f = 0; f < m.num_triangles(); ++f) {
    double amin = 180;
    for (int c = 0; c < 3; ++c) {
      const Vec3 u = m.corner(f, (c + 1) % 3) - m.corner(f, c);
      const Vec3 v = m.corner(f, (c + 2) % 3) - m.corner(f, c);
      amin = std::min(amin, std::atan2(u.cross(v).norm(), u.dot(v)) * 180 / std::numbers::pi);
    }
    q.min_angle_deg = std::min(q.min_angle_deg, amin);
    below10 += amin < 10;
    below20 += amin < 20;
  }
  q.frac_below_10 = double(below10) / std::max<Index>(1, m.num_triangles());
  q.frac_below_20 = double(below20) / std::max<Index>(1, m.num_triangles());
  return q;
}

/// Largest angle between the normals of two triangles sharing an edge (degrees), and the
/// number of edges where it exceeds `limit`.
std::pair<double, Index> max_dihedral(const surface::TriangleMesh& m, double limit) {
  const surface::MeshEdges e = surface::mesh_edges(m);
  auto normal = [&](Index f) {
    return Vec3((m.corner(f, 1) - m.corner(f, 0)).cross(m.corner(f, 2) - m.corner(f, 0)))
        .normalized();
  };
  double worst = 0;
  Index over = 0;
  for (Index k = 0; k < e.num_edges(); ++k) {
    if (e.valence(k) != 2) continue;
    const Index f0 = e.halfedges[e.offsets[k]] / 3, f1 = e.halfedges[e.offsets[k] + 1] / 3;
    const Vec3 n0 = normal(f0), n1 = normal(f1);
    const double a = std::atan2(n0.cross(n1).norm(), n0.dot(n1)) * 180 / std::numbers::pi;
    worst = std::max(worst, a);
    over += a > limit;
  }
  return {worst, over};
}

struct TopoSummary {
  Index V = 0, E = 0, F = 0;
  long chi = 0;
  int genus = -1;
};

/// Requires one closed, manifold, consistently and outward oriented component.
TopoSummary check_topology(const surface::TriangleMesh& m, const std::string& what) {
  const surface::TopologyReport t = surface::analyze_topology(m);
  const surface::MeshEdges e = surface::mesh_edges(m);
  TopoSummary s;
  s.V = m.num_vertices();
  s.E = e.num_edges();
  s.F = m.num_triangles();
  s.chi = long(s.V) - long(s.E) + long(s.F);
  std::ostringstream problems;
  if (t.components != 1) problems << " components=" << t.components;
  if (t.open_edges) problems << " open_edges=" << t.open_edges;
  if (t.nonmanifold_edges) problems << " nonmanifold_edges=" << t.nonmanifold_edges;
  if (t.nonmanifold_vertices) problems << " nonmanifold_vertices=" << t.nonmanifold_vertices;
  if (t.inconsistent_edges) problems << " inconsistent_edges=" << t.inconsistent_edges;
  if (t.unreferenced_vertices) problems << " unreferenced_vertices=" << t.unreferenced_vertices;
  if (!t.component.empty() && !(t.component[0].signed_volume > 0))
    problems << " signed_volume=" << t.component[0].signed_volume;
  // Every edge used by exactly two triangles, in opposite directions.
  for (Index k = 0; k < e.num_edges(); ++k)
    if (e.valence(k) != 2) {
      problems << " edge_valence!=2";
      break;
    }
  if (!problems.str().empty()) throw CheckFailed(what + ":" + problems.str());
  s.genus = t.component[0].genus;
  if (2 - 2 * long(s.genus) != s.chi) throw CheckFailed(what + ": genus disagrees with V - E + F");
  return s;
}

std::string fmt(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

nlohmann::ordered_json vec(const Vec3& v) {
  auto r = [](double x) { return std::abs(x) < 1e-12 ? 0.0 : x; };
  return nlohmann::ordered_json::array({r(v.x()), r(v.y()), r(v.z())});
}

// ---------------------------------------------------------------------------------------
// Anisotropic remeshing onto the implicit surface (Botsch & Kobbelt 2004 with edge lengths
// measured in a metric: split long edges, collapse short ones, metric-Delaunay flips,
// tangential relaxation; every new or moved vertex projected onto the zero set).
// The metric at a vertex asks, along each principal direction with curvature kappa, for
// an edge length l = min(sqrt(8 eps / kappa) (chord error eps), turn / kappa (the angle
// between neighbouring triangles stays below the feature angle)), clamped to
// [l_min, l_max], the long one at most `aspect` times the short one; it is graded along
// the mesh (sizes grow at most by a factor 1 + grade per unit of metric length). Also
// split: edges whose midpoint is off the surface by more than 3/4 eps and the longest
// edge of faces whose centroid is off by more than eps. Closed manifold meshes only;
// collapses obey the link condition, so the topology is kept.

class Remesher {
 public:
  struct Settings {
    double eps;     ///< chord error
    double l_min;   ///< shortest target edge
    double l_max;   ///< longest target edge
    double turn;    ///< radians of surface turn per edge
    double aspect;  ///< longest / shortest target edge at a point
    double grade;   ///< metric gradation
  };

  Remesher(const Jacket& j, const surface::TriangleMesh& m, const Settings& s) : j_(j), s_(s) {
    for (Index i = 0; i < m.num_vertices(); ++i) P_.push_back(m.vertex(i));
    for (Index f = 0; f < m.num_triangles(); ++f) T_.push_back({m.F(f, 0), m.F(f, 1), m.F(f, 2)});
    VF_.assign(P_.size(), {});
    for (int f = 0; f < int(T_.size()); ++f)
      for (int v : T_[f]) VF_[v].push_back(f);
    dead_.assign(T_.size(), 0);
    N_.resize(P_.size());
    for (size_t v = 0; v < P_.size(); ++v) N_[v] = normal_at(P_[v]);
    hessian_step_ = 0.1 * (j.p.fillet > 0 ? j.p.fillet : std::min(j.p.width, j.p.passage));
  }

  void run(int passes) {
    for (int it = 0; it < passes; ++it) {
      update_metrics();
      split_pass();
      collapse_pass();
      flip_pass();
      smooth_pass();
    }
    for (int it = 0; it < 3; ++it) {
      update_metrics();
      flip_pass();
      smooth_pass();
    }
  }

  surface::TriangleMesh mesh() const {
    std::vector<Index> map(P_.size(), -1);
    surface::TriangleMesh m;
    Index nv = 0, nf = 0;
    for (size_t f = 0; f < T_.size(); ++f)
      if (!dead_[f]) {
        ++nf;
        for (int v : T_[f])
          if (map[v] < 0) map[v] = nv++;
      }
    m.V.resize(nv, 3);
    m.F.resize(nf, 3);
    for (size_t v = 0; v < P_.size(); ++v)
      if (map[v] >= 0) m.V.row(map[v]) = P_[v].transpose();
    nf = 0;
    for (size_t f = 0; f < T_.size(); ++f)
      if (!dead_[f]) m.F.row(nf++) << map[T_[f][0]], map[T_[f][1]], map[T_[f][2]];
    return m;
  }

 private:
  using Tri = std::array<int, 3>;
  using Mat3 = octometric::Mat3;

  Vec3 normal_at(const Vec3& q) const {
    const Vec3 g = j_.gradient(q);
    const double n = g.norm();
    return n > 0 ? Vec3(g / n) : Vec3::Zero();
  }

  double length_for(double kappa) const {
    const double k = std::abs(kappa);
    if (k < 1e-12) return s_.l_max;
    return std::clamp(std::min(std::sqrt(8 * s_.eps / k), s_.turn / k), s_.l_min, s_.l_max);
  }

  /// Metric tensor at a surface point from the principal curvatures of the level set.
  Mat3 raw_metric(const Vec3& q) const {
    const Vec3 g = j_.gradient(q);
    const double gn = g.norm();
    if (gn < 1e-9) return Mat3::Identity() / (s_.l_min * s_.l_min);
    const Vec3 n = g / gn;
    Mat3 H;
    for (int a = 0; a < 3; ++a) {
      Vec3 qp = q, qm = q;
      qp[a] += hessian_step_;
      qm[a] -= hessian_step_;
      H.col(a) = (j_.gradient(qp) - j_.gradient(qm)) / (2 * hessian_step_);
    }
    const Mat3 Pn = Mat3::Identity() - n * n.transpose();
    const Mat3 S = Pn * (0.5 * (H + H.transpose())) * Pn / gn;
    const Eigen::SelfAdjointEigenSolver<Mat3> es(S);
    // The eigenvector closest to the normal is the normal one; the others are tangent.
    int in = 0;
    for (int i = 1; i < 3; ++i)
      if (std::abs(es.eigenvectors().col(i).dot(n)) > std::abs(es.eigenvectors().col(in).dot(n)))
        in = i;
    const int i1 = (in + 1) % 3, i2 = (in + 2) % 3;
    double l1 = length_for(es.eigenvalues()(i1)), l2 = length_for(es.eigenvalues()(i2));
    const double ls = std::min(l1, l2);
    l1 = std::min(l1, s_.aspect * ls);
    l2 = std::min(l2, s_.aspect * ls);
    Vec3 e1 = Pn * es.eigenvectors().col(i1);
    e1.normalize();
    const Vec3 e2 = n.cross(e1);
    return e1 * e1.transpose() / (l1 * l1) + e2 * e2.transpose() / (l2 * l2) +
           n * n.transpose() / (ls * ls);
  }

  /// The metric asking for the smaller size in every direction (simultaneous reduction).
  static Mat3 intersect(const Mat3& A, const Mat3& B) {
    const Eigen::GeneralizedSelfAdjointEigenSolver<Mat3> ges(B, A);  // B x = lambda A x
    const Mat3 Pm = ges.eigenvectors();                              // P^T A P = I
    const Vec3 lam = ges.eigenvalues().cwiseMax(1.0);
    const Mat3 Pi = Pm.inverse();
    return Pi.transpose() * lam.asDiagonal() * Pi;
  }

  bool alive_vertex(int v) const { return !VF_[v].empty(); }

  static Vec3 eigenvalues(const Mat3& M) {
    return Eigen::SelfAdjointEigenSolver<Mat3>(M, Eigen::EigenvaluesOnly).eigenvalues();
  }

  void update_metrics() {
    const int n = int(P_.size());
    M_.assign(n, Mat3::Identity());
    std::vector<double> lo(n, 1), hi(n, 1);  // extreme eigenvalues of M_v
#pragma omp parallel for schedule(dynamic, 256)
    for (int v = 0; v < n; ++v)
      if (alive_vertex(v)) {
        M_[v] = raw_metric(P_[v]);
        const Vec3 ev = eigenvalues(M_[v]);
        lo[v] = ev.minCoeff();
        hi[v] = ev.maxCoeff();
      }
    // Gradation: M_v must ask at least for M_u grown by (1 + grade * |uv|_{M_u}).
    const auto e = edges();
    for (int sweep = 0; sweep < 4; ++sweep) {
      bool changed = false;
      for (int dir = 0; dir < 2; ++dir)
        for (const auto& [a0, b0] : e) {
          const int u = dir ? b0 : a0, v = dir ? a0 : b0;
          const Vec3 d = P_[v] - P_[u];
          const double lu = std::sqrt(d.dot(M_[u] * d));
          const double shrink = 1 / std::pow(1 + s_.grade * lu, 2);
          if (hi[u] * shrink <= lo[v]) continue;  // the grown metric asks for nothing more
          const Mat3 next = intersect(M_[v], M_[u] * shrink);
          if ((next - M_[v]).norm() > 1e-3 * M_[v].norm()) {
            M_[v] = next;
            const Vec3 ev = eigenvalues(next);
            lo[v] = ev.minCoeff();
            hi[v] = ev.maxCoeff();
            changed = true;
          }
        }
      if (!changed) break;
    }
  }

  void neighbours(int v, std::vector<int>& out) const {
    out.clear();
    for (int f : VF_[v])
      for (int u : T_[f])
        if (u != v) out.push_back(u);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }

  /// The two faces of edge (a, b): f1 traverses a -> b, f2 traverses b -> a. False unless
  /// the edge exists and is manifold.
  bool edge_faces(int a, int b, int& f1, int& f2) const {
    f1 = f2 = -1;
    int count = 0;
    for (int f : VF_[a]) {
      const Tri& t = T_[f];
      for (int c = 0; c < 3; ++c) {
        if (t[c] == a && t[(c + 1) % 3] == b) f1 = f, ++count;
        if (t[c] == b && t[(c + 1) % 3] == a) f2 = f, ++count;
      }
    }
    return count == 2 && f1 >= 0 && f2 >= 0;
  }

  static int third(const Tri& t, int a, int b) {
    for (int v : t)
      if (v != a && v != b) return v;
    return -1;
  }

  void remove_face(int f) {
    for (int v : T_[f]) {
      auto& l = VF_[v];
      l.erase(std::find(l.begin(), l.end(), f));
    }
  }
  void set_face(int f, const Tri& t) {
    T_[f] = t;
    for (int v : t) VF_[v].push_back(f);
  }
  void new_face(const Tri& t) {
    T_.push_back(t);
    dead_.push_back(0);
    for (int v : t) VF_[v].push_back(int(T_.size()) - 1);
  }

  /// Not degenerate, not folded against the surface normal at any corner.
  static bool face_ok(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& na, const Vec3& nb,
                      const Vec3& nc) {
    const Vec3 n = (b - a).cross(c - a);
    const double nn = n.norm();
    const double scale =
        std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    if (!(nn > 1e-4 * scale)) return false;
    return n.dot(na) > 0.3 * nn && n.dot(nb) > 0.3 * nn && n.dot(nc) > 0.3 * nn;
  }
  bool face_ok(int a, int b, int c) const {
    return face_ok(P_[a], P_[b], P_[c], N_[a], N_[b], N_[c]);
  }

  /// Smallest angle of a triangle measured in metric M.
  static double min_angle(const Vec3& a, const Vec3& b, const Vec3& c, const Mat3& M) {
    const Vec3 p[3] = {a, b, c};
    double m = std::numbers::pi;
    for (int i = 0; i < 3; ++i) {
      const Vec3 u = p[(i + 1) % 3] - p[i], v = p[(i + 2) % 3] - p[i];
      const double uu = u.dot(M * u), vv = v.dot(M * v), uv = u.dot(M * v);
      m = std::min(m, std::atan2(std::sqrt(std::max(0.0, uu * vv - uv * uv)), uv));
    }
    return m;
  }
  double min_angle(const Vec3& a, const Vec3& b, const Vec3& c, int ia, int ib, int ic) const {
    return min_angle(a, b, c, (M_[ia] + M_[ib] + M_[ic]) / 3);
  }

  std::vector<std::pair<int, int>> edges() const {
    std::vector<std::pair<int, int>> e;
    for (size_t f = 0; f < T_.size(); ++f)
      if (!dead_[f])
        for (int c = 0; c < 3; ++c) {
          const int a = T_[f][c], b = T_[f][(c + 1) % 3];
          if (a < b) e.push_back({a, b});
        }
    return e;
  }

  double metric_length(const Vec3& pa, const Vec3& pb, const Mat3& Ma, const Mat3& Mb) const {
    const Vec3 d = pb - pa;
    return std::sqrt(d.dot(0.5 * (Ma + Mb) * d));
  }
  double metric_length(int a, int b) const {
    return metric_length(P_[a], P_[b], M_[a], M_[b]);
  }

  double chord(const Vec3& a, const Vec3& b) const {
    return std::abs(j_.sdf(0.5 * (a + b)));
  }
  double chord(int a, int b) const {
    return chord(P_[a], P_[b]);
  }
  double centroid_error(const Vec3& a, const Vec3& b, const Vec3& c) const {
    return std::abs(j_.sdf((a + b + c) / 3));
  }

  void split_pass() {
    std::vector<std::pair<int, int>> todo;
    for (size_t f = 0; f < T_.size(); ++f) {
      if (dead_[f]) continue;
      const Tri& t = T_[f];
      if (centroid_error(P_[t[0]], P_[t[1]], P_[t[2]]) <= s_.eps) continue;
      int best = 0;
      for (int c = 1; c < 3; ++c)
        if ((P_[t[c]] - P_[t[(c + 1) % 3]]).squaredNorm() >
            (P_[t[best]] - P_[t[(best + 1) % 3]]).squaredNorm())
          best = c;
      todo.push_back(std::minmax(t[best], t[(best + 1) % 3]));
    }
    for (const auto& [a, b] : edges())
      if (metric_length(a, b) > 4.0 / 3.0 ||
          ((P_[a] - P_[b]).norm() > 2 * s_.l_min && chord(a, b) > 0.75 * s_.eps))
        todo.push_back({a, b});
    for (const auto& [a, b] : todo) {
      int f1, f2;
      if (!edge_faces(a, b, f1, f2)) continue;
      const int c = third(T_[f1], a, b), d = third(T_[f2], a, b);
      const Vec3 m = j_.project(0.5 * (P_[a] + P_[b]));
      const Vec3 nm = normal_at(m);
      const Vec3 &A = P_[a], &B = P_[b], &C = P_[c], &D = P_[d];
      const Vec3 &nA = N_[a], &nB = N_[b], &nC = N_[c], &nD = N_[d];
      if (!face_ok(A, m, C, nA, nm, nC) || !face_ok(m, B, C, nm, nB, nC) ||
          !face_ok(B, m, D, nB, nm, nD) || !face_ok(m, A, D, nm, nA, nD))
        continue;
      P_.push_back(m);
      N_.push_back(nm);
      M_.push_back(0.5 * (M_[a] + M_[b]));
      VF_.push_back({});
      const int vm = int(P_.size()) - 1;
      remove_face(f1);
      remove_face(f2);
      set_face(f1, {a, vm, c});
      new_face({vm, b, c});
      set_face(f2, {b, vm, d});
      new_face({vm, a, d});
    }
  }

  void collapse_pass() {
    const double floor = 15.0 * std::numbers::pi / 180;
    std::vector<int> na, nb, common;
    for (const auto& [a, b] : edges()) {
      if (!alive_vertex(a) || !alive_vertex(b)) continue;
      if (metric_length(a, b) >= 0.8) continue;
      int f1, f2;
      if (!edge_faces(a, b, f1, f2)) continue;
      neighbours(a, na);
      neighbours(b, nb);
      common.clear();
      std::set_intersection(na.begin(), na.end(), nb.begin(), nb.end(), std::back_inserter(common));
      if (common.size() != 2) continue;  // link condition
      const Vec3 m = j_.project(0.5 * (P_[a] + P_[b]));
      const Vec3 nm = normal_at(m);
      const Mat3 Mm = 0.5 * (M_[a] + M_[b]);
      bool ok = true;
      for (const std::vector<int>* ring : {&na, &nb})
        for (int u : *ring)
          if (ok && u != a && u != b &&
              (metric_length(m, P_[u], Mm, M_[u]) > 4.0 / 3.0 ||
               chord(m, P_[u]) > std::max(0.75 * s_.eps, std::max(chord(a, u), chord(b, u)))))
            ok = false;
      if (!ok) continue;
      for (int v : {a, b}) {
        for (int f : VF_[v]) {
          if (f == f1 || f == f2) continue;
          Vec3 q[3], qn[3];
          Mat3 Mf = Mat3::Zero();
          for (int c = 0; c < 3; ++c) {
            q[c] = P_[T_[f][c]], qn[c] = N_[T_[f][c]];
            Mf += M_[T_[f][c]] / 3;
          }
          const double old_min = min_angle(q[0], q[1], q[2], Mf);
          const double old_err = centroid_error(q[0], q[1], q[2]);
          for (int c = 0; c < 3; ++c)
            if (T_[f][c] == a || T_[f][c] == b) q[c] = m, qn[c] = nm;
          if (!face_ok(q[0], q[1], q[2], qn[0], qn[1], qn[2]) ||
              centroid_error(q[0], q[1], q[2]) > std::max(s_.eps, old_err) ||
              min_angle(q[0], q[1], q[2], Mf) < std::min(old_min, floor)) {
            ok = false;
            break;
          }
        }
        if (!ok) break;
      }
      if (!ok) continue;
      remove_face(f1);
      remove_face(f2);
      dead_[f1] = dead_[f2] = 1;
      const std::vector<int> moved = VF_[a];
      for (int f : moved) {
        Tri t = T_[f];
        remove_face(f);
        for (int& v : t)
          if (v == a) v = b;
        set_face(f, t);
      }
      P_[b] = m;
      N_[b] = nm;
      M_[b] = Mm;
    }
  }

  void flip_pass() {
    std::vector<int> nc;
    for (const auto& [a, b] : edges()) {
      int f1, f2;
      if (!edge_faces(a, b, f1, f2)) continue;
      const int c = third(T_[f1], a, b), d = third(T_[f2], a, b);
      if (c == d || VF_[a].size() <= 3 || VF_[b].size() <= 3) continue;
      const Mat3 Mq = (M_[a] + M_[b] + M_[c] + M_[d]) / 4;
      auto angle = [&](int apex, int u, int v) {
        const Vec3 x = P_[u] - P_[apex], y = P_[v] - P_[apex];
        const double xx = x.dot(Mq * x), yy = y.dot(Mq * y), xy = x.dot(Mq * y);
        return std::atan2(std::sqrt(std::max(0.0, xx * yy - xy * xy)), xy);
      };
      // Delaunay in the metric: flip when the angles opposite the edge sum to more than pi.
      if (angle(c, a, b) + angle(d, a, b) <= std::numbers::pi + 1e-9) continue;
      neighbours(c, nc);
      if (std::binary_search(nc.begin(), nc.end(), d)) continue;
      const Vec3 &A = P_[a], &B = P_[b], &C = P_[c], &D = P_[d];
      if (!face_ok(a, d, c) || !face_ok(d, b, c)) continue;
      const double old_min = std::min(min_angle(A, B, C, Mq), min_angle(B, A, D, Mq));
      if (std::min(min_angle(A, D, C, Mq), min_angle(D, B, C, Mq)) <= old_min) continue;
      const double old_err = std::max(centroid_error(A, B, C), centroid_error(B, A, D));
      if (chord(c, d) > std::max(0.75 * s_.eps, chord(a, b)) ||
          std::max(centroid_error(A, D, C), centroid_error(D, B, C)) > std::max(s_.eps, old_err))
        continue;
      remove_face(f1);
      remove_face(f2);
      set_face(f1, {a, d, c});
      set_face(f2, {d, b, c});
    }
  }

  void smooth_pass() {
    const double floor = 25.0 * std::numbers::pi / 180;
    const int n = int(P_.size());
    std::vector<Vec3> next(P_), next_n(N_);
#pragma omp parallel for schedule(dynamic, 256)
    for (int v = 0; v < n; ++v) {
      if (!alive_vertex(v)) continue;
      // The average of the neighbours minimises the sum of squared metric edge lengths
      // for a metric constant over the ring.
      Vec3 c = Vec3::Zero();
      int count = 0;
      for (int f : VF_[v])
        for (int u : T_[f])
          if (u != v) c += P_[u], ++count;  // each neighbour twice on a closed ring
      c /= count;
      const Vec3& g = N_[v];
      Vec3 delta = c - P_[v];
      delta -= g * g.dot(delta);
      const Vec3 q = j_.project(P_[v] + 0.5 * delta);
      const Vec3 qn = normal_at(q);
      double old_min = std::numbers::pi, new_min = std::numbers::pi;
      bool ok = true;
      for (int f : VF_[v]) {
        Vec3 x[3], xn[3];
        for (int k = 0; k < 3; ++k) x[k] = P_[T_[f][k]], xn[k] = N_[T_[f][k]];
        const Mat3 Mf = (M_[T_[f][0]] + M_[T_[f][1]] + M_[T_[f][2]]) / 3;
        old_min = std::min(old_min, min_angle(x[0], x[1], x[2], Mf));
        const double old_err = centroid_error(x[0], x[1], x[2]);
        for (int k = 0; k < 3; ++k)
          if (T_[f][k] == v) x[k] = q, xn[k] = qn;
        if (!face_ok(x[0], x[1], x[2], xn[0], xn[1], xn[2]) ||
            centroid_error(x[0], x[1], x[2]) > std::max(s_.eps, old_err))
          ok = false;
        new_min = std::min(new_min, min_angle(x[0], x[1], x[2], Mf));
      }
      if (ok && new_min >= std::min(old_min, floor)) {
        next[v] = q;
        next_n[v] = qn;
      }
    }
    // Jacobi update; moving two neighbours at once can fold a face, so re-check.
    for (int v = 0; v < n; ++v) {
      if (next[v] == P_[v]) continue;
      const Vec3 old = P_[v], old_n = N_[v];
      P_[v] = next[v];
      N_[v] = next_n[v];
      bool ok = true;
      for (int f : VF_[v])
        if (!face_ok(T_[f][0], T_[f][1], T_[f][2])) ok = false;
      if (!ok) P_[v] = old, N_[v] = old_n;
    }
  }

  const Jacket& j_;
  Settings s_;
  double hessian_step_;
  std::vector<Vec3> P_, N_;
  std::vector<Mat3> M_;
  std::vector<Tri> T_;
  std::vector<char> dead_;
  std::vector<std::vector<int>> VF_;
};

/// Distance from q along unit direction d to the nearest triangle (Moller-Trumbore), or
/// infinity.
double ray_distance(const surface::TriangleMesh& m, const Vec3& q, const Vec3& d) {
  double best = std::numeric_limits<double>::infinity();
  for (Index f = 0; f < m.num_triangles(); ++f) {
    const Vec3 a = m.corner(f, 0), e1 = m.corner(f, 1) - a, e2 = m.corner(f, 2) - a;
    const Vec3 pv = d.cross(e2);
    const double det = e1.dot(pv);
    if (std::abs(det) < 1e-300) continue;
    const Vec3 tv = q - a;
    const double u = tv.dot(pv) / det;
    if (u < 0 || u > 1) continue;
    const Vec3 qv = tv.cross(e1);
    const double v = d.dot(qv) / det;
    if (v < 0 || u + v > 1) continue;
    const double t = e2.dot(qv) / det;
    if (t > 0) best = std::min(best, t);
  }
  return best;
}

/// nlohmann's indented dump with arrays of numbers kept on one line.
std::string compact_json(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '[') {
      const size_t close = s.find(']', i);
      const std::string inner = s.substr(i + 1, close - i - 1);
      if (close != std::string::npos && inner.find_first_of("[{\"") == std::string::npos) {
        std::string flat = "[";
        bool space = false;
        for (char c : inner) {
          if (c == ' ' || c == '\n') {
            space = true;
            continue;
          }
          if (space && flat.size() > 1 && flat.back() == ',') flat += ' ';
          space = false;
          flat += c;
        }
        out += flat + "]";
        i = close;
        continue;
      }
    }
    out += s[i];
  }
  return out;
}

/// A coordinate for the README: rounding noise below 1e-9 shown as 0.
std::string coord(double v) {
  return fmt(std::abs(v) < 1e-9 ? 0.0 : v);
}

int run(const Params& p, const std::filesystem::path& out, const std::string& command) {
  const Jacket jk(p);
  const double h = p.spacing;
  const octometric::Stopwatch clock;

  // Probes: the ball of diameter `width` centred at each probe must touch the surface on
  // both sides along the normal and lie inside.
  for (const Probe& pr : jk.probes) {
    const double fc = jk.sdf(pr.point);
    const double fa = jk.sdf(pr.point + 0.5 * pr.width * pr.normal);
    const double fb = jk.sdf(pr.point - 0.5 * pr.width * pr.normal);
    const double tol = 1e-9 * p.length;
    if (std::abs(fc + 0.5 * pr.width) > tol || std::abs(fa) > tol || std::abs(fb) > tol)
      throw CheckFailed("probe " + pr.name + " is not on a mid-surface of width " + fmt(pr.width) +
                        " (sdf " + fmt(fc) + ", " + fmt(fa) + ", " + fmt(fb) + ")");
  }

  // Sample.
  const Vec3 origin = jk.box_lo - Vec3::Constant(2 * h);
  std::array<int, 3> dims;
  double samples = 1;
  for (int a = 0; a < 3; ++a) {
    dims[a] = static_cast<int>(std::ceil((jk.box_hi[a] - jk.box_lo[a] + 4 * h) / h)) + 1;
    samples *= dims[a];
  }
  if (samples > 4e8) throw BadArgs("--spacing too fine: " + fmt(samples) + " samples (max 4e8)");
  vtkNew<vtkImageData> image;
  image->SetDimensions(dims[0], dims[1], dims[2]);
  image->SetOrigin(origin.x(), origin.y(), origin.z());
  image->SetSpacing(h, h, h);
  image->AllocateScalars(VTK_FLOAT, 1);
  auto* values = static_cast<float*>(image->GetScalarPointer());
  const long nx = dims[0], ny = dims[1], nz = dims[2];
#pragma omp parallel for schedule(dynamic, 1)
  for (long kz = 0; kz < nz; ++kz)
    for (long ky = 0; ky < ny; ++ky)
      for (long kx = 0; kx < nx; ++kx)
        values[(kz * ny + ky) * nx + kx] = static_cast<float>(
            jk.sdf(origin + Vec3(double(kx) * h, double(ky) * h, double(kz) * h)));
  std::cout << "grid " << nx << " x " << ny << " x " << nz << " (spacing " << fmt(h) << "), "
            << fmt(clock.seconds()) << " s\n";

  vtkNew<vtkFlyingEdges3D> contour;
  contour->SetInputData(image);
  contour->SetValue(0, 0.0);
  contour->ComputeNormalsOff();
  contour->ComputeGradientsOff();
  contour->ComputeScalarsOff();
  vtkNew<vtkCleanPolyData> clean;
  clean->SetInputConnection(contour->GetOutputPort());
  clean->PointMergingOn();
  clean->ToleranceIsAbsoluteOn();
  clean->SetAbsoluteTolerance(0.0);
  clean->Update();
  surface::TriangleMesh full = to_mesh(clean->GetOutput());
  if (signed_volume(full) < 0) full.F.col(1).swap(full.F.col(2));
  const double err_contour = max_abs_sdf_vertices(jk, full);
  project_all(jk, full);
  const TopoSummary t_full = check_topology(full, "contour");
  std::cout << "contour: " << full.num_triangles() << " triangles, genus " << t_full.genus
            << ", max |sdf| at vertices " << fmt(err_contour) << " -> projected "
            << fmt(max_abs_sdf_vertices(jk, full)) << ", " << fmt(clock.seconds()) << " s\n";

  // Remesh (coarsen to the curvature-based sizes, good shapes, on the zero set).
  surface::TriangleMesh m;
  const double thin = std::min(p.width, p.passage);
  double eps = p.chord_error * p.width;
  for (int round = 0;; ++round) {
    const Remesher::Settings rs{eps,      0.05 * thin, p.max_edge, p.turn * std::numbers::pi / 180,
                                p.aspect, p.grade};
    Remesher rm(jk, round == 0 ? full : m, rs);
    rm.run(round == 0 ? 12 : 6);
    m = rm.mesh();
    std::cout << "remeshed: " << m.num_triangles() << " triangles (chord error target " << fmt(eps)
              << ", edges in [" << fmt(0.05 * thin) << ", " << fmt(p.max_edge) << "]), "
              << fmt(clock.seconds()) << " s\n";
    if (m.num_triangles() <= p.triangles) break;
    if (round == 3) throw CheckFailed("cannot reach --triangles " + std::to_string(p.triangles));
    eps *= 1.15 * double(m.num_triangles()) / p.triangles;  // count ~ 1 / eps on curved parts
    if (eps > 0.05 * p.width)
      throw CheckFailed("more than --triangles " + std::to_string(p.triangles) +
                        " needed for a chord error of 5% of the width");
  }

  // Write beside the target, read back, check what the file holds; DIR is left untouched
  // unless every check passes.
  std::filesystem::create_directories(out);
  const std::filesystem::path stl = out / "input.stl";
  const std::filesystem::path tmp = octometric::temporary_sibling(stl);
  struct RemoveTmp {
    std::filesystem::path path;
    ~RemoveTmp() {
      std::error_code ec;
      std::filesystem::remove(path, ec);
    }
  } remove_tmp{tmp};
  surface::write_stl_binary(tmp, m);
  const surface::TriangleMesh back = surface::weld_vertices(surface::read_stl(tmp), 0.0).mesh;
  if (back.num_vertices() != m.num_vertices())
    throw CheckFailed("STL round trip merged vertices: " + std::to_string(m.num_vertices()) +
                      " -> " + std::to_string(back.num_vertices()));
  const TopoSummary t = check_topology(back, "input.stl");
  if (t.genus != jk.expected_genus())
    throw CheckFailed("genus " + std::to_string(t.genus) + ", expected " +
                      std::to_string(jk.expected_genus()));
  const double err = max_abs_sdf_vertices(jk, back);
  const double err_between = max_abs_sdf_between(jk, back);
  const Index flipped = count_flipped(jk, back);
  const Quality q = triangle_quality(back);
  const auto [dihedral, over_40] = max_dihedral(back, 40.0);
  std::vector<double> mesh_widths;
  double worst_width = 0;
  for (const Probe& pr : jk.probes) {
    mesh_widths.push_back(ray_distance(back, pr.point, pr.normal) +
                          ray_distance(back, pr.point, -pr.normal));
    worst_width = std::max(worst_width, std::abs(mesh_widths.back() - pr.width) / pr.width);
  }
  const auto bytes = std::filesystem::file_size(tmp);
  if (err > 0.02 * p.width)
    throw CheckFailed("max |sdf| at vertices " + fmt(err) + " exceeds 2% of the width");
  if (flipped) throw CheckFailed(std::to_string(flipped) + " triangles face against the sdf");

  std::cout << "input.stl: " << t.F << " triangles, " << t.V << " vertices, " << t.E
            << " edges, chi = V - E + F = " << t.chi << ", genus " << t.genus << " (expected "
            << jk.expected_genus() << "), closed manifold outward, " << bytes << " bytes\n"
            << "max |sdf|: vertices " << fmt(err) << " (" << fmt(100 * err / p.width)
            << "% of w; marching cubes before projection " << fmt(err_contour)
            << "), edge midpoints/centroids " << fmt(err_between) << " ("
            << fmt(100 * err_between / p.width) << "% of w)\n"
            << "min angle " << fmt(q.min_angle_deg) << " deg, " << fmt(100 * q.frac_below_10)
            << "% of triangles below 10 deg, " << fmt(100 * q.frac_below_20) << "% below 20\n"
            << "largest angle between neighbouring triangles " << fmt(dihedral) << " deg ("
            << over_40 << " edges above 40)\n"
            << "probes: width across the mesh along the normal within " << fmt(100 * worst_width)
            << "% of the true width\n";
  if (!(worst_width < 0.05)) throw CheckFailed("a probe's width on the mesh is off by > 5%");

  // truth.json
  using J = nlohmann::ordered_json;
  J tj;
  tj["variant"] = p.variant.empty() ? J() : J(p.variant);
  tj["length"] = p.length;
  tj["height"] = p.height;
  tj["channel_width"] = p.width;
  tj["passage_thickness"] = p.passage;
  tj["web_width"] = p.width;
  tj["bore_pitch"] = jk.pitch;
  tj["fillet_radius"] = p.fillet;
  J bores = J::array();
  for (double x : jk.xs)
    bores.push_back({{"center", vec(Vec3(x, 0, 0))},
                     {"axis", vec(Vec3(0, 0, 1))},
                     {"bore_radius", jk.r_in - p.wall},
                     {"wall", p.wall},
                     {"channel_inner_radius", jk.r_in},
                     {"channel_outer_radius", jk.r_out}});
  tj["bores"] = bores;
  tj["passage"] = {{"x", {jk.xs.front(), jk.xs.back()}},
                   {"y", {0.0, jk.slab_y1}},
                   {"z", {0.5 * p.height - p.passage, 0.5 * p.height}}};
  J holes = J::array();
  for (const Hole& hl : jk.holes)
    holes.push_back({{"kind", hl.kind},
                     {"center", vec(hl.center)},
                     {"axis", vec(hl.axis)},
                     {"radius", hl.radius}});
  tj["holes"] = holes;
  tj["bounding_box"] = {{"min", vec(jk.box_lo)}, {"max", vec(jk.box_hi)}};
  tj["components"] = 1;
  tj["genus"] = t.genus;
  tj["triangles"] = t.F;
  tj["vertices"] = t.V;
  tj["max_sdf_error"] = err;
  tj["max_sdf_error_midpoints"] = err_between;
  tj["min_angle_deg"] = q.min_angle_deg;
  tj["max_dihedral_deg"] = dihedral;
  tj["grid_spacing"] = h;
  J probes = J::array();
  for (size_t i = 0; i < jk.probes.size(); ++i) {
    const Probe& pr = jk.probes[i];
    probes.push_back({{"name", pr.name},
                      {"point", vec(pr.point)},
                      {"width", pr.width},
                      {"normal", vec(pr.normal)},
                      {"mesh_width", mesh_widths[i]}});
  }
  tj["probes"] = probes;

  // README.md
  const std::string name = p.variant.empty() ? out.filename().string() : "wj-" + p.variant;
  std::ostringstream md;
  md << "# " << name << "\n\n"
     << "Water-jacket-like solid (the coolant volume, as in Tchon's water jacket): " << p.bores
     << " bores in a row along x, each surrounded by an annular channel; neighbouring "
        "channels merge between the bores; a flat passage slab along the +y side at the top "
        "links them; holes pierce the slab and the channel walls.\n\n"
     << "Generated by\n\n    build/tools/make_water_jacket " << command << "\n\n"
     << "(tools/make_water_jacket.cpp: the implicit function, a rounded CSG of exact "
        "distances, sampled at spacing "
     << fmt(h)
     << ", contoured by vtkFlyingEdges3D and welded, then remeshed adaptively on the zero set "
        "(split, collapse, flip, tangential smoothing, every vertex projected by Newton steps) "
        "to a chord error of "
     << fmt(eps) << "; the file is checked after reading it back).\n\n"
     << "## True dimensions\n\n"
     << "| | |\n|---|---|\n"
     << "| length (x extent) L | " << fmt(p.length) << " |\n"
     << "| height (z extent) H | " << fmt(p.height) << " |\n"
     << "| channel width w (annulus r_in < rho < r_out) | **" << fmt(p.width) << "** ("
     << fmt(100 * p.width / p.length) << "% of L) |\n"
     << "| web between two bores, on the line of centres | **" << fmt(p.width) << "** |\n"
     << "| passage slab thickness w_p | **" << fmt(p.passage) << "** |\n"
     << "| channel inner / outer radius | " << fmt(jk.r_in) << " / " << fmt(jk.r_out) << " |\n"
     << "| bore radius / liner wall | " << fmt(jk.r_in - p.wall) << " / " << fmt(p.wall) << " |\n"
     << "| bore pitch d = 2 r_in + w | " << fmt(jk.pitch) << " |\n"
     << "| bore centres (x, y = 0) |";
  for (double x : jk.xs) md << " " << fmt(x);
  md << " |\n"
     << "| passage slab | x in [" << fmt(jk.xs.front()) << ", " << fmt(jk.xs.back())
     << "], y in [0, " << fmt(jk.slab_y1) << "], z in [" << fmt(0.5 * p.height - p.passage) << ", "
     << fmt(0.5 * p.height) << "] |\n"
     << "| holes | " << p.bores - 1 << " vertical through the slab (radius " << fmt(p.hole)
     << "), 2 radial along -y through the end bores' channel walls (radius " << fmt(p.radial_hole)
     << ") |\n"
     << "| fillet radius (every edge) | " << fmt(p.fillet) << " |\n\n"
     << "## Surface\n\n"
     << t.F << " triangles, " << t.V << " vertices; closed, manifold, one component, "
     << "oriented outward; genus " << t.genus << " (" << p.bores << " bores + " << p.bores - 1
     << " slab holes + 2 radial holes). Max |sdf| at the vertices " << fmt(err) << " ("
     << fmt(100 * err / p.width) << "% of w), at edge midpoints and centroids " << fmt(err_between)
     << " (" << fmt(100 * err_between / p.width)
     << "% of w; the largest are on the fillets). The triangles are stretched along the "
        "fillets and the bores' axes (up to "
     << fmt(p.aspect) << ":1 by design): smallest angle " << fmt(q.min_angle_deg)
     << " degrees. Neighbouring triangles turn by at most " << fmt(dihedral)
     << " degrees, so the smooth surface shows no sharp feature at feature-angle 40.\n\n"
     << "## Probes (truth.json)\n\n"
     << "Points on channel mid-surfaces where the local thickness is known exactly: the ball "
        "of diameter `width` centred there touches the wall on both sides along `normal`, and "
        "nothing else is nearer. `mesh_width` is the same width measured on input.stl (ray "
        "casts both ways along the normal).\n\n"
     << "| name | point | width | normal | mesh_width |\n|---|---|---|---|---|\n";
  for (size_t i = 0; i < jk.probes.size(); ++i) {
    const Probe& pr = jk.probes[i];
    md << "| " << pr.name << " | (" << coord(pr.point.x()) << ", " << coord(pr.point.y()) << ", "
       << coord(pr.point.z()) << ") | " << fmt(pr.width) << " | (" << coord(pr.normal.x()) << ", "
       << coord(pr.normal.y()) << ", " << coord(pr.normal.z()) << ") | " << fmt(mesh_widths[i])
       << " |\n";
  }
  octometric::commit_temporary(tmp, stl);
  octometric::write_file_atomically(
      out / "truth.json", [&](std::ostream& os) { os << compact_json(tj.dump(2)) << "\n"; });
  octometric::write_file_atomically(out / "README.md", [&](std::ostream& os) { os << md.str(); });
  std::cout << "wrote " << stl.string() << ", truth.json, README.md (" << jk.probes.size()
            << " probes)\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> a(argv + 1, argv + argc);
  if (a.size() == 1 && (a[0] == "--help" || a[0] == "-h")) {
    std::cout << kUsage;
    return 0;
  }
  std::filesystem::path out;
  Params p;
  try {
    p = parse_args(a, out);
  } catch (const BadArgs& e) {
    std::cerr << "make_water_jacket: error: " << e.what() << "\n";
    return 2;
  }
  std::string command;
  for (const std::string& s : a) command += (command.empty() ? "" : " ") + s;
  try {
    return run(p, out, command);
  } catch (const BadArgs& e) {
    std::cerr << "make_water_jacket: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "make_water_jacket: error: " << e.what() << "\n";
    return 1;
  }
}
