#pragma once
/// \file
/// Internal helpers of the target module (not installed): the closed-form arc factor of the
/// Dubins car, Gauss–Legendre rules, and certified Chebyshev interpolation written in Bernstein
/// form.

#include <Eigen/Core>
#include <functional>
#include <vector>

namespace vigil::target::detail {

/// sin(z)/z, continuous at 0 (Taylor series below |z| = 1e-4, truncation error < 1e-18).
double sinc(double z);

/// The complex number (e^{iz} − 1)/(iz) as (real, imaginary) = (sin z / z, (1 − cos z)/z),
/// evaluated as (sinc z, sin(z/2) sinc(z/2)) so that it is accurate and continuous as z → 0
/// (where it tends to (1, 0)). With it, ∫_0^τ e^{iωs} ds = τ · arc_factor(ωτ).
Eigen::Vector2d arc_factor(double z);

/// The product of two complex numbers stored as (real, imaginary) 2-vectors.
inline Eigen::Vector2d cmul(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return {a.x() * b.x() - a.y() * b.y(), a.x() * b.y() + a.y() * b.x()};
}

/// Displacement (m) after τ s of a Dubins car with speed v (m/s), initial heading ψ (rad) and
/// constant turn rate ω (rad/s): v ∫_0^τ (cos, sin)(ψ + ωs) ds, in closed form (a straight line
/// when ω = 0, a circular arc otherwise, continuous in ω).
Eigen::Vector2d arc_displacement(double v, double psi, double omega, double tau);

/// Gauss–Legendre rule with n ≥ 1 nodes on [−1, 1]: exact for polynomials of degree ≤ 2n − 1.
/// Computed once per n by Newton's method on the Legendre polynomial, then cached (thread-safe;
/// the reference stays valid for the life of the program).
struct GaussLegendre {
  std::vector<double> nodes;
  std::vector<double> weights;
};
const GaussLegendre& gauss_legendre(int n);

/// Largest degree chebyshev_fit() accepts.
inline constexpr int kMaxFitDegree = 32;

/// Per-coordinate bound on |f − p| for the degree-d interpolant p of f at the d+1 Chebyshev
/// nodes of an interval of length h, when |f^{(d+1)}| ≤ amplitude · |omega|^d on it:
/// amplitude·|omega|^d · 2 (h/4)^{d+1} / (d+1)!, evaluated as a product (no overflow).
double chebyshev_bound(double amplitude, double omega, double h, int degree);

/// The degree-d interpolant of f : [0, 1] → R² at the Chebyshev nodes
/// s_i = sin²((2i+1)π / (4(d+1))), i = 0…d, in Bernstein form.
struct BernsteinFit {
  Eigen::Matrix2Xd control_points;  ///< 2 × (d+1), on the normalised interval [0, 1]
  /// Bound on the distance between the computed polynomial and the exact interpolant: the
  /// Lebesgue constant of the nodes times the largest residual at the nodes (plus an allowance
  /// for the rounding of the residual's own evaluation). It makes the fit's rounding part of the
  /// certified error instead of assuming the linear solve is exact.
  double rounding_bound = 0.0;
};
BernsteinFit chebyshev_fit(const std::function<Eigen::Vector2d(double)>& f, int degree);

/// Bound on how far translating control points (adding a start position, then rounding) moves
/// the polynomial: u · max ‖c_k‖ for the stored (translated) points c_k.
double translation_rounding(const Eigen::Matrix2Xd& control_points);

/// Chebyshev fits of f of degree first, first+1, … last until the certified bound
/// analytic(d) + rounding_bound is ≤ tolerance, stopping early once the rounding alone exceeds
/// the best bound found (higher degrees are worse conditioned). Returns the fit with the smallest
/// bound among those tried.
struct CertifiedFit {
  Eigen::Matrix2Xd control_points;  ///< on the normalised interval [0, 1]
  double bound = 0.0;
};
CertifiedFit certified_fit(const std::function<Eigen::Vector2d(double)>& f,
                           const std::function<double(int)>& analytic, int first, int last,
                           double tolerance);

}  // namespace vigil::target::detail
