#pragma once
// The metric tensor: a symmetric positive-definite 3×3 matrix M whose unit ball
// {v : vᵀ M v ≤ 1} is the ellipsoid of the wanted element sizes, M = R diag(h_i⁻²) Rᵀ
// with R's columns the principal directions (Tchon §4.1, Eq. 1). Metric lengths (Tchon
// Eq. 6), intersection by simultaneous reduction (Frey & George, "Mesh Generation",
// ch. 10; Alauzet, "Size gradation control of anisotropic meshes", Finite Elem. Anal.
// Des. 46, 2010) and log-Euclidean interpolation (Arsigny, Fillard, Pennec & Ayache,
// SIAM J. Matrix Anal. Appl. 29(1), 2007).
//
// THE packed order, used by every field of metrics in the project (one Metric = 6
// doubles, 48 bytes, no padding, so std::vector<Metric> is a flat #cells by 6 array):
//
//     m = (xx, yy, zz, xy, yz, xz)        indices 0..5, see enum Component
//
// This is VTK/ParaView's order for 6-component symmetric tensors (XX, YY, ZZ, XY, YZ,
// XZ), so to_vtk6 is a plain copy. Other orders are reached only through the named
// conversions below: to_mmg6 (Medit .sol files read by MMG: m11 m12 m22 m13 m23 m33)
// and to_tensor9 (row-major 3×3, ParaView's 9-component "Tensors").
//
// Accuracy: a packed metric of anisotropy a = h_max / h_min has eigenvalues spread over
// a², and its entries carry rounding of ε·λ_max; so the smallest eigenvalue (the largest
// size) is only defined to about ε·a² relative, whatever the algorithm. Everything below
// is accurate normwise, ‖error‖ ≲ c·ε·‖M‖ (intersection: ε·a·‖M‖, see there), and
// preserves positive definiteness for a² ≪ 1/ε (a ≲ 10⁶: sizes from 10⁻³ to 10³ in one
// metric are fine, and are what the tests use).
#include <array>
#include <cmath>

#include "core/types.hpp"

namespace octometric::metric {

/// Position of each component in Metric::m (the packed order above).
enum Component : int { xx = 0, yy = 1, zz = 2, xy = 3, yz = 4, xz = 5 };

/// A symmetric 3×3 matrix in the packed order (a metric, or the logarithm of one).
using Packed = std::array<double, 6>;

/// Symmetric part (A + Aᵀ) / 2 of A, packed.
Packed pack(const Mat3& A);
/// The full symmetric matrix of a packed one.
Mat3 unpack(const Packed& p);

/// M = V diag(values) Vᵀ.
struct EigenDecomposition {
  Vec3 values;   ///< ascending: values[0] ≤ values[1] ≤ values[2]
  Mat3 vectors;  ///< orthonormal columns; each column's largest-magnitude entry is > 0
};

struct Metric {
  Packed m{};  ///< zero-initialised: not a metric until set (is_spd() is false)

  /// (A + Aᵀ) / 2. No check: call is_spd() where the input is not known to be SPD.
  static Metric from_matrix(const Mat3& A);
  /// I / h², isotropic size h > 0.
  static Metric identity_scaled(double h);
  /// R diag(h1⁻², h2⁻², h3⁻²) Rᵀ: size h_k along column k of R (R orthonormal, any
  /// handedness; the h_k in any order, each > 0).
  static Metric from_sizes(const Mat3& R, double h1, double h2, double h3);
  static Metric from_sizes(const Mat3& R, const Vec3& h) { return from_sizes(R, h[0], h[1], h[2]); }
  /// Matrix exponential of a symmetric matrix (its symmetric part), via its
  /// eigendecomposition: SPD in exact arithmetic; in doubles, as long as exp neither
  /// underflows nor overflows (eigenvalues within about (−745, 709)) and the spread of
  /// S's eigenvalues stays well below ln(1/ε) ≈ 36. is_spd() tells.
  static Metric exp(const Mat3& S);
  static Metric exp(const Packed& S) { return exp(unpack(S)); }

  /// From / to 6 doubles in VTK order (xx, yy, zz, xy, yz, xz): the packed order itself.
  static Metric from_vtk6(const double* c);
  void to_vtk6(double* out) const;
  /// From / to 6 doubles in the order of a Medit .sol file's symmetric tensor (type 3),
  /// which MMG reads: m11 m12 m22 m13 m23 m33 = (xx, xy, yy, xz, yz, zz). (MMG's C API,
  /// MMG3D_Set_tensorSol, takes m11 m12 m13 m22 m23 m33 instead: not this order.)
  static Metric from_mmg6(const double* c);
  void to_mmg6(double* out) const;
  /// 9 doubles, the full matrix row-major (= column-major: it is symmetric).
  void to_tensor9(double* out) const;

  /// The full symmetric matrix.
  Mat3 matrix() const { return unpack(m); }
  double operator[](Component c) const { return m[c]; }

  /// vᵀ M v, straight from the packed entries (no 3×3 matrix formed).
  double quadratic(const Vec3& v) const {
    return m[xx] * v[0] * v[0] + m[yy] * v[1] * v[1] + m[zz] * v[2] * v[2] +
           2 * (m[xy] * v[0] * v[1] + m[yz] * v[1] * v[2] + m[xz] * v[0] * v[2]);
  }
  /// Size of the metric along direction v ≠ 0: |v| / sqrt(vᵀ M v) (= h along an
  /// eigenvector, between h_min and h_max otherwise).
  double size_along(const Vec3& v) const;
  double determinant() const;
  double trace() const { return m[xx] + m[yy] + m[zz]; }
  /// s · M (s > 0): sizes scale by 1 / sqrt(s). For sizes × c use scaled(1 / c²).
  Metric scaled(double s) const;

  /// Eigenvalues ascending and orthonormal eigenvectors (Eigen's SelfAdjointEigenSolver,
  /// deterministic; the sign of each vector fixed as documented in EigenDecomposition).
  EigenDecomposition eigen() const;
  /// h_k = λ_k^(−1/2) with λ = eigen().values, so sizes()[k] goes with
  /// eigen().vectors.col(k) and the sizes are DEScending: h_max first, h_min last.
  /// Meaningful only if is_spd() (a λ ≤ 0 gives inf or NaN).
  Vec3 sizes() const;
  double h_min() const { return sizes()[2]; }
  double h_max() const { return sizes()[0]; }
  /// h_max / h_min = sqrt(λ_max / λ_min) ≥ 1; meaningful only if is_spd().
  double anisotropy() const;
  /// Every entry finite and every eigenvalue finite and > 0.
  bool is_spd() const;

  /// Matrix logarithm (symmetric, not SPD in general: eigenvalues log λ_k).
  /// Throws NumericalFailure if the metric is not SPD.
  Mat3 log() const;
  Packed log_packed() const { return pack(log()); }

  bool operator==(const Metric&) const = default;
};
static_assert(sizeof(Metric) == 6 * sizeof(double), "Metric must be 6 packed doubles");

/// Metric intersection by simultaneous reduction (Frey & George; Alauzet): with P the
/// eigenvectors of N = M1⁻¹ M2 (a basis orthogonal for both M1 and M2),
///   μ_i = max(p_iᵀ M1 p_i, p_iᵀ M2 p_i),   M = P⁻ᵀ diag(μ) P⁻¹,
/// the largest ellipsoid inside both unit balls' intersection that the basis P allows;
/// vᵀ M v ≥ max(vᵀ M1 v, vᵀ M2 v) for every v, equality along the p_i.
/// Computed in the equivalent symmetric form (no non-symmetric eigenproblem):
///   M = M1^(1/2) max(I, S) M1^(1/2),   S = M1^(−1/2) M2 M1^(−1/2),
/// max(I, S) = Q diag(max(1, σ_i)) Qᵀ for S = Q diag(σ) Qᵀ (then P = M1^(−1/2) Q), with
/// M1^(±1/2) taken in M1's eigenbasis. The reference M1 is the better-conditioned of the
/// two (smaller λ_max/λ_min; ties broken by the packed entries), which keeps the error
/// normwise small and makes intersect(a, b) and intersect(b, a) bit-identical.
/// Properties: symmetric, SPD, intersect(M, M) = M (bit for bit: equal inputs return
/// M1), isotropic I/a² and I/b² give I/min(a, b)². Accuracy: the operation itself
/// amplifies input rounding by up to sqrt(λ_max/λ_min) of the reference (a rounding of
/// ε‖M‖ in nearly equal inputs can tip max(1, σ) either way, and it comes back scaled by
/// M1^(1/2)), so expect ‖error‖ ≲ ε·a·‖M‖ for anisotropy a. Three 3×3 eigensolves.
/// Throws NumericalFailure if an input is not SPD.
Metric intersect(const Metric& M1, const Metric& M2);

/// Log-Euclidean weighted mean exp(Σ_i w_i log M_i) (Arsigny et al. 2007), n ≥ 1.
/// The weights should sum to 1 for a mean (not checked; any finite weights give an SPD
/// result). No swelling: det = Π det(M_i)^(w_i). Throws NumericalFailure if a metric
/// is not SPD.
Metric interpolate_log_euclidean(const Metric* ms, const double* weights, int n);

/// Length of vector v in metric M: sqrt(vᵀ M v).
inline double metric_length(const Metric& M, const Vec3& v) {
  return std::sqrt(M.quadratic(v));
}

/// Length of segment ab in a metric varying along it, Tchon Eq. 6,
///   l^M_ab = ∫₀¹ sqrt((b − a)ᵀ M(a + t (b − a)) (b − a)) dt,
/// by the simple trapezoidal rule ("integrated numerically using a simple trapezoidal
/// rule"): the integrand at the two ends, M_a at a and M_b at b,
///   l ≈ (sqrt(eᵀ M_a e) + sqrt(eᵀ M_b e)) / 2,   e = b − a.
/// Exact when M is constant along ab. For M between the ends use metric_length_trapezoid.
inline double metric_length(const Metric& M_a, const Metric& M_b, const Vec3& a, const Vec3& b) {
  const Vec3 e = b - a;
  return 0.5 * (metric_length(M_a, e) + metric_length(M_b, e));
}

/// Eq. 6 by the composite trapezoidal rule on `intervals` ≥ 1 equal pieces, with the
/// metric sampled by `metric_at(x)` (any callable Vec3 → Metric, e.g. a MetricField
/// query) at a + (k / intervals)(b − a), k = 0..intervals. intervals = 1 is the
/// two-end rule above; the error falls as intervals⁻² for a smooth field.
template <class MetricAt>
double metric_length_trapezoid(const MetricAt& metric_at, const Vec3& a, const Vec3& b,
                               int intervals) {
  const Vec3 e = b - a;
  double sum = 0;
  for (int k = 0; k <= intervals; ++k) {
    const Vec3 x = k == intervals ? b : Vec3(a + (double(k) / intervals) * e);
    const double f = metric_length(metric_at(x), e);
    sum += (k == 0 || k == intervals) ? 0.5 * f : f;
  }
  return sum / intervals;
}

}  // namespace octometric::metric
