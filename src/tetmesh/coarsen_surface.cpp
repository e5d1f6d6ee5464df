#include "tetmesh/coarsen_surface.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <limits>
#include <string>
#include <utility>

#include "core/compact_vertices.hpp"
#include "core/error.hpp"

namespace octometric::tetmesh {
namespace {

using Tri = std::array<Index, 3>;

double min_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const auto angle = [](const Vec3& p, const Vec3& q, const Vec3& r) {
    const Vec3 u = q - p, v = r - p;
    return std::atan2(u.cross(v).norm(), u.dot(v));
  };
  return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)});
}

class Collapser {
 public:
  Collapser(const surface::TriangleMesh& mesh, const std::vector<double>& target,
            const CoarsenOptions& o)
      : V_(mesh.V), target_(target), o_(o) {
    const Index nv = Index(V_.rows());
    F_.resize(size_t(mesh.F.rows()));
    alive_.assign(F_.size(), 1);
    vf_.resize(size_t(nv));
    for (Index f = 0; f < mesh.F.rows(); ++f) {
      F_[size_t(f)] = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
      for (Index v : F_[size_t(f)]) vf_[size_t(v)].push_back(f);
    }
    locked_.assign(size_t(nv), 0);
    lock_features();
    cos_turn_ = std::cos(o.max_normal_turn);
    min_angle_ = o.min_angle;
  }

  Index locked() const { return Index(std::count(locked_.begin(), locked_.end(), 1)); }

  // One pass: every vertex tries its shortest collapsible edge, vertices in order of
  // their shortest edge relative to its target. Returns the collapses made.
  Index pass() {
    std::vector<std::pair<double, Index>> order;
    for (Index a = 0; a < Index(vf_.size()); ++a) {
      if (locked_[size_t(a)] || vf_[size_t(a)].empty()) continue;
      double best = std::numeric_limits<double>::infinity();
      for (Index b : ring(a)) best = std::min(best, relative_length(a, b));
      if (best < o_.collapse_below) order.emplace_back(best, a);
    }
    std::sort(order.begin(), order.end());
    Index done = 0;
    for (const auto& [_, a] : order) {
      if (vf_[size_t(a)].empty()) continue;
      std::vector<std::pair<double, Index>> candidates;
      for (Index b : ring(a)) {
        const double r = relative_length(a, b);
        if (r < o_.collapse_below) candidates.emplace_back(r, b);
      }
      std::sort(candidates.begin(), candidates.end());
      for (const auto& [r, b] : candidates)
        if (try_collapse(a, b)) {
          ++done;
          break;
        }
    }
    return done;
  }

  surface::TriangleMesh result() const {
    std::vector<size_t> alive;
    for (size_t f = 0; f < F_.size(); ++f)
      if (alive_[f]) alive.push_back(f);
    const Index nf = Index(alive.size());
    const auto [old2new, nv] = compact_vertices(
        Index(V_.rows()), nf, 3, [&](Index f, int c) { return F_[alive[size_t(f)]][size_t(c)]; });
    surface::TriangleMesh out;
    out.V.resize(nv, 3);
    for (Index v = 0; v < Index(V_.rows()); ++v)
      if (old2new[size_t(v)] >= 0) out.V.row(old2new[size_t(v)]) = V_.row(v);
    out.F.resize(nf, 3);
    for (Index k = 0; k < nf; ++k)
      for (int c = 0; c < 3; ++c) out.F(k, c) = old2new[size_t(F_[alive[size_t(k)]][size_t(c)])];
    return out;
  }

 private:
  Vec3 p(Index v) const { return V_.row(v); }
  Vec3 normal(const Tri& t) const { return (p(t[1]) - p(t[0])).cross(p(t[2]) - p(t[0])); }

  double relative_length(Index a, Index b) const {
    return (p(a) - p(b)).norm() / (0.5 * (target_[size_t(a)] + target_[size_t(b)]));
  }

  // The vertices sharing a triangle with v, sorted, unique.
  std::vector<Index> ring(Index v) const {
    std::vector<Index> r;
    for (Index f : vf_[size_t(v)])
      for (Index w : F_[size_t(f)])
        if (w != v) r.push_back(w);
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
    return r;
  }

  void lock_features() {
    // Each edge's two triangles; an edge seen once or more than twice locks its ends too
    // (the input is meant to be closed and manifold; stay safe where it is not).
    std::vector<std::array<Index, 4>> e;  // lo, hi, face, unused
    for (size_t f = 0; f < F_.size(); ++f)
      for (int c = 0; c < 3; ++c) {
        const Index a = F_[f][size_t(c)], b = F_[f][size_t((c + 1) % 3)];
        e.push_back({std::min(a, b), std::max(a, b), Index(f), 0});
      }
    std::sort(e.begin(), e.end());
    const double cos_feature = std::cos(o_.feature_angle);
    for (size_t i = 0; i < e.size();) {
      size_t j = i;
      while (j < e.size() && e[j][0] == e[i][0] && e[j][1] == e[i][1]) ++j;
      bool lock = j - i != 2;
      if (!lock) {
        const Vec3 n0 = normal(F_[size_t(e[i][2])]).normalized();
        const Vec3 n1 = normal(F_[size_t(e[i + 1][2])]).normalized();
        lock = n0.dot(n1) < cos_feature;
      }
      if (lock) locked_[size_t(e[i][0])] = locked_[size_t(e[i][1])] = 1;
      i = j;
    }
  }

  bool try_collapse(Index a, Index b) {
    std::vector<Index> shared, others;
    for (Index f : vf_[size_t(a)]) {
      const Tri& t = F_[size_t(f)];
      (std::find(t.begin(), t.end(), b) != t.end() ? shared : others).push_back(f);
    }
    if (shared.size() != 2) return false;
    // Link condition: a and b have exactly the two opposite vertices of `shared` in common
    // (otherwise the collapse pinches the surface).
    std::vector<Index> opposite;
    for (Index f : shared)
      for (Index w : F_[size_t(f)])
        if (w != a && w != b) opposite.push_back(w);
    std::sort(opposite.begin(), opposite.end());
    const auto ra = ring(a), rb = ring(b);
    std::vector<Index> common;
    std::set_intersection(ra.begin(), ra.end(), rb.begin(), rb.end(), std::back_inserter(common));
    if (common != opposite || opposite.size() != 2 || opposite[0] == opposite[1]) return false;
    // A closed surface of 4 triangles (tetrahedron) must not collapse further.
    if (ra.size() <= 3 || rb.size() <= 3) return false;

    for (Index c : ra) {
      if (c == b) continue;
      const double target = 0.5 * (target_[size_t(b)] + target_[size_t(c)]);
      if ((p(b) - p(c)).norm() > o_.longest_after * target) return false;
    }
    for (Index f : others) {
      Tri t = F_[size_t(f)];
      const Vec3 n_old = normal(t);
      for (Index& v : t)
        if (v == a) v = b;
      const Vec3 n_new = normal(t);
      const double ln = n_new.norm(), lo = n_old.norm();
      if (!(ln > 0 && lo > 0)) return false;
      if (n_new.dot(n_old) < cos_turn_ * ln * lo) return false;
      const double before =
          min_angle(p(F_[size_t(f)][0]), p(F_[size_t(f)][1]), p(F_[size_t(f)][2]));
      const double after = min_angle(p(t[0]), p(t[1]), p(t[2]));
      if (after < min_angle_ && after < before) return false;
    }

    for (Index f : shared) {
      alive_[size_t(f)] = 0;
      for (Index w : F_[size_t(f)]) {
        auto& list = vf_[size_t(w)];
        list.erase(std::remove(list.begin(), list.end(), f), list.end());
      }
    }
    for (Index f : others) {
      for (Index& v : F_[size_t(f)])
        if (v == a) v = b;
      vf_[size_t(b)].push_back(f);
    }
    vf_[size_t(a)].clear();
    return true;
  }

  const Points& V_;
  const std::vector<double>& target_;
  CoarsenOptions o_;
  std::vector<Tri> F_;
  std::vector<char> alive_;
  std::vector<std::vector<Index>> vf_;  ///< vertex → its live triangles
  std::vector<char> locked_;
  double cos_turn_ = 1, min_angle_ = 0;
};

}  // namespace

surface::TriangleMesh coarsen_surface(const surface::TriangleMesh& mesh,
                                      const std::vector<double>& target,
                                      const CoarsenOptions& options, CoarsenReport* report) {
  if (target.size() != size_t(mesh.V.rows()))
    throw InternalError("coarsen_surface: " + std::to_string(target.size()) + " targets for " +
                        std::to_string(mesh.V.rows()) + " vertices");
  Collapser c(mesh, target, options);
  CoarsenReport r;
  r.locked_vertices = c.locked();
  constexpr int kMaxPasses = 20;
  for (; r.passes < kMaxPasses;) {
    ++r.passes;
    const Index done = c.pass();
    r.collapses += done;
    if (done == 0) break;
  }
  if (report) *report = r;
  return c.result();
}

}  // namespace octometric::tetmesh
