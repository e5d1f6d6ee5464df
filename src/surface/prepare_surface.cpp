#include "surface/prepare_surface.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "surface/clean.hpp"
#include "surface/weld.hpp"

namespace octometric::surface {
namespace {

// Readers validate too; this keeps the stage safe for meshes built any other way.
void check_input(const TriangleMesh& input, const std::string& source) {
  const Index nV = input.num_vertices();
  for (Index f = 0; f < input.num_triangles(); ++f)
    for (int c = 0; c < 3; ++c) {
      const Index v = input.F(f, c);
      if (v < 0 || v >= nV) {
        std::ostringstream msg;
        msg << source << ": triangle " << f << " refers to vertex " << v << " but there are " << nV
            << " vertices";
        throw BadInput(msg.str());
      }
      if (!input.V.row(v).allFinite()) {
        std::ostringstream msg;
        msg.precision(17);
        msg << source << ": vertex " << v << " (0-based) has a non-finite coordinate ("
            << input.V(v, 0) << ", " << input.V(v, 1) << ", " << input.V(v, 2) << ")";
        throw BadInput(msg.str());
      }
    }
}

// Bounding box of the vertices the triangles use: stray unreferenced points do not
// inflate the tolerances.
Box3 used_bounding_box(const TriangleMesh& mesh) {
  Box3 box;
  for (Index f = 0; f < mesh.num_triangles(); ++f)
    for (int c = 0; c < 3; ++c) box.extend(mesh.corner(f, c));
  return box;
}

// Triangles with a repeated vertex index carry no edges worth counting.
TriangleMesh drop_collapsed(TriangleMesh mesh) {
  Index kept = 0;
  for (Index f = 0; f < mesh.num_triangles(); ++f) {
    const auto t = mesh.F.row(f);
    if (t(0) != t(1) && t(1) != t(2) && t(0) != t(2)) mesh.F.row(kept++) = t;
  }
  mesh.F.conservativeResize(kept, 3);
  return mesh;
}

}  // namespace

PreparedSurface prepare_surface(const TriangleMesh& input, const Options& options,
                                const std::string& source) {
  options.validate();
  if (input.num_triangles() == 0) throw BadInput(source + ": no triangles in the file");
  check_input(input, source);

  PreparedSurface out;
  out.input_vertices = input.num_vertices();
  out.input_triangles = input.num_triangles();
  const double diagonal = used_bounding_box(input).diagonal();

  {
    std::vector<char> used(size_t(input.num_vertices()), 0);
    for (Index f = 0; f < input.num_triangles(); ++f)
      for (int c = 0; c < 3; ++c) used[size_t(input.F(f, c))] = 1;
    out.unreferenced_vertices = Index(std::count(used.begin(), used.end(), 0));
    out.as_read = analyze_topology(drop_collapsed(weld_vertices(input, 0.0).mesh));
  }

  WeldResult welded = weld_vertices(input, options.weld_tolerance * diagonal);
  out.merged_vertices = welded.merged;
  out.mesh = std::move(welded.mesh);

  const double area = options.area_tolerance * diagonal;
  const CleanReport clean = remove_degenerate_triangles(out.mesh, area * area);
  out.removed_degenerate = clean.removed_degenerate;
  out.removed_duplicate = clean.removed_duplicate;
  if (out.mesh.num_triangles() == 0)
    throw BadInput(source + ": no triangles left after removing " +
                   std::to_string(clean.removed_degenerate) + " degenerate and " +
                   std::to_string(clean.removed_duplicate) + " duplicate triangles");

  if (options.orient) out.flipped_triangles = orient_consistently(out.mesh);
  out.topology = analyze_topology(out.mesh);
  out.features = find_feature_edges(out.mesh, options.feature_angle);
  out.patches = segment_patches(out.mesh, out.features);
  return out;
}

}  // namespace octometric::surface
