#include "tetmesh/generate_tet_mesh.hpp"

#include <tetgen.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <new>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/stopwatch.hpp"

namespace octometric::tetmesh {
namespace {

// TetGen's codes for terminatetetgen() (thrown as an int when built as a library).
[[noreturn]] void rethrow_tetgen(int code) {
  switch (code) {
    case 1:
      throw ResourceLimit("TetGen ran out of memory");
    case 3:
      throw BadInput("TetGen found a self-intersection of the surface");
    case 4:
      throw BadInput("TetGen found an input feature below its tolerance (-T)");
    case 5:
      throw BadInput("TetGen found two very close input facets");
    case 10:
      throw BadInput("TetGen rejected the surface as input");
    default:
      throw NumericalFailure("TetGen failed (internal error " + std::to_string(code) + ")");
  }
}

// The surface as TetGen's PLC: one facet of one triangle per surface triangle. The arrays
// are allocated with new[], as tetgenio's destructor frees them with delete[].
void fill_plc(const surface::TriangleMesh& boundary, tetgenio& in) {
  in.firstnumber = 0;
  in.numberofpoints = boundary.num_vertices();
  in.pointlist = new REAL[size_t(3 * in.numberofpoints)];
  std::copy(boundary.V.data(), boundary.V.data() + 3 * in.numberofpoints, in.pointlist);
  in.numberoffacets = boundary.num_triangles();
  in.facetlist = new tetgenio::facet[size_t(in.numberoffacets)];
  for (Index f = 0; f < in.numberoffacets; ++f) {
    tetgenio::facet& facet = in.facetlist[f];
    tetgenio::init(&facet);
    facet.numberofpolygons = 1;
    facet.polygonlist = new tetgenio::polygon[1];
    tetgenio::polygon& p = facet.polygonlist[0];
    tetgenio::init(&p);
    p.numberofvertices = 3;
    p.vertexlist = new int[3];
    for (int c = 0; c < 3; ++c) p.vertexlist[c] = boundary.F(f, c);
  }
}

// TetGen's tetunsuitable hook is a plain function pointer: the sizing of the running
// call is reached through this (one call at a time per thread; TetGen is sequential).
struct Sizing {
  const SizeFunction* size = nullptr;
  double factor = 1;
  double radius_edge = 2;
  long queries = 0;
};
thread_local Sizing* active_sizing = nullptr;

bool tet_unsuitable(REAL* pa, REAL* pb, REAL* pc, REAL* pd, REAL*, REAL) {
  Sizing& s = *active_sizing;
  const Vec3 a(pa[0], pa[1], pa[2]), b(pb[0], pb[1], pb[2]), c(pc[0], pc[1], pc[2]),
      d(pd[0], pd[1], pd[2]);
  const Vec3 u = b - a, v = c - a, w = d - a;
  const double six_volume = std::abs(u.dot(v.cross(w)));
  const Vec3 num =
      u.squaredNorm() * v.cross(w) + v.squaredNorm() * w.cross(u) + w.squaredNorm() * u.cross(v);
  if (!(six_volume > 0)) return true;
  const double R = num.norm() / (2 * six_volume);
  const double l2 = std::min({u.squaredNorm(), v.squaredNorm(), w.squaredNorm(),
                              (c - b).squaredNorm(), (d - b).squaredNorm(), (d - c).squaredNorm()});
  if (R * R > s.radius_edge * s.radius_edge * l2) return true;
  ++s.queries;
  return R > s.factor * (*s.size)((a + b + c + d) / 4);
}

}  // namespace

TetMesh generate_tet_mesh(const surface::TriangleMesh& boundary, const SizeFunction& size,
                          const Options& options, TetgenReport* report) {
  options.validate();
  const Stopwatch watch;
  TetgenReport r;
  r.input_points = boundary.num_vertices();
  r.input_facets = boundary.num_triangles();
  // A quality mesh has about 5.5–6.5 tets per point: capping the points TetGen may add at
  // a quarter of the element budget stops it before it goes far beyond the budget.
  r.steiner_cap = std::max<long>(1000, long(options.max_elements / 4));

  tetgenio in, out;
  fill_plc(boundary, in);
  // The sizes at the input points too (-m): TetGen interpolates them to the points it
  // adds and keeps new points out of a ball of that radius around each vertex, which is
  // what stops its refinement from cascading near small angles of the surface. Whether a
  // tet is split stays the hook's decision (it returns before TetGen's own -m test).
  in.numberofpointmtrs = 1;
  in.pointmtrlist = new REAL[size_t(in.numberofpoints)];
  for (Index v = 0; v < in.numberofpoints; ++v)
    in.pointmtrlist[v] = options.size_factor * size(boundary.V.row(v));
  Sizing sizing{&size, options.size_factor, options.radius_edge, 0};
  in.tetunsuitable = tet_unsuitable;
  // p: PLC; q: Delaunay refinement (its bounds decided by the hook); m: the point sizes;
  // z: ids from 0; Q: quiet (TetGen prints to stdout otherwise); S: the point cap.
  char switches[160];
  std::snprintf(switches, sizeof switches, "pq%.17gmzQS%ld", options.radius_edge, r.steiner_cap);
  tetgenbehavior b;
  if (!b.parse_commandline(switches))
    throw InternalError(std::string("generate_tet_mesh: TetGen refused the switches ") + switches);
  struct Activate {
    Sizing* previous;
    explicit Activate(Sizing* s) : previous(active_sizing) { active_sizing = s; }
    ~Activate() { active_sizing = previous; }
  };
  try {
    const Activate on(&sizing);
    tetrahedralize(&b, &in, &out);
  } catch (int code) {
    rethrow_tetgen(code);
  }
  r.size_queries = sizing.queries;
  r.seconds = watch.seconds();
  const long added = long(out.numberofpoints) - long(in.numberofpoints);
  if (added >= r.steiner_cap || Index(out.numberoftetrahedra) > options.max_elements)
    throw ResourceLimit("--tet.max-elements = " + std::to_string(options.max_elements) +
                        ": TetGen's mesh would exceed it (" + std::to_string(out.numberofpoints) +
                        " points, " + std::to_string(out.numberoftetrahedra) + " tets so far)");
  if (out.numberoftetrahedra == 0 || out.numberofcorners != 4)
    throw NumericalFailure("TetGen produced no tetrahedra (is the surface closed?)");

  TetMesh mesh;
  mesh.V.resize(out.numberofpoints, 3);
  std::copy(out.pointlist, out.pointlist + 3 * out.numberofpoints, mesh.V.data());
  mesh.T.resize(out.numberoftetrahedra, 4);
  for (Index t = 0; t < out.numberoftetrahedra; ++t) {
    for (int c = 0; c < 4; ++c) mesh.T(t, c) = out.tetrahedronlist[4 * t + c];
    const Vec3 a = mesh.V.row(mesh.T(t, 0)), e1 = Vec3(mesh.V.row(mesh.T(t, 1))) - a,
               e2 = Vec3(mesh.V.row(mesh.T(t, 2))) - a, e3 = Vec3(mesh.V.row(mesh.T(t, 3))) - a;
    if (e1.dot(e2.cross(e3)) < 0) std::swap(mesh.T(t, 2), mesh.T(t, 3));
  }
  if (report) *report = r;
  return mesh;
}

}  // namespace octometric::tetmesh
