#pragma once
/// \file
/// Binomial coefficients and the Bernstein operator matrices (elevation, derivative, product).
///
/// Conventions used throughout the kernel: the control points of a degree-n curve are the columns
/// c_0 … c_n of a matrix, so every linear operator acts from the left on a column vector of
/// coefficients. (The paper writes control points as a row vector acting from the right; the
/// matrices here are the transposes of the paper's E and D.)

#include <Eigen/Core>

namespace vigil::bernstein {

/// Largest n for which binomial(n, k) comes from the precomputed table; beyond it the value is
/// computed with lgamma and rounded to an integer: relative error ≲ 8u·lgamma(n+1), measured
/// 2.5e-12 at n ≤ 1000 (exact integers while C(n, k) < ~1e11).
inline constexpr int kBinomialTableDegree = 256;

/// C(n, k) as a double; 0 when k < 0 or k > n. Thread-safe, allocation-free after first use.
double binomial(int n, int k);

/// Degree-elevation matrix E (m+1 × n+1), m ≥ n (Property A.4): the degree-m control points of a
/// degree-n polynomial with coefficients c are E·c, with E(i+j, i) = C(m−n, j) C(n, i) / C(m, i+j).
/// Allocates; cache the result where it is used repeatedly.
Eigen::MatrixXd elevation_matrix(int n, int m);

/// Derivative matrix (n × n+1) on an interval of length `duration` s (Property A.3):
/// d_k = n/duration · (c_{k+1} − c_k).
Eigen::MatrixXd derivative_matrix(int n, double duration);

/// Degree-n derivative matrix D_n = E_{n−1}^{n} · D_{n−1} (n+1 × n+1) of Eq. 14: the derivative
/// written back at the original degree, so that p and ṗ share one basis.
Eigen::MatrixXd derivative_matrix_same_degree(int n, double duration);

/// Allocation-free degree elevation (Property A.4) of `dim` interleaved coordinates: `in` holds
/// n+1 points with stride `in_stride` doubles, `out` receives m+1 points with stride `out_stride`.
/// `in` and `out` must not overlap. Banded loop over the precomputed binomial table.
void elevate_raw(const double* in, int in_stride, int n, int m, int dim, double* out,
                 int out_stride);

/// Allocation-free product of two 1-D polynomials of degrees m and n on the same interval
/// (Eq. 27): out has m+n+1 coefficients.
void product_raw(const double* a, int m, const double* b, int n, double* out);

}  // namespace vigil::bernstein
