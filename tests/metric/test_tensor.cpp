// The metric tensor: packed order and conversions, eigendecomposition and sizes, matrix
// log/exp, intersection against a hand-computed case and its invariants, log-Euclidean
// interpolation (no swelling), metric lengths by the trapezoidal rule of Tchon Eq. 6,
// and positive definiteness after every operation on random metrics whose sizes span
// six orders of magnitude.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "core/error.hpp"
#include "metric/tensor.hpp"
#include "random_points.hpp"

using namespace octometric;
using metric::Metric;

namespace {

// ‖A − B‖_F / ‖B‖_F.
double relative_error(const Mat3& A, const Mat3& B) {
  return (A - B).norm() / B.norm();
}
double relative_error(const Metric& A, const Metric& B) {
  return relative_error(A.matrix(), B.matrix());
}

// Uniform on SO(3): a unit quaternion drawn uniformly from the ball, normalised.
Mat3 random_rotation(testing::Random& rng) {
  for (;;) {
    double q[4];
    for (double& c : q) c = rng.uniform(-1, 1);
    const double n = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    if (n > 1e-4 && n <= 1)
      return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  }
}

// Sizes log-uniform in [10^lo, 10^hi], independently per direction.
Vec3 random_sizes(testing::Random& rng, double lo, double hi) {
  Vec3 h;
  for (int k = 0; k < 3; ++k) h[k] = std::pow(10.0, rng.uniform(lo, hi));
  return h;
}

Metric random_metric(testing::Random& rng, double lo, double hi) {
  const Mat3 R = random_rotation(rng);
  return Metric::from_sizes(R, random_sizes(rng, lo, hi));
}

Mat3 rotation_z(double angle) {
  return Eigen::AngleAxisd(angle, Vec3::UnitZ()).toRotationMatrix();
}

// v with its largest-magnitude entry made positive (EigenDecomposition's sign convention).
Vec3 canonical_sign(Vec3 v) {
  Eigen::Index big = 0;
  v.cwiseAbs().maxCoeff(&big);
  return v[big] < 0 ? Vec3(-v) : v;
}

}  // namespace

TEST_CASE("metric tensor: the packed order is (xx, yy, zz, xy, yz, xz)") {
  Mat3 A;
  A << 1, 4, 6,  //
      4, 2, 5,   //
      6, 5, 3;
  const Metric M = Metric::from_matrix(A);
  CHECK(M.m == metric::Packed{1, 2, 3, 4, 5, 6});
  CHECK(M[metric::xy] == 4);
  CHECK(M[metric::yz] == 5);
  CHECK(M[metric::xz] == 6);
  CHECK(M.matrix() == A);  // unpack(pack(A)) == A bit for bit for a symmetric A

  double vtk[6], mmg[6], full[9];
  M.to_vtk6(vtk);
  M.to_mmg6(mmg);
  M.to_tensor9(full);
  CHECK(std::vector<double>(vtk, vtk + 6) == std::vector<double>{1, 2, 3, 4, 5, 6});
  // Medit .sol symmetric tensor: m11 m12 m22 m13 m23 m33.
  CHECK(std::vector<double>(mmg, mmg + 6) == std::vector<double>{1, 4, 2, 6, 5, 3});
  CHECK(std::vector<double>(full, full + 9) == std::vector<double>{1, 4, 6, 4, 2, 5, 6, 5, 3});
  CHECK(Metric::from_vtk6(vtk) == M);
  CHECK(Metric::from_mmg6(mmg) == M);

  // from_matrix keeps the symmetric part of a non-symmetric input.
  Mat3 B = A;
  B(0, 1) = 3;
  B(1, 0) = 5;
  CHECK(Metric::from_matrix(B) == M);

  // quadratic() from the packed entries equals vᵀ A v.
  const Vec3 v(0.3, -1.7, 2.2);
  CHECK(M.quadratic(v) == Approx(v.dot(A * v)).epsilon(1e-15));
  CHECK(M.trace() == 6);
  CHECK(M.determinant() == Approx(A.determinant()).epsilon(1e-14));
}

TEST_CASE("metric tensor: identity_scaled is I / h^2") {
  const Metric M = Metric::identity_scaled(0.25);
  CHECK(M.m == metric::Packed{16, 16, 16, 0, 0, 0});
  CHECK(M.is_spd());
  CHECK((M.sizes() - Vec3::Constant(0.25)).norm() < 1e-15);
  CHECK(M.anisotropy() == Approx(1).epsilon(1e-15));
  CHECK(M.size_along(Vec3(1, 2, -3)) == Approx(0.25).epsilon(1e-15));
  CHECK(M.scaled(4.0) == Metric::identity_scaled(0.125));
}

TEST_CASE("metric tensor: from_sizes -> eigen(), sizes() recover sizes and directions") {
  // Eigenvalues ascending, so sizes descending, index-aligned with the eigenvectors.
  const Mat3 R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const Metric M = Metric::from_sizes(R, 0.5, 7.0, 2.0);
  REQUIRE(M.is_spd());
  const metric::EigenDecomposition e = M.eigen();
  CHECK(e.values[0] == Approx(1 / 49.0).epsilon(1e-12));
  CHECK(e.values[1] == Approx(1 / 4.0).epsilon(1e-12));
  CHECK(e.values[2] == Approx(4.0).epsilon(1e-12));
  const Vec3 h = M.sizes();
  CHECK(h[0] == Approx(7.0).epsilon(1e-12));
  CHECK(h[1] == Approx(2.0).epsilon(1e-12));
  CHECK(h[2] == Approx(0.5).epsilon(1e-12));
  CHECK(M.h_max() == Approx(7.0).epsilon(1e-12));
  CHECK(M.h_min() == Approx(0.5).epsilon(1e-12));
  CHECK(M.anisotropy() == Approx(14.0).epsilon(1e-12));
  // Directions: size 7 along R's column 1, 2 along column 2, 0.5 along column 0.
  CHECK((e.vectors.col(0) - canonical_sign(R.col(1))).norm() < 1e-12);
  CHECK((e.vectors.col(1) - canonical_sign(R.col(2))).norm() < 1e-12);
  CHECK((e.vectors.col(2) - canonical_sign(R.col(0))).norm() < 1e-12);
  CHECK((e.vectors.transpose() * e.vectors - Mat3::Identity()).norm() < 1e-14);
  for (int k = 0; k < 3; ++k) {
    CHECK(M.size_along(R.col(k)) == Approx(Vec3(0.5, 7.0, 2.0)[k]).epsilon(1e-12));
    CHECK(metric::metric_length(M, 3.0 * R.col(k)) ==
          Approx(3.0 / Vec3(0.5, 7.0, 2.0)[k]).epsilon(1e-12));
  }
  CHECK(M.determinant() == Approx(1 / (0.25 * 49 * 4)).epsilon(1e-12));

  // Random rotations and sizes over two orders of magnitude (anisotropy a up to 100):
  // sizes to 1e-12 relative, directions to 1e-10 (the nearest eigenvalues may be close).
  // 1e-12 is near the floor for a = 100: rounding the packed entries (ε λ_max) moves the
  // smallest eigenvalue by ε a² relatively, the largest size by ε a² / 2 ≈ 5.5e-13.
  testing::Random rng(20240601);
  double worst_size = 0;
  for (int i = 0; i < 1000; ++i) {
    const Mat3 Ri = random_rotation(rng);
    const Vec3 hi = random_sizes(rng, -1, 1);
    const Metric Mi = Metric::from_sizes(Ri, hi);
    Vec3 sorted = hi;
    std::sort(sorted.data(), sorted.data() + 3, std::greater<>());
    const Vec3 got = Mi.sizes();
    for (int k = 0; k < 3; ++k) worst_size = std::max(worst_size, std::abs(got[k] / sorted[k] - 1));
    // Each eigenvector is the rotation's column of the same size (when sizes are apart).
    const metric::EigenDecomposition ei = Mi.eigen();
    for (int k = 0; k < 3; ++k) {
      int col = 0;
      for (int c = 0; c < 3; ++c)
        if (std::abs(hi[c] - got[k]) < std::abs(hi[col] - got[k])) col = c;
      double gap = 1e300;
      for (int c = 0; c < 3; ++c)
        if (c != col) gap = std::min(gap, std::abs(1 / (hi[c] * hi[c]) - ei.values[k]));
      if (gap > 1e-3 * ei.values[2])
        CHECK((ei.vectors.col(k) - canonical_sign(Ri.col(col))).norm() < 1e-10);
    }
  }
  CHECK(worst_size < 1e-12);
}

TEST_CASE("metric tensor: log and exp are inverse and act on the eigenvalues") {
  const Mat3 R = Eigen::AngleAxisd(1.1, Vec3(-2, 1, 0.5).normalized()).toRotationMatrix();
  const Metric M = Metric::from_sizes(R, 0.1, 3.0, 1.0);
  // log M = R diag(−2 log h) Rᵀ.
  const Mat3 expected_log =
      R * Vec3(-2 * std::log(0.1), -2 * std::log(3.0), 0).asDiagonal() * R.transpose();
  const Mat3 L = M.log();
  CHECK((L - expected_log).norm() < 1e-13 * expected_log.norm());
  CHECK((L - L.transpose()).norm() == 0);
  CHECK(relative_error(Metric::exp(L), M) < 1e-13);
  CHECK(Metric::exp(M.log_packed()) == Metric::exp(L));
  CHECK(Metric::exp(Mat3::Zero()) == Metric::identity_scaled(1));

  testing::Random rng(77);
  double worst_exp_log = 0, worst_log_exp = 0;
  for (int i = 0; i < 1000; ++i) {
    const Metric Mi = random_metric(rng, -1, 1);
    worst_exp_log = std::max(worst_exp_log, relative_error(Metric::exp(Mi.log()), Mi));
    // A random symmetric S with eigenvalues in [−4.6, 4.6] (sizes 0.1 to 10).
    const Mat3 Ri = random_rotation(rng);
    Vec3 s;
    for (int k = 0; k < 3; ++k) s[k] = rng.uniform(-4.6, 4.6);
    const Mat3 S = Ri * s.asDiagonal() * Ri.transpose();
    const Metric E = Metric::exp(S);
    REQUIRE(E.is_spd());
    worst_log_exp = std::max(worst_log_exp, (E.log() - S).norm() / S.norm());
  }
  CHECK(worst_exp_log < 1e-12);
  CHECK(worst_log_exp < 1e-12);
}

TEST_CASE("metric intersection: a hand-computed non-commuting case") {
  // M1 = diag(1, 1/4, 1): sizes 1, 2, 1 along x, y, z.
  // M2 = R(45° about z) diag(7/8, 3/8, 1/4) Rᵀ = [5/8 1/4 0; 1/4 5/8 0; 0 0 1/4].
  // M1 M2 ≠ M2 M1. z decouples (max(1, 1/4) = 1); in the xy block, with M1^(1/2) =
  // diag(1, 1/2):
  //   S = M1^(−1/2) M2 M1^(−1/2) = diag(1, 2) M2 diag(1, 2) = (1/8) [5 4; 4 20],
  // whose eigenvalues are (25 ± sqrt(15² + 8²)) / 16 = (25 ± 17) / 16 → 21/8 and 1/2,
  // eigenvectors q1 = (1, 4)/√17 and q2 = (4, −1)/√17. (P = M1^(−1/2) Q: p1 ∝ (1, 8),
  // p2 ∝ (4, −2), and indeed p1ᵀ M1 p2 = 4 − 4 = 0, p1ᵀ M2 p2 = 0.)
  //   max(I, S) = (21/8) q1 q1ᵀ + q2 q2ᵀ
  //             = (1/17) [21/8 + 16, 84/8 − 4; 84/8 − 4, 336/8 + 1] = (1/136) [149 52; 52 344],
  //   M = diag(1, 1/2) max(I, S) diag(1, 1/2) = (1/136) [149 26; 26 86].
  // Checks by hand: M − M1 = (13/136) [1 2; 2 4] and M − M2 = (1/136) [64 −8; −8 1] are
  // both positive semi-definite of rank 1: M contains both and touches each along one
  // direction (p2 for M1, p1 for M2).
  const Metric M1 = Metric::from_matrix(Vec3(1, 0.25, 1).asDiagonal().toDenseMatrix());
  const Metric M2 = Metric::from_sizes(rotation_z(std::numbers::pi / 4), std::sqrt(8 / 7.0),
                                       std::sqrt(8 / 3.0), 2.0);
  Mat3 M2_expected;
  M2_expected << 5 / 8.0, 1 / 4.0, 0,  //
      1 / 4.0, 5 / 8.0, 0,             //
      0, 0, 1 / 4.0;
  REQUIRE(relative_error(M2.matrix(), M2_expected) < 1e-15);
  REQUIRE((M1.matrix() * M2.matrix() - M2.matrix() * M1.matrix()).norm() > 0.1);

  Mat3 expected;
  expected << 149 / 136.0, 26 / 136.0, 0,  //
      26 / 136.0, 86 / 136.0, 0,           //
      0, 0, 1;
  const Metric M = metric::intersect(M1, M2);
  CHECK((M.matrix() - expected).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(metric::intersect(M2, M1) == M);
  // Touching directions: p2 = (4, −2, 0) has p2ᵀ M p2 = p2ᵀ M1 p2, p1 = (1, 8, 0) has
  // p1ᵀ M p1 = p1ᵀ M2 p1; z touches M1.
  const Vec3 p1(1, 8, 0), p2(4, -2, 0);
  CHECK(M.quadratic(p2) == Approx(M1.quadratic(p2)).epsilon(1e-12));
  CHECK(M.quadratic(p1) == Approx(M2.quadratic(p1)).epsilon(1e-12));
  CHECK(M.quadratic(Vec3::UnitZ()) == Approx(1.0).epsilon(1e-12));
  CHECK(M.quadratic(p1) > 1.5 * M1.quadratic(p1));
  CHECK(M.quadratic(p2) > 1.5 * M2.quadratic(p2));
}

TEST_CASE("metric intersection: commuting and isotropic metrics") {
  // Same eigenvectors: the larger eigenvalue (smaller size) in each direction.
  const Mat3 R = Eigen::AngleAxisd(0.4, Vec3(1, -1, 2).normalized()).toRotationMatrix();
  const Metric A = Metric::from_sizes(R, 1.0, 0.5, 1 / 3.0);       // eigenvalues 1, 4, 9
  const Metric B = Metric::from_sizes(R, 1 / 3.0, 1.0, 0.5);       // eigenvalues 9, 1, 4
  const Metric AB = Metric::from_sizes(R, 1 / 3.0, 0.5, 1 / 3.0);  // 9, 4, 9
  CHECK(relative_error(metric::intersect(A, B), AB) < 1e-13);

  // Two isotropic metrics: the smaller size wins, exactly in eigenvalue.
  const Metric fine = Metric::identity_scaled(0.2), coarse = Metric::identity_scaled(3.0);
  CHECK(relative_error(metric::intersect(fine, coarse), fine) < 1e-14);
  CHECK(relative_error(metric::intersect(coarse, fine), fine) < 1e-14);

  // A metric containing the other is the intersection.
  CHECK(relative_error(metric::intersect(A, A.scaled(1.5)), A.scaled(1.5)) < 1e-13);
  CHECK(relative_error(metric::intersect(A, fine), fine) < 1e-13);  // fine ≥ A (h 0.2 < 1/3)
}

TEST_CASE("metric intersection: idempotent, commutative, contains both") {
  testing::Random rng(4242);
  double worst_near = 0, worst_containment = 0;
  for (int i = 0; i < 1000; ++i) {
    const Metric M1 = random_metric(rng, -1, 1), M2 = random_metric(rng, -1, 1);
    // intersect(M, M) = M bit for bit; a nearly equal one through the general path.
    CHECK(metric::intersect(M1, M1) == M1);
    const Metric bigger = M1.scaled(1 + 0x1.0p-30);
    worst_near = std::max(worst_near, relative_error(metric::intersect(M1, bigger), bigger));
    // Commutative bit for bit.
    const Metric M = metric::intersect(M1, M2);
    CHECK(metric::intersect(M2, M1) == M);
    REQUIRE(M.is_spd());
    // Contains both: vᵀ M v ≥ max(vᵀ M1 v, vᵀ M2 v) for random v (and along the
    // principal directions of both).
    std::vector<Vec3> vs;
    for (int k = 0; k < 20; ++k) vs.push_back(rng.direction());
    const auto e1 = M1.eigen(), e2 = M2.eigen();
    for (int k = 0; k < 3; ++k) vs.push_back(e1.vectors.col(k)), vs.push_back(e2.vectors.col(k));
    for (const Vec3& v : vs) {
      const double lower = std::max(M1.quadratic(v), M2.quadratic(v));
      worst_containment = std::max(worst_containment, 1 - M.quadratic(v) / lower);
    }
    // And no more than needed: M ≤ M1 + M2 (in the reduced basis, max(1, σ) ≤ 1 + σ).
    const Vec3 slack = Metric::from_matrix(M1.matrix() + M2.matrix() - M.matrix()).eigen().values;
    CHECK(slack[0] > -1e-12 * (M1.matrix() + M2.matrix()).norm());
  }
  CHECK(worst_near < 1e-12);
  CHECK(worst_containment < 1e-12);
}

TEST_CASE("log-Euclidean interpolation: commuting metrics give geometric means") {
  const Mat3 R = Eigen::AngleAxisd(2.0, Vec3(0.3, 0.9, -0.1).normalized()).toRotationMatrix();
  const Vec3 l1(1, 4, 100), l2(9, 1, 0.01);  // eigenvalues along R's columns
  const Metric ms[2] = {Metric::from_matrix(R * l1.asDiagonal() * R.transpose()),
                        Metric::from_matrix(R * l2.asDiagonal() * R.transpose())};
  for (const double t : {0.0, 0.25, 0.5, 0.9, 1.0}) {
    const double w[2] = {1 - t, t};
    const Metric M = metric::interpolate_log_euclidean(ms, w, 2);
    Vec3 l;
    for (int k = 0; k < 3; ++k) l[k] = std::pow(l1[k], 1 - t) * std::pow(l2[k], t);
    CHECK(relative_error(M.matrix(), R * l.asDiagonal() * R.transpose()) < 1e-13);
  }
  // The midpoint: eigenvalues sqrt(λ μ) = (3, 2, 1); sizes the geometric mean of sizes.
  const double half[2] = {0.5, 0.5};
  const Metric mid = metric::interpolate_log_euclidean(ms, half, 2);
  CHECK(relative_error(mid.matrix(), R * Vec3(3, 2, 1).asDiagonal() * R.transpose()) < 1e-13);
  const Metric iso[2] = {Metric::identity_scaled(0.1), Metric::identity_scaled(10)};
  CHECK(relative_error(metric::interpolate_log_euclidean(iso, half, 2),
                       Metric::identity_scaled(1)) < 1e-14);
  // One metric, or several equal ones with weights summing to 1: the metric itself.
  const double one = 1, thirds[3] = {0.2, 0.5, 0.3};
  const Metric same[3] = {ms[0], ms[0], ms[0]};
  CHECK(relative_error(metric::interpolate_log_euclidean(ms, &one, 1), ms[0]) < 1e-13);
  CHECK(relative_error(metric::interpolate_log_euclidean(same, thirds, 3), ms[0]) < 1e-13);
}

TEST_CASE("log-Euclidean interpolation: no swelling, unlike the Euclidean mean") {
  // Two thin ellipsoids crossing at 90° (non-commuting): sizes (0.01, 1, 1) along x and
  // along y. det of the log-Euclidean midpoint = sqrt(det M1 det M2) (= 10⁴ here); the
  // Euclidean mean (M1 + M2) / 2 has det (10⁴ + 1)² / 4 · 1 ≈ 2.5·10⁷: its unit ball is
  // 50 times smaller in volume than either input's (it over-refines).
  const Metric M1 = Metric::from_sizes(Mat3::Identity(), 0.01, 1, 1);
  const Metric M2 = Metric::from_sizes(rotation_z(std::numbers::pi / 2), 0.01, 1, 1);
  const Metric ms[2] = {M1, M2};
  const double half[2] = {0.5, 0.5};
  const Metric mid = metric::interpolate_log_euclidean(ms, half, 2);
  const double geometric = std::sqrt(M1.determinant() * M2.determinant());
  CHECK(geometric == Approx(1e4).epsilon(1e-12));
  CHECK(mid.determinant() == Approx(geometric).epsilon(1e-12));
  const double euclidean = (0.5 * (M1.matrix() + M2.matrix())).determinant();
  CHECK(euclidean == Approx(0.25 * (1e4 + 1) * (1e4 + 1)).epsilon(1e-12));
  CHECK(euclidean > 2000 * mid.determinant());

  // The determinant identity holds for random non-commuting triples too, and the
  // Euclidean mean never has a smaller determinant (log det is concave).
  testing::Random rng(99);
  for (int i = 0; i < 1000; ++i) {
    const Metric three[3] = {random_metric(rng, -1, 1), random_metric(rng, -1, 1),
                             random_metric(rng, -1, 1)};
    double w[3] = {rng.uniform(), rng.uniform(), rng.uniform()};
    const double sum = w[0] + w[1] + w[2];
    for (double& x : w) x /= sum;
    const Metric M = metric::interpolate_log_euclidean(three, w, 3);
    double log_det = 0;
    Mat3 mean = Mat3::Zero();
    for (int k = 0; k < 3; ++k) {
      log_det += w[k] * std::log(three[k].determinant());
      mean += w[k] * three[k].matrix();
    }
    CHECK(std::log(M.determinant()) == Approx(log_det).margin(1e-11));
    CHECK(std::log(mean.determinant()) >= log_det - 1e-12);
  }
}

TEST_CASE("metric length: uniform metrics and the trapezoidal rule of Eq. 6") {
  const Vec3 a(0.5, -1, 2), b(3.5, 3, 2);  // |b − a| = 5
  // Uniform I / h²: |b − a| / h.
  for (const double h : {1e-3, 0.4, 1.0, 250.0}) {
    const Metric M = Metric::identity_scaled(h);
    CHECK(metric::metric_length(M, M, a, b) == Approx(5 / h).epsilon(1e-14));
    CHECK(metric::metric_length(M, b - a) == Approx(5 / h).epsilon(1e-14));
  }
  // Two isotropic ends: (|e|/h_a + |e|/h_b) / 2.
  const Metric Ma = Metric::identity_scaled(0.5), Mb = Metric::identity_scaled(2.0);
  CHECK(metric::metric_length(Ma, Mb, a, b) == Approx(0.5 * (5 / 0.5 + 5 / 2.0)).epsilon(1e-14));
  CHECK(metric::metric_length(Mb, Ma, a, b) == metric::metric_length(Ma, Mb, a, b));
  // Two anisotropic ends: M_a = diag(4, 1, 1), M_b = diag(1, 9, 1), e = (1, 1, 0):
  // eᵀ M_a e = 5, eᵀ M_b e = 10, l = (√5 + √10) / 2.
  const Metric Da = Metric::from_matrix(Vec3(4, 1, 1).asDiagonal().toDenseMatrix());
  const Metric Db = Metric::from_matrix(Vec3(1, 9, 1).asDiagonal().toDenseMatrix());
  const Vec3 p(1, 2, 3);
  CHECK(metric::metric_length(Da, Db, p, Vec3(p + Vec3(1, 1, 0))) ==
        Approx(0.5 * (std::sqrt(5.0) + std::sqrt(10.0))).epsilon(1e-14));
  // Reversing the segment swaps the ends: same length.
  CHECK(metric::metric_length(Db, Da, Vec3(p + Vec3(1, 1, 0)), p) ==
        Approx(metric::metric_length(Da, Db, p, Vec3(p + Vec3(1, 1, 0)))).epsilon(1e-15));

  // Composite rule on a field with h varying linearly from h_a to h_b along ab:
  // the exact Eq. 6 is ∫ |e| / h(t) dt = |e| ln(h_b / h_a) / (h_b − h_a).
  const double ha = 0.5, hb = 2.0;
  auto field = [&](const Vec3& x) {
    const double t = (x - a).norm() / 5;
    return Metric::identity_scaled(ha + t * (hb - ha));
  };
  const double exact = 5 * std::log(hb / ha) / (hb - ha);
  CHECK(metric::metric_length_trapezoid(field, a, b, 1) == metric::metric_length(Ma, Mb, a, b));
  const double e10 = metric::metric_length_trapezoid(field, a, b, 10) - exact;
  const double e20 = metric::metric_length_trapezoid(field, a, b, 20) - exact;
  CHECK(e10 > 0);  // the integrand 1/h(t) is convex: the trapezoidal rule overestimates
  CHECK(e10 / e20 == Approx(4).epsilon(0.02));  // second order
  CHECK(metric::metric_length_trapezoid(field, a, b, 1000) == Approx(exact).epsilon(1e-6));
}

TEST_CASE("metric tensor: SPD after every operation, sizes from 1e-3 to 1e3") {
  // 1000 random metrics, each size log-uniform in [1e-3, 1e3] (anisotropy up to 1e6,
  // eigenvalues over 12 decades). Tolerances are normwise (ε‖M‖ scale): the small
  // eigenvalues of such a matrix are not defined better than that by its entries.
  testing::Random rng(31337);
  const int n = 1000;
  std::vector<Metric> ms;
  std::vector<Vec3> hs;
  for (int i = 0; i < n; ++i) {
    const Mat3 R = random_rotation(rng);
    const Vec3 h = random_sizes(rng, -3, 3);
    ms.push_back(Metric::from_sizes(R, h));
    hs.push_back(h);
  }
  double worst_exp_log = 0, worst_containment = 0, worst_sizes = 0;
  int not_spd = 0;
  for (int i = 0; i < n; ++i) {
    const Metric& M = ms[size_t(i)];
    const Metric& N = ms[size_t((i + 1) % n)];
    const Metric& P = ms[size_t((i + 2) % n)];
    not_spd += !M.is_spd();
    not_spd += !M.scaled(1e-3).is_spd();
    // Largest size: the smallest eigenvalue, relative accuracy ~ ε · anisotropy².
    const Vec3 got = M.sizes();
    const double h_lo = hs[size_t(i)].minCoeff(), h_hi = hs[size_t(i)].maxCoeff();
    worst_sizes = std::max(worst_sizes, std::abs(got[2] / h_lo - 1));
    CHECK(std::abs(got[0] / h_hi - 1) < 1e-15 * std::pow(h_hi / h_lo, 2) + 1e-13);

    const Metric E = Metric::exp(M.log());
    not_spd += !E.is_spd();
    worst_exp_log = std::max(worst_exp_log, relative_error(E, M));

    const Metric I = metric::intersect(M, N);
    not_spd += !I.is_spd();
    CHECK(metric::intersect(N, M) == I);
    const double scale = M.matrix().norm() + N.matrix().norm();
    for (int k = 0; k < 10; ++k) {
      const Vec3 v = rng.direction();
      const double lower = std::max(M.quadratic(v), N.quadratic(v));
      worst_containment = std::max(worst_containment, (lower - I.quadratic(v)) / scale);
    }
    // Sizes of the intersection: no larger than either input's largest size (each h_max
    // known to ~ε a², a the anisotropy).
    const double a2 = std::pow(std::max({M.anisotropy(), N.anisotropy(), P.anisotropy()}), 2);
    const double size_tolerance = 1e-15 * a2 + 1e-13;
    CHECK(I.h_max() <= std::min(M.h_max(), N.h_max()) * (1 + size_tolerance));

    const Metric three[3] = {M, N, P};
    double w[3] = {rng.uniform(), rng.uniform(), rng.uniform()};
    const double sum = w[0] + w[1] + w[2];
    for (double& x : w) x /= sum;
    const Metric L = metric::interpolate_log_euclidean(three, w, 3);
    not_spd += !L.is_spd();
    // Log-Euclidean sizes stay within the inputs' range.
    const double lo = std::min({M.h_min(), N.h_min(), P.h_min()});
    const double hi = std::max({M.h_max(), N.h_max(), P.h_max()});
    CHECK(L.h_min() >= lo * (1 - size_tolerance));
    CHECK(L.h_max() <= hi * (1 + size_tolerance));
  }
  CHECK(not_spd == 0);
  CHECK(worst_exp_log < 1e-13);
  CHECK(worst_containment < 1e-13);
  CHECK(worst_sizes < 1e-13);
}

TEST_CASE("metric tensor: non-SPD input is detected and rejected") {
  const Metric zero{};
  const Metric indefinite = Metric::from_matrix(Vec3(1, -1e-9, 1).asDiagonal().toDenseMatrix());
  Metric nan = Metric::identity_scaled(1);
  nan.m[metric::xy] = std::nan("");
  Metric inf = Metric::identity_scaled(1);
  inf.m[metric::zz] = std::numeric_limits<double>::infinity();
  for (const Metric& bad : {zero, indefinite, nan, inf}) {
    CHECK_FALSE(bad.is_spd());
    CHECK_THROWS_AS(bad.log(), NumericalFailure);
    CHECK_THROWS_AS(metric::intersect(bad, Metric::identity_scaled(1)), NumericalFailure);
    CHECK_THROWS_AS(metric::intersect(Metric::identity_scaled(1), bad), NumericalFailure);
    const Metric pair[2] = {Metric::identity_scaled(1), bad};
    const double half[2] = {0.5, 0.5};
    CHECK_THROWS_AS(metric::interpolate_log_euclidean(pair, half, 2), NumericalFailure);
  }
  CHECK_FALSE(Metric::exp(Mat3::Identity() * 800).is_spd());  // exp overflows
}
