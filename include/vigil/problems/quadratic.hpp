#pragma once
/// \file
/// Polynomials whose Bernstein coefficients depend on the decision vector x ∈ ℝⁿˣ of a trajectory
/// problem: affinely (control points, velocity, acceleration, positions relative to another
/// trajectory) or quadratically (speed², ṗ × p̈, ‖p − q‖², camera products).
///
/// Homogeneous coordinates make both uniform: with x̃ = [x; 1],
///  - an AffinePolynomial of degree d has coefficients f_k(x) = α_kᵀ x̃, stored as the columns α_k
///    of an (nx+1) × (d+1) matrix — literally a Bernstein curve whose "points" live in ℝⁿˣ⁺¹, so
///    subdivision, elevation and differentiation act on it as on any curve;
///  - a QuadraticFamily holds K functions q_k(x) = x̃ᵀ Q̃_k x̃, kept as products of affine
///    polynomials (Eq. 27, bilinear in the two factors): every constraint of the paper
///    (Eqs. 20–23) and the camera cone is such a family.
///
/// Subdivision and elevation act on the affine factors before the product, so evaluating a
/// constraint never subdivides anything at solve time. Everything here is built once per problem;
/// evaluation is allocation-free.

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace vigil::problems {

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

namespace detail {
/// One product of a QuadraticFamily as raw arrays, for the evaluation kernels.
struct ProductView {
  int m, n, nx;              // factor degrees, number of variables
  int pf_lo, pg_lo, fw, gw;  // widened column ranges of the factors
  int lo, hi;                // their hull
  bool square;
  const double* df;  // (m+1) × nx row-major: ∇f_j
  const double* dg;  // (n+1) × nx row-major: ∇g_i
  const double* f0;  // f_j(0)
  const double* g0;
  const double* w;  // column-major (m+1) × (n+1) Eq. 27 weights
};
}  // namespace detail

/// Degree-d polynomial with coefficients affine in x: coefficient k = α_kᵀ [x; 1].
class AffinePolynomial {
 public:
  AffinePolynomial() = default;
  /// alpha: (nx+1) × (d+1), column k = α_k.
  AffinePolynomial(Matrix alpha, double t0, double tf);
  /// The constant-in-x polynomial with the given Bernstein coefficients.
  static AffinePolynomial constant(const Eigen::RowVectorXd& coeffs, int nx, double t0, double tf);

  int nx() const { return static_cast<int>(alpha_.rows()) - 1; }
  int degree() const { return static_cast<int>(alpha_.cols()) - 1; }
  double t0() const { return t0_; }
  double tf() const { return tf_; }
  const Matrix& alpha() const { return alpha_; }
  /// Coefficients at x (size d+1).
  Vector coefficients(const Eigen::Ref<const Vector>& x) const;

  /// Property A.3 on [t0, tf]: degree d−1 (the zero polynomial for d = 0).
  AffinePolynomial derivative() const;
  /// Property A.4: degree m ≥ d.
  AffinePolynomial elevate_to(int m) const;
  /// de Casteljau restriction to [a, b] ⊆ [t0, tf].
  AffinePolynomial restrict(double a, double b) const;

  AffinePolynomial operator+(const AffinePolynomial& o) const;  ///< same interval; degrees matched
  AffinePolynomial operator-(const AffinePolynomial& o) const;
  AffinePolynomial operator*(double k) const;

 private:
  Matrix alpha_;
  double t0_ = 0.0, tf_ = 1.0;
};

/// K scalar functions q_k(x), quadratic in x, usually the Bernstein coefficients of a polynomial
/// (or of several, stacked) whose coefficients are quadratic in x.
///
/// Stored in product form: a set of products P_t = f_t · g_t of affine polynomials (Eq. 27), and
/// each function a sparse linear combination Σ c · (P_t)_k + constant of their coefficients.
/// Products are shared: stacking two families that use the same product (‖ṗ‖² in the speed and
/// the turn-rate constraints) evaluates it once. Evaluation multiplies the factors' coefficient
/// values (small dense work) instead of expanding dense (nx+1)² matrices per function; the
/// weighted Hessian Σ_k w_k ∇²q_k = Σ_t (A_t M_t B_tᵀ + B_t M_tᵀ A_tᵀ), (M_t)_{ji} = W_{ji}
/// λ_{t,i+j}, follows from the factors too. dense_block() expands one function to its homogeneous
/// matrix Q̃_k (q_k = x̃ᵀ Q̃_k x̃, x̃ = [x; 1]) for checks and tests.
class QuadraticFamily {
 public:
  QuadraticFamily() = default;
  /// An empty family (no functions) of nx variables.
  explicit QuadraticFamily(int nx) : nx_(nx), start_(1, 0) {}

  int nx() const { return nx_; }
  int size() const { return static_cast<int>(constant_.size()); }
  int num_products() const { return static_cast<int>(products_.size()); }

  /// Eq. 27 made bilinear: the d_f + d_g + 1 coefficients of f·g (same interval and nx).
  static QuadraticFamily product(const AffinePolynomial& f, const AffinePolynomial& g);
  /// Σ_i f_i g_i (every product of the same degree), e.g. dot products and squared norms.
  static QuadraticFamily sum_of_products(
      const std::vector<std::pair<AffinePolynomial, AffinePolynomial>>& terms);

  /// Adds the constant c to every function (a constant polynomial has all coefficients c).
  QuadraticFamily& add_constant(double c);
  /// Function-wise sum with a family of the same size.
  QuadraticFamily& operator+=(const QuadraticFamily& o);
  QuadraticFamily& operator*=(double k);
  /// Keeps only the listed functions (increasing indices).
  QuadraticFamily select(const std::vector<int>& rows) const;
  /// Appends o's functions after this family's (sharing identical products).
  void append(const QuadraticFamily& o);

  /// Q̃ of function k: q_k(x) = x̃ᵀ Q̃ x̃ (symmetric, (nx+1) × (nx+1)). Allocates; for setup and tests.
  Matrix dense_block(int k) const;
  /// True when function k does not depend on x.
  bool is_constant(int k) const;

  /// values[k] = q_k(x). Allocation-free once prepare() has run (the problem does it).
  void values(const Eigen::Ref<const Vector>& x, Eigen::Ref<Vector> values) const;
  /// values and the Jacobian (K × nx, row k = ∇q_kᵀ).
  void values_jacobian(const Eigen::Ref<const Vector>& x, Eigen::Ref<Vector> values,
                       Eigen::Ref<Matrix> jacobian) const;
  /// values and the transposed Jacobian (nx × K, column k = ∇q_k): contiguous gradients, the
  /// faster layout.
  void values_jacobian_t(const Eigen::Ref<const Vector>& x, Eigen::Ref<Vector> values,
                         Eigen::Ref<Matrix> jacobian_t) const;
  /// hessian += Σ_k w_k ∇²q_k (constant in x).
  void add_weighted_hessian(const Eigen::Ref<const Vector>& w, Eigen::Ref<Matrix> hessian) const;
  /// Sizes the internal scratch; called once after building (evaluation calls it if needed).
  void prepare() const;

 private:
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  /// The immutable part of a product, shared (not copied) between families: copying, selecting
  /// and stacking families is then cheap.
  struct Factors {
    Matrix f, g;          // alpha matrices of the factors, (nx+1) × (d_f+1) and (nx+1) × (d_g+1)
    RowMatrix df, dg;     // their gradients ∇f_j, ∇g_i as contiguous rows: (d+1) × nx
    Matrix w;             // Eq. 27 weights C(d_f,j) C(d_g,i) / C(d_f+d_g, i+j), (d_f+1) × (d_g+1)
    Vector f0, g0;        // constant parts f_j(0), g_i(0)
    bool square = false;  // f == g: half the work
    // Columns of x that each factor depends on: [f_lo, f_hi) and [g_lo, g_hi) (empty for a
    // constant factor). Trajectory factors built from one coordinate depend on about half of x,
    // so the loops run over these ranges only.
    int f_lo = 0, f_hi = 0, g_lo = 0, g_hi = 0;
    // Content hashes of f and g: find_product compares these before the matrices.
    std::size_t f_hash = 0, g_hash = 0;
  };
  struct Product {
    std::shared_ptr<const Factors> d;
    int offset = 0;  // of its coefficients in the stacked product vector
    // Set by prepare() (derived, hence mutable): the ranges widened to the family's kernel width
    // (see width_), starting at pf_lo and pg_lo, and [lo, hi) covering both.
    mutable int pf_lo = 0, pg_lo = 0, fw = 0, gw = 0, lo = 0, hi = 0;
    int length() const { return static_cast<int>(d->f.cols() + d->g.cols() - 1); }
  };
  struct Entry {
    int index;  // into the stacked product coefficients
    double c;
  };
  /// Index of a product equal to p (same factors, either order), or −1.
  int find_product(const Product& p) const;
  /// Adds o's products (shared where equal) and returns the map old stacked index → new.
  std::vector<int> merge_products(const QuadraticFamily& o);
  void evaluate_products(const Eigen::Ref<const Vector>& x, bool jacobian) const;

  int nx_ = 0;
  int stacked_ = 0;  // total product coefficients
  std::vector<Product> products_;
  // Function k = Σ over entries_[start_[k] .. start_[k+1]) (CSR) + constant_[k].
  std::vector<int> start_;
  std::vector<Entry> entries_;
  Vector constant_;
  // scratch (mutable: evaluation is logically const)
  mutable Vector fv_, gv_, pv_, lam_;
  mutable RowMatrix pjac_;  // stacked product gradients, one contiguous row each
  mutable Eigen::VectorXi range_lo_, range_hi_;  // per stacked coefficient: its product's [lo, hi)
  // For the kernels (set by prepare()): raw views of the products (into the shared Factors),
  // their offsets, and the entries as separate index and coefficient arrays.
  mutable std::vector<detail::ProductView> views_;
  mutable Eigen::VectorXi offsets_, entry_index_;
  mutable Vector entry_coef_;
  mutable Matrix m_, hacc_;
  mutable Matrix jt_;  // nx × K: values_jacobian() assembles here, then transposes
  mutable bool prepared_ = false;
  /// Kernel width: every factor's column range fits in this many columns (4, 8 or 16, so that
  /// the inner loops have a compile-time length), or 0 for run-time ranges.
  mutable int width_ = 0;
};

/// Gram matrix of the degree-n Bernstein basis on an interval of length `duration`:
/// G_ij = ∫ b_i b_j dt = duration · C(n,i) C(n,j) / ((2n+1) C(2n, i+j)), so ∫ f g dt = f̄ᵀ G ḡ.
Matrix gram_matrix(int n, double duration);

}  // namespace vigil::problems
