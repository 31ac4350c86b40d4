#pragma once
/// \file
/// Certified bounds and extrema of 1-D Bernstein polynomials and rational polynomials
/// (the "Evaluating Bounds" and "Evaluating Extrema" algorithms of the paper's reference [19],
/// done here as a branch-and-bound that is exact up to an explicit rounding allowance).
///
/// Method. The control points of f on any sub-interval bound f there (convex hull); the end control
/// points are exact values (Property A.1). Sub-intervals are explored best-first by their lower
/// bound and subdivided by de Casteljau at their midpoint. A sub-interval is resolved without
/// further subdivision when its derivative's control points have one sign (f monotone: the minimum
/// is an end value) or its second derivative's control points are all positive (f convex: Newton's
/// method finds the minimiser s* and f ≥ f(s*) − |f'(s*)|·width there). The search stops when the
/// best value found (an upper bound of the minimum) is within `tolerance` of the smallest lower
/// bound of the unexplored sub-intervals.
///
/// Rounding. de Casteljau evaluation and subdivision are convex combinations; their error is at
/// most a few (n+1)·ε·max|c_k|. That allowance (`Extremum::rounding`) is subtracted from the lower
/// bound and added to the upper bound, so the reported interval contains the extremum of the exact
/// polynomial whose coefficients were given.

#include <limits>
#include <optional>
#include <string>

#include "vigil/bernstein/curve.hpp"
#include "vigil/bernstein/rational.hpp"

namespace vigil::bernstein {

/// Options of the certified searches.
struct BoundOptions {
  /// Requested width of the certified interval, in the units of f (absolute). Default 1e-9.
  double tolerance = 1e-9;
  /// Maximum number of sub-intervals examined before giving up with kToleranceNotReached.
  int max_iterations = 200000;

  /// Empty when valid, otherwise a message naming the field, its value and the allowed range.
  std::optional<std::string> validate() const;
};

enum class BoundStatus {
  kConverged,  ///< [lower, upper] contains the extremum and upper − lower ≤ tolerance + 2·rounding.
  kToleranceNotReached,  ///< [lower, upper] is valid but wider than requested (iteration limit).
  kNonPositiveWeight,    ///< rational curve whose denominator is not certified positive: no bound.
  kInvalidInput,         ///< non-finite coefficient or invalid options: no bound.
};

const char* to_string(BoundStatus s);

/// A certified extremum: the true extremum of f on [t0, tf] lies in [lower, upper].
struct Extremum {
  BoundStatus status = BoundStatus::kInvalidInput;
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  double time = 0.0;      ///< s; where the best value was found: f(time) = value.
  double value = 0.0;     ///< f(time) as evaluated (within `rounding` of the exact value).
  double rounding = 0.0;  ///< floating-point allowance included in [lower, upper].
  int iterations = 0;     ///< sub-intervals examined.
  std::string message;    ///< empty on success, else why.

  /// True when the interval is valid (converged or merely wider than requested).
  bool bounded() const {
    return status == BoundStatus::kConverged || status == BoundStatus::kToleranceNotReached;
  }
  double width() const { return upper - lower; }
};

/// Answer of a bound predicate such as "f(t) ≥ c for all t".
enum class Verdict {
  kSatisfied,  ///< certified: the bound holds for every t in [t0, tf].
  kViolated,   ///< certified: at `time` the bound fails (value beyond c by more than rounding).
  kUndecided,  ///< the extremum is within tolerance (or rounding) of c, or no bound could be had.
};

const char* to_string(Verdict v);

struct BoundCheck {
  Verdict verdict = Verdict::kUndecided;
  double time = 0.0;   ///< s; the witness of a violation, else the worst point found.
  double value = 0.0;  ///< f(time).
  double margin = 0.0;  ///< certified lower bound of (f − c) for "≥", of (c − f) for "≤" (negative:
                        ///< violated or undecided).
  Extremum extremum;  ///< the certified extremum as far as it was refined.
};

// ---- raw interface (coefficients on [t0, tf]; allocation-free after the first call per thread)
// ---

/// Certified minimum of Σ c_k b_{k,n}(t) on [t0, tf]. `coeffs` holds n+1 values.
Extremum minimum(const double* coeffs, int n, double t0, double tf,
                 const BoundOptions& options = {});
Extremum maximum(const double* coeffs, int n, double t0, double tf,
                 const BoundOptions& options = {});
/// f ≥ c everywhere? Stops as soon as the verdict is certain.
BoundCheck certify_at_least(const double* coeffs, int n, double t0, double tf, double c,
                            const BoundOptions& options = {});
/// f ≤ c everywhere?
BoundCheck certify_at_most(const double* coeffs, int n, double t0, double tf, double c,
                           const BoundOptions& options = {});

// ---- curve interface ---------------------------------------------------------------------------

template <int D>
Extremum minimum(const Curve<1, D>& f, const BoundOptions& options = {}) {
  return minimum(f.control_points().data(), f.degree(), f.t0(), f.tf(), options);
}
template <int D>
Extremum maximum(const Curve<1, D>& f, const BoundOptions& options = {}) {
  return maximum(f.control_points().data(), f.degree(), f.t0(), f.tf(), options);
}
template <int D>
BoundCheck certify_at_least(const Curve<1, D>& f, double c, const BoundOptions& options = {}) {
  return certify_at_least(f.control_points().data(), f.degree(), f.t0(), f.tf(), c, options);
}
template <int D>
BoundCheck certify_at_most(const Curve<1, D>& f, double c, const BoundOptions& options = {}) {
  return certify_at_most(f.control_points().data(), f.degree(), f.t0(), f.tf(), c, options);
}

/// Certified extrema of a 1-D rational curve N/W. The denominator must be positive on [t0, tf]:
/// when every weight is > 0 this is immediate; otherwise it is certified first, and if that fails
/// the result has status kNonPositiveWeight and no bound. Method: Dinkelbach's iteration
/// c ← N(t*)/W(t*), t* = argmin (N − c W), ended by a certified minimum of N − c W ≥ L, which gives
/// r ≥ c + min(L, 0)/min W.
Extremum minimum(const RationalCurve<1>& r, const BoundOptions& options = {});
Extremum maximum(const RationalCurve<1>& r, const BoundOptions& options = {});
BoundCheck certify_at_least(const RationalCurve<1>& r, double c, const BoundOptions& options = {});
BoundCheck certify_at_most(const RationalCurve<1>& r, double c, const BoundOptions& options = {});

}  // namespace vigil::bernstein
