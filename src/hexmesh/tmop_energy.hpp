#pragma once
// The per-sample energy of hex_optimize.hpp: Knupp's shape metric plus an inverse-symmetric
// size metric of a target-matrix T (TMOP: Knupp 2012; Dobrev et al. 2019), with det T
// replaced by Escobar et al.'s (2003) regularised determinant so that inverted samples
// have a finite energy while untangling.
#include "core/types.hpp"

namespace octometric::hexmesh {

/// h_δ(σ) and its slope.
struct RegularisedDet {
  double value = 0;  ///< h_δ(σ) = (σ + sqrt(σ² + 4δ²))/2 > 0 for δ > 0; max(σ, 0) for δ = 0
  double slope = 0;  ///< h_δ'(σ) = h_δ / sqrt(σ² + 4δ²)
};
/// Escobar et al.'s regularised determinant, for σ < 0 as 2δ²/(r − σ) (no cancellation).
RegularisedDet regularised_det(double sigma, double delta);

/// μ(T) = |T|²_F / (3 h^(2/3)) − 1 + size_weight · ((h + 1/h)/2 − 1), h = h_δ(det T): ≥ 0
/// for δ = 0, 0 iff T is a rotation; +∞ where h = 0 (δ = 0 and det T ≤ 0). With
/// `gradient`, also ∂μ/∂T = 2T / (3 h^(2/3)) + (∂μ/∂h) h_δ'(det T) cof T (left unset at +∞).
double tmop_energy(const Mat3& t, double delta, double size_weight, Mat3* gradient);

/// μ of one sample as a function of one corner x of the mesh, with its derivatives.
struct CornerEnergy {
  double value = 0;  ///< μ(T); +∞ outside the domain (then the derivatives are unset)
  Vec3 gradient;     ///< ∂μ/∂x
  Mat3 hessian;      ///< ∂²μ/∂x²
};

/// μ(T) for T = W⁻¹ (x bᵀ) + C, exactly: with f = |T|², σ = det T (affine in x: a rank-one
/// change of T), h = h_δ(σ), φ(f, h) = f h^(−2/3)/3 + size_weight (h + 1/h)/2,
///     ∂μ/∂x = φ_f ∇f + φ_h h' ∇σ,   ∇f = 2 W⁻ᵀ T b,   ∇σ = W⁻ᵀ (cof T) b,
///     ∂²μ/∂x² = 2 φ_f |b|² W⁻ᵀW⁻¹ + (φ_h h'' + φ_hh h'²) ∇σ∇σᵀ + φ_fh h' (∇f∇σᵀ + ∇σ∇fᵀ).
CornerEnergy tmop_corner_energy(const Mat3& t, const Mat3& w_inv, const Vec3& b, double delta,
                                double size_weight);

}  // namespace octometric::hexmesh
