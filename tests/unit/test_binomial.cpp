// Tests of binomial.hpp: the binomial table (against exact integers, inside and beyond the
// table), the elevation and derivative matrices (Properties A.3, A.4, Eq. 14) and the raw
// elevation and product kernels (Eq. 27).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/random_curves.hpp"
#include "vigil/bernstein/binomial.hpp"
#include "vigil/bernstein/curve.hpp"

namespace vb = vigil::bernstein;
using vigil::test::Rng;

namespace {

// Unit round-off of double, u = 2^-53.
constexpr double kUnitRoundoff = std::numeric_limits<double>::epsilon() / 2;

// Matrix entries are C(r, j) C(n, i) / C(m, i+j) with m ≤ 50 here: every binomial is an exact
// integer below 2^53, so an entry carries at most three roundings (3u), and a row or column sum
// over at most 51 entries adds one rounding per term (≤ ~55u ≈ 6e-15 relative). 1e-13 leaves
// a margin of ~15 while a wrong index or formula is off by O(1).
constexpr double kMatrixTol = 1e-13;

// Raw kernels against an independent direct evaluation Σ c_k C(n,k) s^k (1−s)^{n−k}: both are
// sums of ≤ 51 terms with non-negative weights summing to one, each with a few roundings, so
// the difference is ≤ ~100u·max|c| ≈ 1e-14·max|c|; 1e-12 (relative to the coefficient
// magnitude, or the product of magnitudes for Eq. 27) leaves a margin of 100.
constexpr double kKernelTol = 1e-12;

/// Non-negative integer in base 2^32 (little-endian limbs): just enough for Pascal's triangle.
class BigNatural {
 public:
  explicit BigNatural(std::uint32_t v = 0) : limbs_{v} {}

  BigNatural operator+(const BigNatural& o) const {
    BigNatural out;
    const size_t size = std::max(limbs_.size(), o.limbs_.size());
    out.limbs_.assign(size + 1, 0);
    std::uint64_t carry = 0;
    for (size_t i = 0; i < size; ++i) {
      const std::uint64_t s = carry + limb(i) + o.limb(i);
      out.limbs_[i] = static_cast<std::uint32_t>(s);
      carry = s >> 32;
    }
    out.limbs_[size] = static_cast<std::uint32_t>(carry);
    while (out.limbs_.size() > 1 && out.limbs_.back() == 0) out.limbs_.pop_back();
    return out;
  }

  int bit_length() const {
    const std::uint32_t top = limbs_.back();
    int bits = 0;
    for (std::uint32_t v = top; v != 0; v >>= 1) ++bits;
    return static_cast<int>(limbs_.size() - 1) * 32 + bits;
  }

  bool bit(int i) const { return (limb(static_cast<size_t>(i / 32)) >> (i % 32)) & 1u; }

  /// Exact value when it has at most 64 bits.
  std::uint64_t to_u64() const { return limb(0) | (static_cast<std::uint64_t>(limb(1)) << 32); }

  /// The nearest double (round to nearest even): the top 64 bits with a sticky bit for the rest,
  /// converted by the correctly rounded uint64 → double conversion, then scaled exactly.
  double to_double() const {
    const int length = bit_length();
    if (length <= 64) return static_cast<double>(to_u64());
    const int shift = length - 64;
    std::uint64_t top = 0;
    for (int i = 0; i < 64; ++i) top |= static_cast<std::uint64_t>(bit(shift + i)) << i;
    bool sticky = false;
    for (int i = 0; i < shift && !sticky; ++i) sticky = bit(i);
    if (sticky) top |= 1u;
    return std::ldexp(static_cast<double>(top), shift);
  }

 private:
  std::uint32_t limb(size_t i) const { return i < limbs_.size() ? limbs_[i] : 0u; }
  std::vector<std::uint32_t> limbs_;
};

/// Exact C(n, k) for n ≤ 60 by the multiplicative formula in 64-bit integers (the intermediate
/// C(n, i+1)·(i+1) stays below 2^64).
std::uint64_t exact_binomial(int n, int k) {
  if (k < 0 || k > n) return 0;
  std::uint64_t c = 1;
  for (int i = 0; i < k; ++i) c = c * static_cast<std::uint64_t>(n - i) / (i + 1);
  return c;
}

/// Direct evaluation Σ c_k C(n,k) s^k (1−s)^{n−k}: independent of de Casteljau.
double bernstein_direct(const std::vector<double>& c, double s) {
  const int n = static_cast<int>(c.size()) - 1;
  double sum = 0.0;
  for (int k = 0; k <= n; ++k)
    sum += c[k] * static_cast<double>(exact_binomial(n, k)) * std::pow(s, k) *
           std::pow(1.0 - s, n - k);
  return sum;
}

std::vector<double> random_coefficients(Rng& rng, int degree, double scale) {
  std::vector<double> c(degree + 1);
  for (double& v : c) v = rng.uniform(-scale, scale);
  return c;
}

double max_abs(const std::vector<double>& c) {
  double m = 0.0;
  for (double v : c) m = std::max(m, std::abs(v));
  return m;
}

template <class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no exception>";
}

}  // namespace

// ---- binomial() --------------------------------------------------------------------------------
TEST(BinomialTable, MatchesExactIntegersOverTheWholeTable) {
  std::vector<BigNatural> row{BigNatural(1)};
  for (int n = 0; n <= vb::kBinomialTableDegree; ++n) {
    // Pascal's triangle in doubles: each row adds one rounding to values above 2^53, so the
    // relative error after row n is at most n·u (values below 2^53 are exact).
    const double tol = (n + 1) * kUnitRoundoff;
    for (int k = 0; k <= n; ++k) {
      const double got = vb::binomial(n, k);
      if (row[k].bit_length() <= 53) {
        ASSERT_EQ(got, static_cast<double>(row[k].to_u64())) << "C(" << n << ", " << k << ")";
      } else {
        const double exact = row[k].to_double();
        ASSERT_LE(std::abs(got - exact), tol * exact) << "C(" << n << ", " << k << ")";
      }
    }
    std::vector<BigNatural> next(n + 2);
    next[0] = BigNatural(1);
    next[n + 1] = BigNatural(1);
    for (int k = 1; k <= n; ++k) next[k] = row[k - 1] + row[k];
    row = std::move(next);
  }
}

TEST(BinomialTable, SmallValuesAreExact) {
  // Every C(n, k) below 2^53 is an exact double, and Pascal's rule adds exact integers there.
  for (int n = 0; n <= 60; ++n)
    for (int k = 0; k <= n; ++k) {
      if (exact_binomial(n, k) >= (std::uint64_t{1} << 53)) continue;
      ASSERT_EQ(vb::binomial(n, k), static_cast<double>(exact_binomial(n, k)))
          << "C(" << n << ", " << k << ")";
    }
  EXPECT_EQ(vb::binomial(0, 0), 1.0);
  EXPECT_EQ(vb::binomial(25, 12), 5200300.0);
  EXPECT_EQ(vb::binomial(50, 25), 126410606437752.0);
}

TEST(BinomialTable, OutOfRangeArgumentsGiveZero) {
  EXPECT_EQ(vb::binomial(5, -1), 0.0);
  EXPECT_EQ(vb::binomial(5, 6), 0.0);
  EXPECT_EQ(vb::binomial(-1, 0), 0.0);
  EXPECT_EQ(vb::binomial(-3, -5), 0.0);
  EXPECT_EQ(vb::binomial(vb::kBinomialTableDegree + 10, -1), 0.0);
  EXPECT_EQ(vb::binomial(vb::kBinomialTableDegree + 10, vb::kBinomialTableDegree + 11), 0.0);
}

TEST(BinomialTable, BeyondTheTableMatchesExactIntegers) {
  // Beyond the table C(n,k) = exp(lgamma(n+1) − lgamma(k+1) − lgamma(n−k+1)). Each lgamma has an
  // absolute error of a few ulp of its value (≤ lgamma(n+1) ≈ n ln n), and exp turns an absolute
  // error δ of the exponent into a relative error δ: the bound is c·u·lgamma(n+1); c = 8 allows a
  // few ulp per lgamma call plus the two subtractions. (≈ 1e-11 at n = 1000.)
  constexpr int kLastRow = 1000;
  std::vector<BigNatural> row{BigNatural(1)};
  double worst = 0.0;
  for (int n = 0; n <= kLastRow; ++n) {
    if (n > vb::kBinomialTableDegree) {
      const double tol = 8.0 * kUnitRoundoff * std::lgamma(n + 1.0) + 2.0 * kUnitRoundoff;
      for (int k = 0; k <= n; ++k) {
        const double got = vb::binomial(n, k);
        const double exact = row[k].to_double();
        if (exact * tol < 0.5) {
          // Rounded to the nearest integer: exact while the error bound is below 1/2.
          ASSERT_EQ(got, static_cast<double>(row[k].to_u64())) << "C(" << n << ", " << k << ")";
        } else {
          const double rel = std::abs(got - exact) / exact;
          worst = std::max(worst, rel);
          ASSERT_LE(rel, tol) << "C(" << n << ", " << k << ")";
        }
      }
    }
    std::vector<BigNatural> next(n + 2);
    next[0] = BigNatural(1);
    next[n + 1] = BigNatural(1);
    for (int k = 1; k <= n; ++k) next[k] = row[k - 1] + row[k];
    row = std::move(next);
  }
  std::ostringstream worst_text;
  worst_text << worst;
  RecordProperty("worst_relative_error_beyond_table", worst_text.str());
}

TEST(BinomialTable, OverflowBeyondDoubleRangeIsInfinite) {
  // C(1100, 550) ≈ 1e329 is not representable.
  EXPECT_TRUE(std::isinf(vb::binomial(1100, 550)));
  EXPECT_EQ(vb::binomial(1100, 0), 1.0);
  EXPECT_EQ(vb::binomial(1100, 1), 1100.0);
  EXPECT_EQ(vb::binomial(1100, 1099), 1100.0);
}

// ---- elevation_matrix (Property A.4) -----------------------------------------------------------
TEST(BinomialElevationMatrix, EntriesMatchTheExactFormula) {
  for (int n = 0; n <= 25; ++n) {
    for (int m = n; m <= 50; ++m) {
      const Eigen::MatrixXd e = vb::elevation_matrix(n, m);
      ASSERT_EQ(e.rows(), m + 1);
      ASSERT_EQ(e.cols(), n + 1);
      const int r = m - n;
      for (int k = 0; k <= m; ++k) {
        for (int i = 0; i <= n; ++i) {
          const int j = k - i;
          if (j < 0 || j > r) {
            ASSERT_EQ(e(k, i), 0.0) << "E_" << n << "^" << m << "(" << k << ", " << i << ")";
            continue;
          }
          // Exact integers below 2^53: the division is correctly rounded.
          const double num = static_cast<double>(exact_binomial(r, j) * exact_binomial(n, i));
          const double exact = num / static_cast<double>(exact_binomial(m, k));
          ASSERT_NEAR(e(k, i), exact, kMatrixTol * exact)
              << "E_" << n << "^" << m << "(" << k << ", " << i << ")";
        }
      }
    }
  }
}

TEST(BinomialElevationMatrix, RowsArePartitionsOfUnityAndColumnsSumToTheDegreeRatio) {
  for (int n = 0; n <= 25; ++n) {
    for (int m = n; m <= 50; ++m) {
      const Eigen::MatrixXd e = vb::elevation_matrix(n, m);
      ASSERT_GE(e.minCoeff(), 0.0);
      // Each elevated control point is a convex combination of the originals.
      for (int k = 0; k <= m; ++k) ASSERT_NEAR(e.row(k).sum(), 1.0, kMatrixTol) << n << "→" << m;
      // Elevation keeps the integral (Property A.2): T/(m+1) Σ E c = T/(n+1) Σ c for every c, so
      // each column sums to (m+1)/(n+1).
      const double ratio = (m + 1.0) / (n + 1.0);
      for (int i = 0; i <= n; ++i)
        ASSERT_NEAR(e.col(i).sum(), ratio, kMatrixTol * ratio) << n << "→" << m;
    }
  }
}

TEST(BinomialElevationMatrix, SmallCasesByHand) {
  Eigen::MatrixXd e12(3, 2);
  e12 << 1, 0, 0.5, 0.5, 0, 1;
  EXPECT_TRUE(vb::elevation_matrix(1, 2).isApprox(e12, kMatrixTol));
  Eigen::MatrixXd e23(4, 3);
  e23 << 1, 0, 0, 1.0 / 3, 2.0 / 3, 0, 0, 2.0 / 3, 1.0 / 3, 0, 0, 1;
  EXPECT_TRUE(vb::elevation_matrix(2, 3).isApprox(e23, kMatrixTol));
  // Degree 0: a constant is the same constant at every degree.
  EXPECT_TRUE(vb::elevation_matrix(0, 4).isApprox(Eigen::MatrixXd::Ones(5, 1), kMatrixTol));
  for (int n = 0; n <= 30; ++n)
    EXPECT_TRUE(vb::elevation_matrix(n, n).isApprox(Eigen::MatrixXd::Identity(n + 1, n + 1))) << n;
}

TEST(BinomialElevationMatrix, ElevationsCompose) {
  // E_n^m E_p^n = E_p^m: elevating in two steps is elevating once.
  for (int p = 0; p <= 12; ++p)
    for (int n = p; n <= p + 8; ++n)
      for (int m = n; m <= n + 8; ++m) {
        const Eigen::MatrixXd two_steps = vb::elevation_matrix(n, m) * vb::elevation_matrix(p, n);
        ASSERT_LE((two_steps - vb::elevation_matrix(p, m)).cwiseAbs().maxCoeff(), kMatrixTol)
            << p << "→" << n << "→" << m;
      }
}

TEST(BinomialElevationMatrix, RejectsBadDegrees) {
  EXPECT_THROW(vb::elevation_matrix(-1, 3), std::invalid_argument);
  EXPECT_THROW(vb::elevation_matrix(4, 3), std::invalid_argument);
  const std::string why = message_of([] { vb::elevation_matrix(5, 2); });
  EXPECT_NE(why.find('5'), std::string::npos) << why;
  EXPECT_NE(why.find('2'), std::string::npos) << why;
  EXPECT_NE(message_of([] { vb::elevation_matrix(-7, 3); }).find("-7"), std::string::npos);
}

// ---- elevate_raw -------------------------------------------------------------------------------
TEST(BinomialElevateRaw, EqualsTheElevationMatrixWithStridesAndPadding) {
  Rng rng(0xB1A0'0001);
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  constexpr double kSentinel = -12345.678;
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = rng.integer(0, 25);
    const int m = n + rng.integer(0, 20);
    const int dim = rng.integer(1, 3);
    const int in_stride = dim + rng.integer(0, 2);
    const int out_stride = dim + rng.integer(0, 2);
    const double scale = vigil::test::random_scale(rng);
    Eigen::MatrixXd c(dim, n + 1);
    for (int k = 0; k <= n; ++k)
      for (int d = 0; d < dim; ++d) c(d, k) = rng.uniform(-scale, scale);
    // Padding holds NaN on input (it must not be read) and a sentinel on output (it must not
    // be written).
    std::vector<double> in(static_cast<size_t>(in_stride) * (n + 1), kNaN);
    for (int k = 0; k <= n; ++k)
      for (int d = 0; d < dim; ++d) in[k * in_stride + d] = c(d, k);
    std::vector<double> out(static_cast<size_t>(out_stride) * (m + 1), kSentinel);
    vb::elevate_raw(in.data(), in_stride, n, m, dim, out.data(), out_stride);

    const Eigen::MatrixXd expected = c * vb::elevation_matrix(n, m).transpose();
    for (int k = 0; k <= m; ++k) {
      for (int d = 0; d < dim; ++d)
        ASSERT_NEAR(out[k * out_stride + d], expected(d, k), kKernelTol * scale)
            << "trial " << trial << ": degree " << n << " → " << m << ", dim " << dim;
      for (int d = dim; d < out_stride; ++d)
        ASSERT_EQ(out[k * out_stride + d], kSentinel) << "padding written, trial " << trial;
    }
  }
}

TEST(BinomialElevateRaw, SameDegreeIsTheIdentity) {
  Rng rng(0xB1A0'0002);
  for (int n = 0; n <= 40; ++n) {
    const std::vector<double> c = random_coefficients(rng, n, 10.0);
    std::vector<double> out(n + 1);
    vb::elevate_raw(c.data(), 1, n, n, 1, out.data(), 1);
    for (int k = 0; k <= n; ++k) ASSERT_NEAR(out[k], c[k], kKernelTol * 10.0) << n;
  }
}

TEST(BinomialElevateRaw, KeepsThePolynomialPointwise) {
  Rng rng(0xB1A0'0003);
  for (int trial = 0; trial < 500; ++trial) {
    const int n = rng.integer(0, 25);
    const int m = n + rng.integer(0, 25);
    const std::vector<double> c = random_coefficients(rng, n, 1.0);
    std::vector<double> out(m + 1);
    vb::elevate_raw(c.data(), 1, n, m, 1, out.data(), 1);
    for (int j = 0; j <= 8; ++j) {
      const double s = j / 8.0;
      ASSERT_NEAR(bernstein_direct(out, s), bernstein_direct(c, s), kKernelTol)
          << n << " → " << m << " at s = " << s;
    }
  }
}

// ---- product_raw (Eq. 27) ----------------------------------------------------------------------
TEST(BinomialProductRaw, SmallCasesByHand) {
  // s · s² = s³: degrees 1 and 2 (m ≠ n, where the published implementation was wrong).
  const double a[] = {0.0, 1.0};
  const double b[] = {0.0, 0.0, 1.0};
  double out[4];
  vb::product_raw(a, 1, b, 2, out);
  EXPECT_NEAR(out[0], 0.0, kKernelTol);
  EXPECT_NEAR(out[1], 0.0, kKernelTol);
  EXPECT_NEAR(out[2], 0.0, kKernelTol);
  EXPECT_NEAR(out[3], 1.0, kKernelTol);
  // (1 − s) · s = s(1 − s) = b_{1,2}/2.
  const double one_minus_s[] = {1.0, 0.0};
  const double s[] = {0.0, 1.0};
  double q[3];
  vb::product_raw(one_minus_s, 1, s, 1, q);
  EXPECT_NEAR(q[0], 0.0, kKernelTol);
  EXPECT_NEAR(q[1], 0.5, kKernelTol);
  EXPECT_NEAR(q[2], 0.0, kKernelTol);
  // A constant times a polynomial scales its coefficients (degree 0 × degree 3).
  const double three[] = {3.0};
  const double cubic[] = {1.0, -2.0, 4.0, 0.5};
  double r[4];
  vb::product_raw(three, 0, cubic, 3, r);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(r[k], 3.0 * cubic[k], kKernelTol * 12.0);
}

TEST(BinomialProductRaw, IsThePointwiseProductForDifferentDegrees) {
  Rng rng(0xB1A0'0004);
  for (int trial = 0; trial < 2000; ++trial) {
    const int m = rng.integer(0, 25);
    int n = rng.integer(0, 24);
    if (n >= m) ++n;  // n ≠ m
    const std::vector<double> a = random_coefficients(rng, m, vigil::test::random_scale(rng));
    const std::vector<double> b = random_coefficients(rng, n, vigil::test::random_scale(rng));
    std::vector<double> ab(m + n + 1), ba(m + n + 1);
    vb::product_raw(a.data(), m, b.data(), n, ab.data());
    vb::product_raw(b.data(), n, a.data(), m, ba.data());
    const double scale = max_abs(a) * max_abs(b);
    for (int k = 0; k <= m + n; ++k)
      ASSERT_NEAR(ab[k], ba[k], kKernelTol * scale) << "commutativity, trial " << trial;
    for (int j = 0; j <= 6; ++j) {
      const double s = rng.unit();
      ASSERT_NEAR(bernstein_direct(ab, s), bernstein_direct(a, s) * bernstein_direct(b, s),
                  kKernelTol * scale)
          << "trial " << trial << ": degrees " << m << " × " << n << " at s = " << s;
    }
  }
}

// ---- derivative matrices (Property A.3, Eq. 14) ------------------------------------------------
TEST(BinomialDerivativeMatrix, ShapeAndEntries) {
  const Eigen::MatrixXd d = vb::derivative_matrix(3, 2.0);
  ASSERT_EQ(d.rows(), 3);
  ASSERT_EQ(d.cols(), 4);
  Eigen::MatrixXd expected(3, 4);
  expected << -1.5, 1.5, 0, 0, 0, -1.5, 1.5, 0, 0, 0, -1.5, 1.5;
  EXPECT_TRUE(d.isApprox(expected));
  // Degree 0: the derivative has no control points at degree −1.
  const Eigen::MatrixXd d0 = vb::derivative_matrix(0, 1.0);
  EXPECT_EQ(d0.rows(), 0);
  EXPECT_EQ(d0.cols(), 1);
  const Eigen::MatrixXd s0 = vb::derivative_matrix_same_degree(0, 3.0);
  ASSERT_EQ(s0.rows(), 1);
  ASSERT_EQ(s0.cols(), 1);
  EXPECT_EQ(s0(0, 0), 0.0);
  const Eigen::MatrixXd s3 = vb::derivative_matrix_same_degree(3, 2.0);
  EXPECT_EQ(s3.rows(), 4);
  EXPECT_EQ(s3.cols(), 4);
  // Rows of a derivative matrix sum to zero: constants have zero derivative.
  EXPECT_LE(s3.rowwise().sum().cwiseAbs().maxCoeff(), kMatrixTol);
}

TEST(BinomialDerivativeMatrix, AgreesWithCurveDerivative) {
  Rng rng(0xB1A0'0005);
  for (int trial = 0; trial < 1500; ++trial) {
    vigil::test::with_random_dimension(rng, [&]<int Dim>() {
      const auto c = vigil::test::random_curve<Dim, vb::Dynamic>(rng);
      const int n = c.degree();
      const double T = c.duration();
      const double scale = vigil::test::magnitude_of(c) * (n + 1) / T;
      if (n > 0) {
        const Eigen::MatrixXd d = vb::derivative_matrix(n, T);
        const Eigen::MatrixXd via_matrix = c.control_points() * d.transpose();
        const auto derivative = c.derivative();
        ASSERT_EQ(derivative.degree(), n - 1);
        ASSERT_LE((via_matrix - derivative.control_points()).cwiseAbs().maxCoeff(),
                  kKernelTol * scale)
            << vigil::test::describe(c);
      }
      const Eigen::MatrixXd ds = vb::derivative_matrix_same_degree(n, T);
      const Eigen::MatrixXd via_same = c.control_points() * ds.transpose();
      const auto same = c.derivative_same_degree();
      ASSERT_EQ(same.degree(), n);
      ASSERT_LE((via_same - same.control_points()).cwiseAbs().maxCoeff(), kKernelTol * scale)
          << vigil::test::describe(c);
    });
    if (HasFatalFailure()) return;
  }
}

TEST(BinomialDerivativeMatrix, RejectsBadArguments) {
  EXPECT_THROW(vb::derivative_matrix(-1, 1.0), std::invalid_argument);
  EXPECT_THROW(vb::derivative_matrix(3, 0.0), std::invalid_argument);
  EXPECT_THROW(vb::derivative_matrix(3, -2.0), std::invalid_argument);
  EXPECT_THROW(vb::derivative_matrix(3, std::numeric_limits<double>::quiet_NaN()),
               std::invalid_argument);
  EXPECT_THROW(vb::derivative_matrix(3, std::numeric_limits<double>::infinity()),
               std::invalid_argument);
  EXPECT_THROW(vb::derivative_matrix_same_degree(3, 0.0), std::invalid_argument);
  EXPECT_NE(message_of([] { vb::derivative_matrix(3, -2.5); }).find("-2.5"), std::string::npos);
  // The message names the function called and the degree passed, not an internal step.
  const std::string why = message_of([] { vb::derivative_matrix_same_degree(-1, 1.0); });
  EXPECT_NE(why.find("derivative_matrix_same_degree"), std::string::npos) << why;
  EXPECT_NE(why.find("-1"), std::string::npos) << why;
}
