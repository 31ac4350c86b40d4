#include "vigil/bernstein/bounds.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace vigil::bernstein {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = std::numeric_limits<double>::epsilon();
/// Rounding allowance factor: de Casteljau at depth n commits at most ~2n·ε·max|c| (each level a
/// convex combination with one rounding per product and sum); doubled for safety.
constexpr double kRoundingFactor = 4.0;
/// Sub-intervals narrower than this (normalised) are not split further: rounding dominates there.
constexpr double kMinWidth = 1e-13;
/// Newton iterations for the minimiser on a convex sub-interval.
constexpr int kNewtonIterations = 60;

/// Shortest round-trip text of v, for messages.
constexpr auto num = &vigil::bernstein::detail::format_number;

struct Node {
  double a, b;   // normalised sub-interval of [0, 1]
  double lower;  // min control point on [a, b]
  int slot;      // index of its coefficients in the pool
};

struct NodeGreater {
  bool operator()(const Node& x, const Node& y) const { return x.lower > y.lower; }
};

/// Per-thread pool of coefficient slots and the search heap, so that repeated searches do not
/// allocate once warm.
struct Workspace {
  std::vector<double> pool;
  std::vector<int> free_slots;
  std::vector<Node> heap;
  std::vector<double> scratch;
  int stride = 0;
  int slots = 0;

  void reset(int n) {
    stride = n + 1;
    slots = 0;
    free_slots.clear();
    heap.clear();
    if (scratch.size() < static_cast<size_t>(4 * stride)) scratch.resize(4 * stride);
  }
  int acquire() {
    if (!free_slots.empty()) {
      const int s = free_slots.back();
      free_slots.pop_back();
      return s;
    }
    const int s = slots++;
    if (pool.size() < static_cast<size_t>(slots) * stride)
      pool.resize(std::max<size_t>(pool.size() * 2, static_cast<size_t>(slots) * stride));
    return s;
  }
  void release(int s) { free_slots.push_back(s); }
  double* at(int s) { return pool.data() + static_cast<size_t>(s) * stride; }
};

Workspace& workspace() {
  thread_local Workspace ws;
  return ws;
}

/// f, f', f'' at normalised s of coefficients c (degree n), derivatives per unit s.
void eval012(const double* c, int n, double s, double* work, double& f, double& f1, double& f2) {
  // Reduce de Casteljau down to 3 points (when n ≥ 2); f' and f'' follow from their differences.
  for (int i = 0; i <= n; ++i) work[i] = c[i];
  const double u = 1.0 - s;
  for (int r = n; r >= 1; --r) {
    if (r == 2) {
      f2 = n * (n - 1) * (work[2] - 2.0 * work[1] + work[0]);
    }
    if (r == 1) {
      f1 = n * (work[1] - work[0]);
    }
    for (int i = 0; i < r; ++i) work[i] = u * work[i] + s * work[i + 1];
  }
  if (n < 2) f2 = 0.0;
  if (n < 1) f1 = 0.0;
  f = work[0];
}

double min_coeff(const double* c, int n) {
  double m = c[0];
  for (int i = 1; i <= n; ++i) m = std::min(m, c[i]);
  return m;
}

struct Search {
  // Result of the branch-and-bound on normalised coefficients.
  double upper = kInf;   // best value found (attained)
  double s_upper = 0.0;  // its normalised time
  double lower = kInf;   // certified lower bound of the minimum (without rounding)
  int iterations = 0;
  bool exhausted = false;  // iteration or resolution limit hit before the tolerance
};

/// Best-first branch-and-bound for the minimum of Σ c_k b_{k,n}(s) on s ∈ [0, 1].
/// Stops early when the lower bound reaches `accept` or a value below `reject` is found.
Search bb_minimum(const double* c, int n, double tol, int max_iterations, double accept,
                  double reject) {
  Search out;
  if (n == 0) {
    out.upper = out.lower = c[0];
    return out;
  }
  Workspace& ws = workspace();
  ws.reset(n);
  double* work = ws.scratch.data();

  auto offer = [&](double v, double s) {
    if (v < out.upper) {
      out.upper = v;
      out.s_upper = s;
    }
  };
  offer(c[0], 0.0);
  offer(c[n], 1.0);
  {
    // The parameter of the smallest control point is a good first guess of the minimiser.
    int k = 0;
    for (int i = 1; i <= n; ++i)
      if (c[i] < c[k]) k = i;
    const double s = static_cast<double>(k) / n;
    double f, f1, f2;
    eval012(c, n, s, work, f, f1, f2);
    offer(f, s);
  }

  double settled = kInf;  // min lower bound of the regions taken out of the search
  const int root = ws.acquire();
  std::copy(c, c + n + 1, ws.at(root));
  ws.heap.push_back({0.0, 1.0, min_coeff(c, n), root});

  while (!ws.heap.empty()) {
    std::pop_heap(ws.heap.begin(), ws.heap.end(), NodeGreater{});
    const Node node = ws.heap.back();
    ws.heap.pop_back();

    if (node.lower >= out.upper - tol || node.lower >= accept || out.upper < reject) {
      // Best-first: every region still queued has a lower bound ≥ this one.
      settled = std::min(settled, node.lower);
      ws.release(node.slot);
      break;
    }
    if (++out.iterations > max_iterations) {
      settled = std::min(settled, node.lower);
      ws.release(node.slot);
      out.exhausted = true;
      break;
    }
    if (node.b - node.a < kMinWidth) {
      // Too narrow to split meaningfully: keep its (valid) lower bound and go on with the rest.
      settled = std::min(settled, node.lower);
      ws.release(node.slot);
      out.exhausted = true;
      continue;
    }

    const double* q = ws.at(node.slot);
    const double w = node.b - node.a;
    // Sign of the derivative's control points (differences).
    bool inc = true, dec = true;
    for (int i = 0; i < n; ++i) {
      const double d = q[i + 1] - q[i];
      inc = inc && d >= 0.0;
      dec = dec && d <= 0.0;
    }
    if (inc || dec) {
      // Monotone: the minimum on this region is an end value, already offered.
      settled = std::min(settled, inc ? q[0] : q[n]);
      ws.release(node.slot);
      continue;
    }
    // Convex when every second difference is ≥ 0 (not all zero: that would be linear, hence
    // monotone, and was resolved above).
    bool convex = n >= 2;
    for (int i = 0; convex && i + 2 <= n; ++i) convex = (q[i + 2] - 2.0 * q[i + 1] + q[i]) >= 0.0;
    if (convex) {
      // f' < 0 at s = 0 and > 0 at s = 1 (not monotone): one interior root. Safeguarded Newton.
      double lo = 0.0, hi = 1.0, s = 0.5, f = 0, f1 = 0, f2 = 0;
      for (int it = 0; it < kNewtonIterations; ++it) {
        eval012(q, n, s, work, f, f1, f2);
        if (f1 == 0.0) break;
        if (f1 < 0.0)
          lo = s;
        else
          hi = s;
        double next = f2 > 0.0 ? s - f1 / f2 : 0.5 * (lo + hi);
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
        if (std::abs(next - s) <= 4.0 * kEps) {
          s = next;
          eval012(q, n, s, work, f, f1, f2);
          break;
        }
        s = next;
      }
      offer(f, node.a + s * w);
      // Convexity: f(σ) ≥ f(s) + f'(s)(σ − s) ≥ f(s) − |f'(s)| on the unit parameter interval.
      const double bound = f - std::abs(f1);
      if (bound >= out.upper - tol) {
        settled = std::min(settled, bound);
        ws.release(node.slot);
        continue;
      }
    }
    // Subdivide at the midpoint.
    const int left = ws.acquire();
    const int right = ws.acquire();
    q = ws.at(node.slot);  // the pool may have grown
    detail::de_casteljau_split(q, n, 1, 0.5, work, ws.at(left), ws.at(right));
    ws.release(node.slot);
    const double mid = node.a + 0.5 * w;
    offer(ws.at(left)[n], mid);
    const Node children[2] = {{node.a, mid, min_coeff(ws.at(left), n), left},
                              {mid, node.b, min_coeff(ws.at(right), n), right}};
    for (const Node& ch : children) {
      if (ch.lower >= out.upper - tol) {
        settled = std::min(settled, ch.lower);
        ws.release(ch.slot);
      } else {
        ws.heap.push_back(ch);
        std::push_heap(ws.heap.begin(), ws.heap.end(), NodeGreater{});
      }
    }
  }
  if (!ws.heap.empty()) settled = std::min(settled, ws.heap.front().lower);
  out.lower = std::min(settled, out.upper);
  return out;
}

double rounding_allowance(const double* c, int n) {
  double m = 0.0;
  for (int i = 0; i <= n; ++i) m = std::max(m, std::abs(c[i]));
  return kRoundingFactor * (n + 1) * kEps * m;
}

std::optional<std::string> check_input(const double* c, int n, double t0, double tf,
                                       const BoundOptions& options) {
  if (auto why = options.validate()) return why;
  if (n < 0) return "degree " + std::to_string(n) + " must be >= 0";
  if (!std::isfinite(t0) || !std::isfinite(tf) || !(tf > t0))
    return "interval [" + num(t0) + ", " + num(tf) + "] s must be finite with tf > t0";
  for (int i = 0; i <= n; ++i)
    if (!std::isfinite(c[i]))
      return "coefficient " + std::to_string(i) + " is " + num(c[i]) +
             "; coefficients must be finite";
  return std::nullopt;
}

Extremum run_minimum(const double* c, int n, double t0, double tf, const BoundOptions& options,
                     double accept, double reject) {
  Extremum e;
  if (auto why = check_input(c, n, t0, tf, options)) {
    e.status = BoundStatus::kInvalidInput;
    e.message = *why;
    return e;
  }
  const Search s = bb_minimum(c, n, options.tolerance, options.max_iterations, accept, reject);
  e.rounding = rounding_allowance(c, n);
  e.lower = s.lower - e.rounding;
  e.upper = s.upper + e.rounding;
  e.value = s.upper;
  e.time = t0 + s.s_upper * (tf - t0);
  e.iterations = s.iterations;
  const bool early = s.lower >= accept || s.upper < reject;
  if (s.exhausted && !early && s.upper - s.lower > options.tolerance) {
    e.status = BoundStatus::kToleranceNotReached;
    e.message = "stopped after " + std::to_string(s.iterations) + " sub-intervals with width " +
                num(s.upper - s.lower) + " > tolerance " + num(options.tolerance);
  } else {
    e.status = BoundStatus::kConverged;
  }
  return e;
}

Extremum negated(Extremum e) {
  std::swap(e.lower, e.upper);
  e.lower = -e.lower;
  e.upper = -e.upper;
  e.value = -e.value;
  return e;
}

/// The verdict of "f ≥ c" from a (possibly early-stopped) certified minimum.
BoundCheck verdict_at_least(const Extremum& m, double c) {
  BoundCheck out;
  out.extremum = m;
  out.time = m.time;
  out.value = m.value;
  if (!m.bounded()) {
    out.verdict = Verdict::kUndecided;
    out.margin = -kInf;
    return out;
  }
  out.margin = m.lower - c;
  if (m.lower >= c)
    out.verdict = Verdict::kSatisfied;
  else if (m.upper < c)
    out.verdict = Verdict::kViolated;
  else
    out.verdict = Verdict::kUndecided;
  return out;
}

}  // namespace

std::optional<std::string> BoundOptions::validate() const {
  if (!(tolerance > 0.0) || !std::isfinite(tolerance))
    return "BoundOptions.tolerance = " + num(tolerance) + " must be finite and > 0";
  if (max_iterations < 1)
    return "BoundOptions.max_iterations = " + std::to_string(max_iterations) + " must be >= 1";
  return std::nullopt;
}

const char* to_string(BoundStatus s) {
  switch (s) {
    case BoundStatus::kConverged:
      return "converged";
    case BoundStatus::kToleranceNotReached:
      return "tolerance_not_reached";
    case BoundStatus::kNonPositiveWeight:
      return "non_positive_weight";
    case BoundStatus::kInvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::kSatisfied:
      return "satisfied";
    case Verdict::kViolated:
      return "violated";
    case Verdict::kUndecided:
      return "undecided";
  }
  return "unknown";
}

Extremum minimum(const double* coeffs, int n, double t0, double tf, const BoundOptions& options) {
  return run_minimum(coeffs, n, t0, tf, options, kInf, -kInf);
}

Extremum maximum(const double* coeffs, int n, double t0, double tf, const BoundOptions& options) {
  std::vector<double> neg(coeffs, coeffs + std::max(n + 1, 0));
  for (double& v : neg) v = -v;
  return negated(run_minimum(neg.data(), n, t0, tf, options, kInf, -kInf));
}

BoundCheck certify_at_least(const double* coeffs, int n, double t0, double tf, double c,
                            const BoundOptions& options) {
  if (!std::isfinite(c)) {
    BoundCheck out;
    out.extremum.message = "bound c = " + num(c) + " must be finite";
    out.margin = -kInf;
    return out;
  }
  // Stop once the lower bound clears c (plus rounding) or a value below c (minus rounding) is seen.
  const double r = n >= 0 ? rounding_allowance(coeffs, n) : 0.0;
  return verdict_at_least(run_minimum(coeffs, n, t0, tf, options, c + r, c - r), c);
}

BoundCheck certify_at_most(const double* coeffs, int n, double t0, double tf, double c,
                           const BoundOptions& options) {
  std::vector<double> neg(coeffs, coeffs + std::max(n + 1, 0));
  for (double& v : neg) v = -v;
  BoundCheck out = certify_at_least(neg.data(), n, t0, tf, -c, options);
  out.value = -out.value;
  out.extremum = negated(out.extremum);
  return out;
}

// ---- rational
// ------------------------------------------------------------------------------------

namespace {

constexpr int kDinkelbachIterations = 100;

Extremum rational_minimum(const RationalCurve<1>& r, const BoundOptions& options, double accept,
                          double reject) {
  Extremum e;
  if (auto why = options.validate()) {
    e.status = BoundStatus::kInvalidInput;
    e.message = *why;
    return e;
  }
  const int n = r.degree();
  const double t0 = r.t0(), tf = r.tf();
  const double* num_c = r.numerator().control_points().data();
  const double* den_c = r.denominator().control_points().data();

  // A positive denominator is required. With all weights > 0 it is immediate (convex hull), and
  // the smallest weight bounds W from below; otherwise W's certified minimum must be positive.
  double w_min = min_coeff(den_c, n);
  if (!(w_min > 0.0)) {
    BoundOptions o = options;
    const Extremum wm = minimum(den_c, n, t0, tf, o);
    if (!wm.bounded() || !(wm.lower > 0.0)) {
      e.status = BoundStatus::kNonPositiveWeight;
      e.message = "a weight is <= 0 (smallest " + num(w_min) +
                  ") and the denominator is not certified positive on [" + num(t0) + ", " +
                  num(tf) + "] (certified minimum in [" + num(wm.lower) + ", " + num(wm.upper) +
                  "]): no bound";
      return e;
    }
    w_min = wm.lower;
  }

  auto value_at = [&](double t) { return r(t)(0); };
  // Start from the best of the end points and the smallest control point's parameter.
  double t_best = t0, c = value_at(t0);
  if (value_at(tf) < c) {
    t_best = tf;
    c = value_at(tf);
  }
  std::vector<double> h(n + 1);
  int iterations = 0;
  for (int it = 0; it < kDinkelbachIterations; ++it) {
    // h = N − c W; min h ≥ L ⇒ r ≥ c + min(L, 0)/w_min.
    for (int k = 0; k <= n; ++k) h[k] = num_c[k] - c * den_c[k];
    BoundOptions o = options;
    o.tolerance = options.tolerance * w_min;
    const double accept_h = (accept - c) * w_min;  // r ≥ accept once L ≥ (accept − c)·w_min, L ≤ 0
    const Extremum m = run_minimum(h.data(), n, t0, tf, o, accept_h < 0 ? accept_h : kInf, -kInf);
    iterations += m.iterations;
    if (!m.bounded()) {
      e = m;
      return e;
    }
    const double lower = c + std::min(m.lower, 0.0) / w_min;
    const double t_new = m.time;
    const double c_new = value_at(t_new);
    const bool improved = c_new < c;
    if (improved) {
      c = c_new;
      t_best = t_new;
    }
    const double rounding =
        kRoundingFactor * (n + 1) * kEps * std::max(std::abs(c), 1.0) + m.rounding / w_min;
    if (!improved || c - lower <= options.tolerance || lower >= accept || c < reject ||
        it + 1 == kDinkelbachIterations) {
      e.status = (c - lower <= options.tolerance + 2 * rounding || lower >= accept || c < reject)
                     ? BoundStatus::kConverged
                     : BoundStatus::kToleranceNotReached;
      if (e.status == BoundStatus::kToleranceNotReached)
        e.message =
            "rational minimum: width " + num(c - lower) + " > tolerance " + num(options.tolerance);
      e.lower = std::min(lower, c) - rounding;
      e.upper = c + rounding;
      e.value = c;
      e.time = t_best;
      e.rounding = rounding;
      e.iterations = iterations;
      return e;
    }
  }
  return e;  // not reached
}

RationalCurve<1> negated(const RationalCurve<1>& r) {
  return RationalCurve<1>::ratio(-r.numerator(), r.denominator());
}

}  // namespace

Extremum minimum(const RationalCurve<1>& r, const BoundOptions& options) {
  return rational_minimum(r, options, kInf, -kInf);
}

Extremum maximum(const RationalCurve<1>& r, const BoundOptions& options) {
  return negated(rational_minimum(negated(r), options, kInf, -kInf));
}

BoundCheck certify_at_least(const RationalCurve<1>& r, double c, const BoundOptions& options) {
  return verdict_at_least(rational_minimum(r, options, c, c), c);
}

BoundCheck certify_at_most(const RationalCurve<1>& r, double c, const BoundOptions& options) {
  BoundCheck out = verdict_at_least(rational_minimum(negated(r), options, -c, -c), -c);
  out.value = -out.value;
  out.extremum = negated(out.extremum);
  return out;
}

}  // namespace vigil::bernstein
