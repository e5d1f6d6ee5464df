#include "sizing/source_points.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <tuple>
#include <utility>

#include "core/disjoint_sets.hpp"
#include "core/error.hpp"

namespace octometric::sizing {
namespace {

bool less_position(const Vec3& a, const Vec3& b) {
  return std::tie(a.x(), a.y(), a.z()) < std::tie(b.x(), b.y(), b.z());
}

}  // namespace

const char* to_string(SourceType t) {
  switch (t) {
    case SourceType::skeleton:
      return "skeleton";
    case SourceType::curvature:
      return "curvature";
    case SourceType::curve:
      return "curve";
  }
  return "?";
}

SizeBounds resolve_bounds(const QuadrosOptions& options, const octree::Octree& octree) {
  SizeBounds b{options.d_min > 0 ? options.d_min : octree.h_min,
               options.d_max > 0 ? options.d_max : octree.h_max};
  if (!(b.d_min > 0 && b.d_min <= b.d_max)) {
    std::ostringstream s;
    s << "--sizing.d-min = " << b.d_min << ": must be > 0 and <= sizing.d-max = " << b.d_max
      << " (0 takes the octree's h_min / h_max)";
    throw BadOption(s.str());
  }
  return b;
}

void sort_sources(std::vector<SourcePoint>& sources) {
  std::sort(sources.begin(), sources.end(), [](const SourcePoint& a, const SourcePoint& b) {
    return std::tie(a.type, a.centre.x(), a.centre.y(), a.centre.z(), a.size, a.scope) <
           std::tie(b.type, b.centre.x(), b.centre.y(), b.centre.z(), b.size, b.scope);
  });
}

std::vector<SourcePoint> skeleton_sources(const octree::Octree& octree,
                                          const skeleton::Skeleton& skeleton,
                                          const QuadrosOptions& options, SizeBounds bounds) {
  std::vector<SourcePoint> out;
  for (size_t k = 0; k < skeleton.cells.size(); ++k) {
    const Index leaf = skeleton.cells[k];
    if (skeleton.flag[size_t(leaf)] != skeleton::SkeletonFlag::kept) continue;
    const double tau = skeleton.cell_thickness[k];
    if (!(std::isfinite(tau) && tau > 0)) continue;
    SourcePoint p;
    p.centre = octree.frame.cell_centre(octree.tree.leaf(leaf));
    p.size = std::clamp(tau / options.cells_across, bounds.d_min, bounds.d_max);
    p.scope = options.skeleton_scope * tau / 2;
    p.type = SourceType::skeleton;
    out.push_back(p);
  }
  sort_sources(out);
  return out;
}

std::vector<SourcePoint> curvature_sources(const surface::TriangleMesh& split,
                                           const curvature::VertexCurvature& curvature,
                                           const QuadrosOptions& options, SizeBounds bounds) {
  std::vector<SourcePoint> out;
  const double chord = 2 * std::sin(options.curvature_angle / 2);  // h = chord · R_min
  for (Index v = 0; v < split.num_vertices(); ++v) {
    const double k = std::abs(curvature.k1[v]);
    if (!std::isfinite(k)) continue;
    // h ≥ d_max ⇔ chord ≥ d_max · |κ| (no division, so κ = 0 needs no special case).
    if (chord >= bounds.d_max * k) continue;
    SourcePoint p;
    p.centre = split.vertex(v);
    p.size = std::clamp(chord / k, bounds.d_min, bounds.d_max);
    p.scope = options.curvature_scope * p.size;
    p.type = SourceType::curvature;
    out.push_back(p);
  }
  sort_sources(out);
  return out;
}

namespace {

// The feature curves of Quadros §8: the feature edges joined at vertices of feature
// degree 2 (as count_feature_curves), walked in an order that depends on positions only.
class FeatureCurves {
 public:
  FeatureCurves(const surface::TriangleMesh& mesh, const surface::FeatureEdges& features)
      : mesh_(mesh), features_(features) {
    const auto nE = static_cast<Index>(features.edges.rows());
    Index nV = mesh.num_vertices();
    if (nE > 0) nV = std::max(nV, features.edges.maxCoeff() + 1);
    degree_.assign(size_t(nV), 0);
    for (Index e = 0; e < nE; ++e) {
      ++degree_[size_t(features.edges(e, 0))];
      ++degree_[size_t(features.edges(e, 1))];
    }
    group_edges(nE, nV);
  }

  /// (curve root, edge) for every feature edge, sorted: each curve a contiguous range.
  const std::vector<std::pair<Index, Index>>& curve_edges() const { return curve_edge_; }

  /// The vertex positions along the curve of curve_edges()[begin, end).
  std::vector<Vec3> polyline(size_t begin, size_t end) {
    incidence_.clear();
    for (size_t k = begin; k < end; ++k)
      for (int c = 0; c < 2; ++c)
        incidence_.emplace_back(features_.edges(curve_edge_[k].second, c), Index(k - begin));
    std::sort(incidence_.begin(), incidence_.end());
    return walk(begin, end, start_vertex());
  }

 private:
  // Curves: edges joined at vertices of feature degree 2.
  void group_edges(Index nE, Index nV) {
    std::vector<Index> parent = singleton_sets(nE), first(size_t(nV), -1);
    for (Index e = 0; e < nE; ++e)
      for (int k = 0; k < 2; ++k) {
        const Index v = features_.edges(e, k);
        if (degree_[size_t(v)] != 2) continue;
        if (first[size_t(v)] < 0)
          first[size_t(v)] = e;
        else
          unite_sets(parent, first[size_t(v)], e);
      }
    curve_edge_.reserve(size_t(nE));
    for (Index e = 0; e < nE; ++e) curve_edge_.emplace_back(find_root(parent, e), e);
    std::sort(curve_edge_.begin(), curve_edge_.end());
  }

  Vec3 position(Index v) const { return mesh_.vertex(v); }
  Index other(Index e, Index v) const {
    return features_.edges(e, 0) == v ? features_.edges(e, 1) : features_.edges(e, 0);
  }
  // Lexicographically first by position (vertex index on equal positions).
  bool before(Index a, Index b) const {
    const Vec3 pa = position(a), pb = position(b);
    if (less_position(pa, pb)) return true;
    if (less_position(pb, pa)) return false;
    return a < b;
  }

  // A corner (feature degree ≠ 2) if the curve has one, else anywhere on the loop; the
  // first such vertex by position, so the walk does not depend on numbering.
  Index start_vertex() const {
    Index start = -1;
    bool corner = false;
    for (const auto& [v, e] : incidence_) {
      const bool c = degree_[size_t(v)] != 2;
      if (start < 0 || (c && !corner) || (c == corner && before(v, start))) {
        start = v;
        corner = c;
      }
    }
    return start;
  }

  // The chain from `start`: at each vertex the one unused edge of this curve (at the start
  // of a loop through a corner, the one towards the first neighbour by position).
  std::vector<Vec3> walk(size_t begin, size_t end, Index start) {
    used_.assign(end - begin, 0);
    auto edge = [&](Index local) { return curve_edge_[begin + size_t(local)].second; };
    std::vector<Vec3> polyline(1, position(start));
    for (Index v = start;;) {
      Index next_edge = -1;
      auto range =
          std::equal_range(incidence_.begin(), incidence_.end(), std::make_pair(v, Index(-1)),
                           [](const auto& a, const auto& b) { return a.first < b.first; });
      for (auto it = range.first; it != range.second; ++it) {
        if (used_[size_t(it->second)]) continue;
        if (next_edge < 0 || before(other(edge(it->second), v), other(edge(next_edge), v)))
          next_edge = it->second;
      }
      if (next_edge < 0) break;
      used_[size_t(next_edge)] = 1;
      v = other(edge(next_edge), v);
      polyline.push_back(position(v));
    }
    return polyline;
  }

  const surface::TriangleMesh& mesh_;
  const surface::FeatureEdges& features_;
  std::vector<Index> degree_;
  std::vector<std::pair<Index, Index>> curve_edge_;
  std::vector<std::pair<Index, Index>> incidence_;  // (vertex, edge within the curve), sorted
  std::vector<char> used_;
};

// Quadros §8's curve sources: ⌈L / size⌉ points at the middles of equal arcs of a curve
// of length L, size = L / curve_divisions clamped to the bounds.
void place_curve_points(const std::vector<Vec3>& polyline, const QuadrosOptions& options,
                        SizeBounds bounds, std::vector<SourcePoint>& out) {
  std::vector<double> arc(1, 0.0);
  for (size_t k = 1; k < polyline.size(); ++k)
    arc.push_back(arc.back() + (polyline[k] - polyline[k - 1]).norm());
  const double length = arc.back();
  if (!(length > 0)) return;
  const double size = std::clamp(length / options.curve_divisions, bounds.d_min, bounds.d_max);
  const Index points = std::max<Index>(1, Index(std::ceil(length / size * (1 - 1e-12))));
  size_t segment = 1;
  for (Index k = 0; k < points; ++k) {
    const double s = (k + 0.5) * length / points;
    while (segment + 1 < arc.size() && arc[segment] < s) ++segment;
    const double piece = arc[segment] - arc[segment - 1];
    const double u = piece > 0 ? (s - arc[segment - 1]) / piece : 0.0;
    SourcePoint p;
    p.centre = (1 - u) * polyline[segment - 1] + u * polyline[segment];
    p.size = size;
    p.scope = options.curve_scope * size;
    p.type = SourceType::curve;
    out.push_back(p);
  }
}

}  // namespace

std::vector<SourcePoint> curve_sources(const surface::TriangleMesh& mesh,
                                       const surface::FeatureEdges& features,
                                       const QuadrosOptions& options, SizeBounds bounds,
                                       Index* curves) {
  FeatureCurves walker(mesh, features);
  const auto& curve_edge = walker.curve_edges();
  std::vector<SourcePoint> out;
  Index count = 0;
  for (size_t begin = 0; begin < curve_edge.size();) {
    size_t end = begin;
    while (end < curve_edge.size() && curve_edge[end].first == curve_edge[begin].first) ++end;
    ++count;
    place_curve_points(walker.polyline(begin, end), options, bounds, out);
    begin = end;
  }
  if (curves) *curves = count;
  sort_sources(out);
  return out;
}

}  // namespace octometric::sizing
