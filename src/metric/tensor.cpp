#include "metric/tensor.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>
#include <string>

#include "core/assert.hpp"
#include "core/error.hpp"

namespace octometric::metric {
namespace {

// Eigen's iterative solver (tridiagonalisation + implicit QL) rather than its closed
// form computeDirect: the closed form loses the small eigenvalues of strongly
// anisotropic metrics (cancellation in the cubic's coefficients).
EigenDecomposition symmetric_eigen(const Mat3& A) {
  const Eigen::SelfAdjointEigenSolver<Mat3> solver(A, Eigen::ComputeEigenvectors);
  EigenDecomposition d{solver.eigenvalues(), solver.eigenvectors()};
  for (int k = 0; k < 3; ++k) {
    Eigen::Index big = 0;
    d.vectors.col(k).cwiseAbs().maxCoeff(&big);
    if (d.vectors(big, k) < 0) d.vectors.col(k) = -d.vectors.col(k);
  }
  return d;
}

// V diag(d) Vᵀ, packed (symmetric by construction: entry (i, j) is Σ_k d_k V_ik V_jk).
Packed assemble(const Mat3& V, const Vec3& d) {
  Packed p;
  auto entry = [&](int i, int j) {
    return d[0] * V(i, 0) * V(j, 0) + d[1] * V(i, 1) * V(j, 1) + d[2] * V(i, 2) * V(j, 2);
  };
  p[xx] = entry(0, 0);
  p[yy] = entry(1, 1);
  p[zz] = entry(2, 2);
  p[xy] = entry(0, 1);
  p[yz] = entry(1, 2);
  p[xz] = entry(0, 2);
  return p;
}

bool positive_finite(const Vec3& values) {
  return values.allFinite() && (values.array() > 0).all();
}

[[noreturn]] void not_spd(const char* where, const Metric& M) {
  std::ostringstream s;
  s.precision(17);
  s << where << ": metric is not symmetric positive definite (packed xx yy zz xy yz xz =";
  for (const double c : M.m) s << ' ' << c;
  s << ')';
  throw NumericalFailure(s.str());
}

// Eigendecomposition of an input that must be SPD.
EigenDecomposition spd_eigen(const char* where, const Metric& M) {
  if (!unpack(M.m).allFinite()) not_spd(where, M);
  EigenDecomposition d = M.eigen();
  if (!positive_finite(d.values)) not_spd(where, M);
  return d;
}

}  // namespace

Packed pack(const Mat3& A) {
  Packed p;
  p[xx] = A(0, 0);
  p[yy] = A(1, 1);
  p[zz] = A(2, 2);
  p[xy] = 0.5 * (A(0, 1) + A(1, 0));
  p[yz] = 0.5 * (A(1, 2) + A(2, 1));
  p[xz] = 0.5 * (A(0, 2) + A(2, 0));
  return p;
}

Mat3 unpack(const Packed& p) {
  Mat3 A;
  A << p[xx], p[xy], p[xz],  //
      p[xy], p[yy], p[yz],   //
      p[xz], p[yz], p[zz];
  return A;
}

Metric Metric::from_matrix(const Mat3& A) {
  return Metric{pack(A)};
}

Metric Metric::identity_scaled(double h) {
  const double l = 1 / (h * h);
  return Metric{{l, l, l, 0, 0, 0}};
}

Metric Metric::from_sizes(const Mat3& R, double h1, double h2, double h3) {
  return Metric{assemble(R, Vec3(1 / (h1 * h1), 1 / (h2 * h2), 1 / (h3 * h3)))};
}

Metric Metric::exp(const Mat3& S) {
  const EigenDecomposition d = symmetric_eigen(unpack(pack(S)));
  return Metric{assemble(d.vectors, d.values.array().exp().matrix())};
}

Metric Metric::from_vtk6(const double* c) {
  return Metric{{c[0], c[1], c[2], c[3], c[4], c[5]}};
}

void Metric::to_vtk6(double* out) const {
  for (int k = 0; k < 6; ++k) out[k] = m[size_t(k)];
}

Metric Metric::from_mmg6(const double* c) {
  Metric M;
  M.m[xx] = c[0];
  M.m[xy] = c[1];
  M.m[yy] = c[2];
  M.m[xz] = c[3];
  M.m[yz] = c[4];
  M.m[zz] = c[5];
  return M;
}

void Metric::to_mmg6(double* out) const {
  out[0] = m[xx];
  out[1] = m[xy];
  out[2] = m[yy];
  out[3] = m[xz];
  out[4] = m[yz];
  out[5] = m[zz];
}

void Metric::to_tensor9(double* out) const {
  const double full[9] = {m[xx], m[xy], m[xz], m[xy], m[yy], m[yz], m[xz], m[yz], m[zz]};
  for (int k = 0; k < 9; ++k) out[k] = full[k];
}

double Metric::size_along(const Vec3& v) const {
  return v.norm() / std::sqrt(quadratic(v));
}

double Metric::determinant() const {
  return matrix().determinant();
}

Metric Metric::scaled(double s) const {
  Metric M = *this;
  for (double& c : M.m) c *= s;
  return M;
}

EigenDecomposition Metric::eigen() const {
  return symmetric_eigen(matrix());
}

Vec3 Metric::sizes() const {
  const Vec3 l = eigen().values;
  return Vec3(1 / std::sqrt(l[0]), 1 / std::sqrt(l[1]), 1 / std::sqrt(l[2]));
}

double Metric::anisotropy() const {
  const Vec3 l = eigen().values;
  return std::sqrt(l[2] / l[0]);
}

bool Metric::is_spd() const {
  for (const double c : m)
    if (!std::isfinite(c)) return false;
  return positive_finite(eigen().values);
}

Mat3 Metric::log() const {
  const EigenDecomposition d = spd_eigen("metric log", *this);
  return unpack(assemble(d.vectors, d.values.array().log().matrix()));
}

Metric intersect(const Metric& M1, const Metric& M2) {
  const EigenDecomposition d1 = spd_eigen("metric intersection", M1);
  // Exact for equal inputs: the general path below returns M only to ~ε·sqrt(λ_max/λ_min)
  // (the problem's own conditioning), and equal neighbours are common in a field.
  if (M1 == M2) return M1;
  const EigenDecomposition d2 = spd_eigen("metric intersection", M2);
  // Reference: the better-conditioned metric (its square roots amplify rounding least).
  const double c1 = d1.values[2] / d1.values[0], c2 = d2.values[2] / d2.values[0];
  const bool first = c1 < c2 || (c1 == c2 && !(M2.m < M1.m));
  const EigenDecomposition& ref = first ? d1 : d2;
  const EigenDecomposition& other = first ? d2 : d1;

  // In the reference's eigenbasis U (M_ref = U D Uᵀ): S = D^(−1/2) Uᵀ M_other U D^(−1/2)
  // = G Gᵀ with G = D^(−1/2) Uᵀ V Λ^(1/2), M_other = V Λ Vᵀ. Forming S as a Gram matrix
  // rather than from Uᵀ M_other U measured several times more accurate on strongly
  // anisotropic pairs (and S's small eigenvalues cannot come out far below 0).
  const Vec3 root = ref.values.cwiseSqrt();
  const Mat3 G = root.cwiseInverse().asDiagonal() * (ref.vectors.transpose() * other.vectors) *
                 other.values.cwiseSqrt().asDiagonal();
  const EigenDecomposition s = symmetric_eigen(G * G.transpose());
  // max(I, S), back to world coordinates: M = U D^(1/2) Q diag(max(1, σ)) Qᵀ D^(1/2) Uᵀ
  // = W diag(max(1, σ)) Wᵀ with W = U D^(1/2) Q.
  const Mat3 W = ref.vectors * root.asDiagonal() * s.vectors;
  return Metric{assemble(W, s.values.cwiseMax(1.0))};
}

Metric interpolate_log_euclidean(const Metric* ms, const double* weights, int n) {
  OM_ASSERT(n >= 1, "log-Euclidean interpolation needs at least one metric");
  Mat3 sum = Mat3::Zero();
  for (int i = 0; i < n; ++i) sum += weights[i] * ms[i].log();
  return Metric::exp(sum);
}

}  // namespace octometric::metric
