#include "tetmesh/mesh_stats.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "core/error.hpp"

namespace octometric::tetmesh {

TetQuality tet_quality(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  TetQuality q;
  const std::array<Vec3, 4> p{a, b, c, d};
  const Vec3 u = b - a, v = c - a, w = d - a;
  q.volume = u.dot(v.cross(w)) / 6;
  // Face k is opposite vertex k; its normal points away from vertex k.
  std::array<Vec3, 4> n;
  for (int k = 0; k < 4; ++k) {
    const Vec3& p0 = p[size_t((k + 1) % 4)];
    const Vec3& p1 = p[size_t((k + 2) % 4)];
    const Vec3& p2 = p[size_t((k + 3) % 4)];
    Vec3 nk = (p1 - p0).cross(p2 - p0);
    if (nk.dot(p[size_t(k)] - p0) > 0) nk = -nk;
    const double len = nk.norm();
    n[size_t(k)] = len > 0 ? Vec3(nk / len) : Vec3::Zero();
  }
  // The dihedral angle at the edge shared by faces k and l: π − angle(n_k, n_l).
  q.min_dihedral_deg = 180;
  q.max_dihedral_deg = 0;
  for (int k = 0; k < 4; ++k)
    for (int l = k + 1; l < 4; ++l) {
      const double cosine = std::clamp(-n[size_t(k)].dot(n[size_t(l)]), -1.0, 1.0);
      const double angle = std::acos(cosine) * 180 / std::numbers::pi;
      q.min_dihedral_deg = std::min(q.min_dihedral_deg, angle);
      q.max_dihedral_deg = std::max(q.max_dihedral_deg, angle);
    }
  double sum_l2 = 0, min_l2 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      const double l2 = (p[size_t(i)] - p[size_t(j)]).squaredNorm();
      sum_l2 += l2;
      min_l2 = std::min(min_l2, l2);
    }
  const double vol = std::abs(q.volume);
  // Circumcentre relative to a: |u|²(v × w) + |v|²(w × u) + |w|²(u × v) over 12 V.
  const Vec3 num =
      u.squaredNorm() * v.cross(w) + v.squaredNorm() * w.cross(u) + w.squaredNorm() * u.cross(v);
  const double R = vol > 0 ? num.norm() / (12 * vol) : std::numeric_limits<double>::infinity();
  q.radius_edge = min_l2 > 0 ? R / std::sqrt(min_l2) : std::numeric_limits<double>::infinity();
  q.mean_ratio = sum_l2 > 0 ? 12 * std::cbrt(9 * vol * vol) / sum_l2 : 0;
  return q;
}

Edges unique_edges(const Tets& T) {
  std::vector<std::array<Index, 2>> e;
  e.reserve(size_t(6 * T.rows()));
  for (Index t = 0; t < T.rows(); ++t)
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        const Index a = T(t, i), b = T(t, j);
        e.push_back({std::min(a, b), std::max(a, b)});
      }
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end()), e.end());
  Edges E(Index(e.size()), 2);
  for (size_t i = 0; i < e.size(); ++i) E.row(Index(i)) << e[i][0], e[i][1];
  return E;
}

Distribution distribution(std::vector<double> v) {
  Distribution d;
  if (v.empty()) return d;
  std::sort(v.begin(), v.end());
  const auto at = [&v](double q) { return v[size_t(std::lround(q * double(v.size() - 1)))]; };
  d.min = v.front();
  d.max = v.back();
  d.p05 = at(0.05);
  d.p10 = at(0.10);
  d.median = at(0.5);
  d.p90 = at(0.90);
  d.p95 = at(0.95);
  double sum = 0;
  for (double x : v) sum += x;
  d.mean = sum / double(v.size());
  return d;
}

TetStats tet_stats(const TetMesh& mesh, const Edges& edges, const std::vector<double>& edge_target,
                   std::vector<TetQuality>* quality) {
  if (size_t(edges.rows()) != edge_target.size())
    throw InternalError("tet_stats: " + std::to_string(edge_target.size()) + " targets for " +
                        std::to_string(edges.rows()) + " edges");
  TetStats s;
  s.tets = Index(mesh.T.rows());
  s.nodes = Index(mesh.V.rows());
  s.edges = Index(edges.rows());
  std::vector<TetQuality> q(size_t(s.tets));
  std::vector<double> mind(q.size()), maxd(q.size()), re(q.size()), mr(q.size());
  for (Index t = 0; t < s.tets; ++t) {
    const auto& T = mesh.T;
    q[size_t(t)] = tet_quality(mesh.V.row(T(t, 0)), mesh.V.row(T(t, 1)), mesh.V.row(T(t, 2)),
                               mesh.V.row(T(t, 3)));
    const TetQuality& x = q[size_t(t)];
    s.volume += x.volume;
    s.non_positive += x.volume <= 0;
    mind[size_t(t)] = x.min_dihedral_deg;
    maxd[size_t(t)] = x.max_dihedral_deg;
    re[size_t(t)] = x.radius_edge;
    mr[size_t(t)] = x.mean_ratio;
  }
  std::vector<double> ratio(size_t(s.edges));
  Index wide = 0, narrow = 0;
  for (Index e = 0; e < s.edges; ++e) {
    const double len = (mesh.V.row(edges(e, 0)) - mesh.V.row(edges(e, 1))).norm();
    const double r = len / edge_target[size_t(e)];
    ratio[size_t(e)] = r;
    wide += r >= 0.5 && r <= 2;
    narrow += r >= 0.8 && r <= 1.25;
  }
  if (s.edges > 0) {
    s.ratio_within_half_double = double(wide) / double(s.edges);
    s.ratio_within_08_125 = double(narrow) / double(s.edges);
  }
  s.edge_ratio = distribution(std::move(ratio));
  s.min_dihedral_deg = distribution(std::move(mind));
  s.max_dihedral_deg = distribution(std::move(maxd));
  s.radius_edge = distribution(std::move(re));
  s.mean_ratio = distribution(std::move(mr));
  if (quality) *quality = std::move(q);
  return s;
}

}  // namespace octometric::tetmesh
