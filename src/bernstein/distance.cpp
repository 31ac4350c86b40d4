#include "vigil/bernstein/distance.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "vigil/bernstein/binomial.hpp"
#include "vigil/bernstein/gjk.hpp"

namespace vigil::bernstein {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = std::numeric_limits<double>::epsilon();
/// Subdivision depth cap per curve in the pair search: midpoint splits keep the parameters dyadic
/// (exact) down to ~2^-52; the rounding allowance is computed for this depth.
constexpr int kMaxDepth = 50;
/// Newton polishes of candidate closest pairs per search (each costs a few curve evaluations).
constexpr int kMaxPolish = 24;
constexpr int kNewtonIterations = 12;
/// Step halvings of the Newton polish before it gives up on a direction.
constexpr int kMaxHalvings = 6;
/// Coordinates beyond this magnitude (m) would overflow squared distances: rejected as input.
constexpr double kMaxCoordinate = 1e150;
/// GJK lower bounds of a node are computed to this fraction of the search tolerance.
constexpr double kGjkToleranceFraction = 0.05;

/// Shortest round-trip text of v, for messages.
constexpr auto num = &vigil::bernstein::detail::format_number;

Distance invalid(std::string message) {
  Distance d;
  d.status = BoundStatus::kInvalidInput;
  d.message = std::move(message);
  return d;
}

SeparationCheck invalid_check(std::string message) {
  SeparationCheck c;
  c.bounds = invalid(std::move(message));
  return c;
}

void ensure(std::vector<double>& v, size_t n) {
  if (v.size() < n) v.resize(n);
}

std::optional<std::string> check_view(const char* who, const char* name, int dim,
                                      const detail::CurveView& c) {
  if (c.cp == nullptr || c.degree < 0)
    return std::string(who) + ": curve " + name + " has no control points";
  if (!std::isfinite(c.t0) || !std::isfinite(c.tf) || !(c.tf > c.t0))
    return std::string(who) + ": curve " + name + " interval [" + num(c.t0) + ", " + num(c.tf) +
           "] s must be finite with tf > t0";
  for (int k = 0; k <= c.degree; ++k)
    for (int i = 0; i < dim; ++i)
      if (!(std::abs(c.cp[k * dim + i]) <= kMaxCoordinate))
        return std::string(who) + ": curve " + name + " control point " + std::to_string(k) +
               " coordinate " + std::to_string(i) + " is " + num(c.cp[k * dim + i]) +
               " m; control points must be finite with magnitude <= 1e150";
  return std::nullopt;
}

std::optional<std::string> check_threshold(const char* who, const char* name, double d) {
  if (!std::isfinite(d) || !(d >= 0.0))
    return std::string(who) + ": " + name + " = " + num(d) + " m must be finite and >= 0";
  return std::nullopt;
}

std::optional<std::string> check_points(const char* who, const char* name, const double* p,
                                        int count, int dim) {
  if (p == nullptr || count < 1)
    return std::string(who) + ": " + name + " needs at least one point";
  for (int i = 0; i < count * dim; ++i)
    if (!(std::abs(p[i]) <= kMaxCoordinate))
      return std::string(who) + ": " + name + " point " + std::to_string(i / dim) + " coordinate " +
             std::to_string(i % dim) + " is " + num(p[i]) +
             " m; coordinates must be finite with magnitude <= 1e150";
  return std::nullopt;
}

/// Restriction of n+1 points (dim coordinates) to the normalised sub-interval [s0, s1] ⊆ [0, 1]
/// by two de Casteljau subdivisions.
void restrict_raw(const double* cp, int n, int dim, double s0, double s1, double* work, double* tmp,
                  double* out) {
  const int count = (n + 1) * dim;
  std::copy(cp, cp + count, out);
  if (n == 0) return;
  if (s0 > 0.0) {
    detail::de_casteljau_split(out, n, dim, s0, work, nullptr, tmp);
    std::copy(tmp, tmp + count, out);
  }
  if (s1 < 1.0) {
    const double s = (s1 - s0) / (1.0 - s0);
    detail::de_casteljau_split(out, n, dim, s, work, tmp, nullptr);
    std::copy(tmp, tmp + count, out);
  }
}

/// Largest |coordinate difference| of consecutive control points (per-coordinate hodograph bound
/// times duration / n).
double max_step(const double* cp, int n, int dim) {
  double m = 0.0;
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < dim; ++i)
      m = std::max(m, std::abs(cp[(k + 1) * dim + i] - cp[k * dim + i]));
  return m;
}

// ---- the squared-distance polynomial (temporal, point, disc) -----------------------------------

/// g = a − b on [lo, hi] as computed, and f = ‖g‖², with the bounds that relate them to the exact
/// difference h of the given curves: ‖g(t) − h(t)‖ ≤ delta, |f_k − (‖g‖²)_k| ≤ rf.
struct NormPoly {
  int dim = 0;
  int n = 0;
  double lo = 0.0, hi = 0.0;
  const double* g = nullptr;  // (n+1)·dim
  const double* f = nullptr;  // 2n+1
  double delta = 0.0;         // m
  double rf = 0.0;            // m²
  double eval = 0.0;          // m; error of evaluating ‖g(t)‖ by de Casteljau
  double fmin = 0.0;          // min_k f_k: exact lower bound of the polynomial with coefficients f
  double* work = nullptr;     // scratch of (2n+1)·dim doubles
};

struct TemporalWorkspace {
  std::vector<double> a, b, ra, rb, ea, eb, g, f, work, tmp, binom;
};

TemporalWorkspace& temporal_workspace() {
  thread_local TemporalWorkspace ws;
  return ws;
}

/// Builds g and f for curves a and b (b may be a constant: degree 0) on [lo, hi] (lo ≤ hi inside
/// both intervals; lo == hi evaluates at the single instant).
NormPoly build_norm_poly(int dim, const detail::CurveView& a, const detail::CurveView& b, double lo,
                         double hi) {
  TemporalWorkspace& ws = temporal_workspace();
  const int na = a.degree, nb = b.degree;
  const int n = lo < hi ? std::max(na, nb) : 0;
  const size_t big = static_cast<size_t>(std::max({na, nb, 2 * n}) + 1) * dim;
  for (auto* v : {&ws.a, &ws.b, &ws.ra, &ws.rb, &ws.ea, &ws.eb, &ws.g, &ws.tmp}) ensure(*v, big);
  ensure(ws.work, big + 2 * static_cast<size_t>(dim));
  ensure(ws.f, 2 * n + 1);
  ensure(ws.binom, n + 1);

  // Shift both curves by the centre of their common bounding box: the rounding of everything below
  // is then relative to the extent of the curves, not to their absolute position.
  double m_ext = 0.0;
  for (int i = 0; i < dim; ++i) {
    double mn = kInf, mx = -kInf;
    for (int k = 0; k <= na; ++k)
      mn = std::min(mn, a.cp[k * dim + i]), mx = std::max(mx, a.cp[k * dim + i]);
    for (int k = 0; k <= nb; ++k)
      mn = std::min(mn, b.cp[k * dim + i]), mx = std::max(mx, b.cp[k * dim + i]);
    const double c = 0.5 * (mn + mx);
    for (int k = 0; k <= na; ++k) {
      ws.a[k * dim + i] = a.cp[k * dim + i] - c;
      m_ext = std::max(m_ext, std::abs(ws.a[k * dim + i]));
    }
    for (int k = 0; k <= nb; ++k) {
      ws.b[k * dim + i] = b.cp[k * dim + i] - c;
      m_ext = std::max(m_ext, std::abs(ws.b[k * dim + i]));
    }
  }
  const double sa0 = std::clamp((lo - a.t0) / (a.tf - a.t0), 0.0, 1.0);
  const double sa1 = std::clamp((hi - a.t0) / (a.tf - a.t0), 0.0, 1.0);
  const double sb0 = std::clamp((lo - b.t0) / (b.tf - b.t0), 0.0, 1.0);
  const double sb1 = std::clamp((hi - b.t0) / (b.tf - b.t0), 0.0, 1.0);

  NormPoly p;
  p.dim = dim;
  p.n = n;
  p.lo = lo;
  p.hi = hi;
  if (lo < hi) {
    restrict_raw(ws.a.data(), na, dim, sa0, sa1, ws.work.data(), ws.tmp.data(), ws.ra.data());
    restrict_raw(ws.b.data(), nb, dim, sb0, sb1, ws.work.data(), ws.tmp.data(), ws.rb.data());
    elevate_raw(ws.ra.data(), dim, na, n, dim, ws.ea.data(), dim);
    elevate_raw(ws.rb.data(), dim, nb, n, dim, ws.eb.data(), dim);
  } else {
    detail::de_casteljau(ws.a.data(), na, dim, sa0, ws.work.data(), ws.ea.data());
    detail::de_casteljau(ws.b.data(), nb, dim, sb0, ws.work.data(), ws.eb.data());
  }
  double gmax = 0.0;
  for (int i = 0; i < (n + 1) * dim; ++i) {
    ws.g[i] = ws.ea[i] - ws.eb[i];
    gmax = std::max(gmax, std::abs(ws.g[i]));
  }
  // f = ‖g‖²: f_k = Σ_{i+j=k} C(n,i) C(n,j) (g_i · g_j) / C(2n,k) (Eq. 27 summed over coordinates).
  for (int i = 0; i <= n; ++i) ws.binom[i] = binomial(n, i);
  double* f = ws.f.data();
  std::fill(f, f + 2 * n + 1, 0.0);
  for (int i = 0; i <= n; ++i) {
    for (int j = i; j <= n; ++j) {
      double gg = 0.0;
      for (int d = 0; d < dim; ++d) gg += ws.g[i * dim + d] * ws.g[j * dim + d];
      f[i + j] += (i == j ? 1.0 : 2.0) * ws.binom[i] * ws.binom[j] * gg;
    }
  }
  double fmin = kInf;
  for (int k = 0; k <= 2 * n; ++k) {
    f[k] /= binomial(2 * n, k);
    fmin = std::min(fmin, f[k]);
  }
  const int nn = std::max(na, nb);
  // Per-coordinate error of g: shift (ε), two subdivisions at general s (≈ 2n ε each), elevation
  // (≈ 2(n+2) ε), subtraction; written generously.
  double delta_coord = (8.0 * nn + 16.0) * kEps * m_ext;
  // The normalised restriction parameters (lo − t0)/(tf − t0) carry a relative error of a few ε
  // (differences of exact doubles, one division), i.e. a time error ≤ 4ε·(tf − t0); the position
  // then moves by at most that times the speed bound n·max step/(tf − t0).
  delta_coord +=
      8.0 * kEps * (na * max_step(ws.a.data(), na, dim) + nb * max_step(ws.b.data(), nb, dim));
  p.delta = std::sqrt(static_cast<double>(dim)) * delta_coord;
  p.rf = 2.0 * (dim + n + 6) * kEps * dim * gmax * gmax;
  p.eval = std::sqrt(static_cast<double>(dim)) * (4.0 * n + 8.0) * kEps * gmax;
  p.fmin = fmin;
  p.g = ws.g.data();
  p.f = f;
  p.work = ws.work.data();
  return p;
}

/// ‖g(t)‖ as evaluated (true ‖h(t)‖ within eval + delta of it).
double norm_at(const NormPoly& p, double t) {
  const double s = p.hi > p.lo ? std::clamp((t - p.lo) / (p.hi - p.lo), 0.0, 1.0) : 0.0;
  double out[16];
  double* o = p.dim <= 16 ? out : p.work + (p.n + 1) * p.dim;
  detail::de_casteljau(p.g, p.n, p.dim, s, p.work, o);
  double ss = 0.0;
  for (int i = 0; i < p.dim; ++i) ss += o[i] * o[i];
  return std::sqrt(ss);
}

/// Certified bounds [lower, upper] of min ‖h‖ from a certified extremum of f (lower clipped at 0).
struct NormBounds {
  double lower, upper, raw_width;
};

NormBounds norm_bounds(const NormPoly& p, const Extremum& e) {
  const double l2 = std::max(e.lower, p.fmin);
  const double u2 = e.upper;
  const double raw_l2 = std::max(e.lower + e.rounding, p.fmin);
  const double raw_u2 = e.upper - e.rounding;
  NormBounds b;
  b.lower = std::max(0.0, std::sqrt(std::max(l2 - p.rf, 0.0)) - p.delta);
  b.upper = std::sqrt(std::max(u2 + p.rf, 0.0)) + p.delta;
  b.raw_width = std::max(0.0, std::sqrt(std::max(raw_u2, 0.0)) - std::sqrt(std::max(raw_l2, 0.0)));
  return b;
}

/// Distance of ‖h‖ − radius (clipped at 0) from a certified extremum of f.
Distance to_distance(const NormPoly& p, const Extremum& e, double radius) {
  Distance d;
  d.status = e.status;
  d.message = e.message;
  d.iterations = e.iterations;
  d.time_a = d.time_b = e.time;
  if (!e.bounded()) return d;
  const NormBounds b = norm_bounds(p, e);
  d.lower = std::max(0.0, b.lower - radius);
  d.upper = std::max(0.0, b.upper - radius);
  d.rounding = std::max(0.0, 0.5 * ((b.upper - b.lower) - b.raw_width));
  return d;
}

/// The extremum of a degree-0 or single-instant polynomial (no search needed).
Extremum constant_extremum(const NormPoly& p) {
  Extremum e;
  e.status = BoundStatus::kConverged;
  e.lower = e.upper = e.value = p.f[0];
  e.time = p.lo;
  return e;
}

Extremum norm_minimum(const NormPoly& p, const DistanceOptions& options) {
  if (!(p.hi > p.lo)) return constant_extremum(p);
  const double tol = options.tolerance;
  BoundOptions bo;
  // sqrt(U) ≤ sqrt(L) + tol whenever U − L ≤ tol·(tol + 2·sqrt(L0)) and L0 ≤ L.
  bo.tolerance = tol * (tol + 2.0 * std::sqrt(std::max(p.fmin, 0.0)));
  bo.max_iterations = options.max_iterations;
  return minimum(p.f, 2 * p.n, p.lo, p.hi, bo);
}

std::optional<std::string> common_interval(const char* who, const detail::CurveView& a,
                                           const detail::CurveView& b, double& lo, double& hi) {
  lo = std::max(a.t0, b.t0);
  hi = std::min(a.tf, b.tf);
  if (!(lo <= hi))
    return std::string(who) + ": intervals [" + num(a.t0) + ", " + num(a.tf) + "] and [" +
           num(b.t0) + ", " + num(b.tf) + "] s have no common time";
  return std::nullopt;
}

/// The check ‖h(t)‖ ≥ thr for all t (thr = radius + d); results reported for ‖h‖ − radius.
SeparationCheck norm_check(const NormPoly& p, double radius, double d,
                           const DistanceOptions& options) {
  const double thr = radius + d;
  const double tol = options.tolerance;
  SeparationCheck out;
  Extremum e;
  if (p.hi > p.lo) {
    BoundOptions bo;
    bo.tolerance = tol * (tol + 2.0 * thr);
    bo.max_iterations = options.max_iterations;
    // Raised threshold: f ≥ (thr + delta)² + rf on the computed polynomial implies ‖h‖ ≥ thr.
    const double c = (thr + p.delta) * (thr + p.delta) + p.rf;
    const BoundCheck bc = certify_at_least(p.f, 2 * p.n, p.lo, p.hi, c, bo);
    e = bc.extremum;
    e.time = bc.time;
  } else {
    e = constant_extremum(p);
  }
  if (!e.bounded()) {
    out.bounds = to_distance(p, e, 0.0);
    return out;
  }
  NormBounds b = norm_bounds(p, e);
  double t_witness = e.time;
  double at = norm_at(p, t_witness);
  if (b.lower < thr && !(at + p.eval + p.delta < thr)) {
    // Neither certain yet (margin within rounding or tolerance): the full certified minimum.
    const Extremum full = norm_minimum(p, options);
    if (full.bounded()) {
      const NormBounds fb = norm_bounds(p, full);
      e.iterations += full.iterations;
      e.status = full.status;
      e.message = full.message;
      e.lower = std::max(e.lower, full.lower);
      if (full.upper < e.upper) {
        e.upper = full.upper;
        e.time = full.time;
        e.value = full.value;
      }
      e.rounding = std::max(e.rounding, full.rounding);
      b.lower = std::max(b.lower, fb.lower);
      if (fb.upper < thr) {
        // Realised: the exact distance at full.time is at most fb.upper.
        t_witness = full.time;
        at = norm_at(p, t_witness);
        b.upper = fb.upper;
      }
    }
  }
  // bounds: the (clipped) distance to the disc; margin and distance: signed, ‖h‖ − radius − d.
  out.bounds = to_distance(p, e, 0.0);
  out.bounds.lower = std::max(0.0, std::max(out.bounds.lower, b.lower) - radius);
  out.bounds.upper = std::max(0.0, out.bounds.upper - radius);
  out.margin = b.lower - thr;
  out.time_a = out.time_b = t_witness;
  out.distance = at - radius;
  if (b.lower >= thr || !(thr > 0.0)) {  // thr = 0: "‖h‖ ≥ 0" holds trivially
    out.verdict = Verdict::kSatisfied;
  } else if (at + p.eval + p.delta < thr || b.upper < thr) {
    out.verdict = Verdict::kViolated;
  } else {
    out.verdict = Verdict::kUndecided;
  }
  return out;
}

// ---- pair search (spatial distance, curve-to-polytope distance) -------------------------------

struct Node {
  double lower;  // certified lower bound of the distance on this pair (before rounding)
  double sa0, sa1, sb0, sb1;  // normalised parameter boxes of a and b
  double dir[3];              // warm-start direction for GJK (parent's point_a − point_b)
  int slot;
  int depth_a, depth_b;
  bool evaluated;
  bool has_dir;
};

struct NodeGreater {
  bool operator()(const Node& x, const Node& y) const { return x.lower > y.lower; }
};

struct PairWorkspace {
  std::vector<double> a, b, pool, work;
  std::vector<int> free_slots;
  std::vector<Node> heap;
  int stride = 0;
  int slots = 0;

  void reset(int stride_doubles) {
    stride = stride_doubles;
    slots = 0;
    free_slots.clear();
    heap.clear();
  }
  int acquire() {
    if (!free_slots.empty()) {
      const int s = free_slots.back();
      free_slots.pop_back();
      return s;
    }
    const int s = slots++;
    const size_t need = static_cast<size_t>(slots) * stride;
    if (pool.size() < need) pool.resize(std::max(pool.size() * 2, need));
    return s;
  }
  void release(int s) { free_slots.push_back(s); }
  double* at(int s) { return pool.data() + static_cast<size_t>(s) * stride; }
};

PairWorkspace& pair_workspace() {
  thread_local PairWorkspace ws;
  return ws;
}

template <int Dim>
using Vec = Eigen::Matrix<double, Dim, 1>;

/// p, dp/ds, d²p/ds² at normalised s (de Casteljau down to three points).
template <int Dim>
void eval2(const double* cp, int n, double s, double* work, Vec<Dim>& p, Vec<Dim>& d1,
           Vec<Dim>& d2) {
  d1.setZero();
  d2.setZero();
  const int count = (n + 1) * Dim;
  for (int i = 0; i < count; ++i) work[i] = cp[i];
  const double u = 1.0 - s;
  for (int r = n; r >= 1; --r) {
    if (r == 2)
      for (int i = 0; i < Dim; ++i)
        d2[i] = n * (n - 1.0) * (work[2 * Dim + i] - 2.0 * work[Dim + i] + work[i]);
    if (r == 1)
      for (int i = 0; i < Dim; ++i) d1[i] = n * (work[Dim + i] - work[i]);
    const int len = r * Dim;
    for (int i = 0; i < len; ++i) work[i] = u * work[i] + s * work[i + Dim];
  }
  for (int i = 0; i < Dim; ++i) p[i] = work[i];
}

template <int Dim>
Vec<Dim> eval(const double* cp, int n, double s, double* work) {
  Vec<Dim> p;
  detail::de_casteljau(cp, n, Dim, s, work, p.data());
  return p;
}

/// Squared diagonal of the bounding box of n+1 points.
template <int Dim>
double extent2(const double* cp, int n) {
  double e = 0.0;
  for (int i = 0; i < Dim; ++i) {
    double mn = cp[i], mx = cp[i];
    for (int k = 1; k <= n; ++k)
      mn = std::min(mn, cp[k * Dim + i]), mx = std::max(mx, cp[k * Dim + i]);
    e += (mx - mn) * (mx - mn);
  }
  return e;
}

/// Best-first branch-and-bound over pairs (sub-curve of a, sub-curve of b) — or over sub-curves of
/// a against a fixed convex hull B when `b_curve` is false. Works on shifted copies in the
/// workspace; all distances are "raw" (before the rounding allowance r).
template <int Dim>
class PairSearch {
 public:
  PairSearch(PairWorkspace& ws, int na, int nb, int nb_points, bool b_curve, double tol_eff,
             double rounding, double check, int max_iterations)
      : ws_(ws),
        na_(na),
        nb_(nb),
        nbp_(nb_points),
        b_curve_(b_curve),
        tol_(tol_eff),
        r_(rounding),
        check_(check),
        max_iterations_(max_iterations) {}

  double best = kInf;  // raw distance of the best realised pair
  double s_best = 0.0, t_best = 0.0;
  double lower = 0.0;  // raw certified lower bound at the end
  int iterations = 0;
  bool exhausted = false;

  void run() {
    const int sa = (na_ + 1) * Dim;
    const int sb = b_curve_ ? (nb_ + 1) * Dim : 0;
    ws_.reset(sa + sb);
    const double* A = ws_.a.data();
    const double* B = ws_.b.data();
    const int root = ws_.acquire();
    std::copy(A, A + sa, ws_.at(root));
    if (b_curve_) std::copy(B, B + sb, ws_.at(root) + sa);

    // Exact curve points first: the four end pairs (Property A.1).
    if (b_curve_) {
      for (double s : {0.0, 1.0})
        for (double t : {0.0, 1.0}) offer_pair(s, t);
    } else {
      offer_hull(0.0);
      offer_hull(1.0);
    }
    double settled = kInf;  // min lower bound of the regions taken out of the search
    Node node{0.0, 0.0, 1.0, 0.0, 1.0, {0.0, 0.0, 0.0}, root, 0, 0, false, false};
    ws_.heap.push_back(node);
    while (!ws_.heap.empty()) {
      if (violated()) break;
      std::pop_heap(ws_.heap.begin(), ws_.heap.end(), NodeGreater{});
      node = ws_.heap.back();
      ws_.heap.pop_back();
      if (node.lower >= threshold()) {
        settled = std::min(settled, node.lower);
        ws_.release(node.slot);
        break;  // best-first: every queued node has a lower bound ≥ this one
      }
      if (!node.evaluated) {
        evaluate(node);
        if (node.lower >= threshold() || violated()) {
          settled = std::min(settled, node.lower);
          ws_.release(node.slot);
          continue;
        }
        if (!ws_.heap.empty() && node.lower > ws_.heap.front().lower) {
          ws_.heap.push_back(node);
          std::push_heap(ws_.heap.begin(), ws_.heap.end(), NodeGreater{});
          continue;
        }
      }
      if (iterations >= max_iterations_) {
        exhausted = true;
        settled = std::min(settled, node.lower);
        ws_.release(node.slot);
        break;
      }
      ++iterations;
      split(node, settled);
    }
    if (!ws_.heap.empty()) settled = std::min(settled, ws_.heap.front().lower);
    lower = std::min(settled, best);
  }

 private:
  bool violated() const { return check_ < kInf && best + r_ < check_; }
  double threshold() const { return std::min(best - tol_, check_ + r_); }

  void offer(double d, double s, double t) {
    if (d < best) {
      best = d;
      s_best = s;
      t_best = t;
    }
  }

  double offer_pair(double s, double t) {
    const Vec<Dim> pa = eval<Dim>(ws_.a.data(), na_, s, ws_.work.data());
    const Vec<Dim> pb = eval<Dim>(ws_.b.data(), nb_, t, ws_.work.data());
    const double d = (pa - pb).norm();
    offer(d, s, t);
    return d;
  }

  GjkResult<Dim> point_to_hull(const Vec<Dim>& p) const {
    GjkOptions o;
    o.abs_tolerance = 0.01 * tol_;
    o.rel_tolerance = 1e-15;
    return gjk_distance<Dim>(p.data(), 1, ws_.b.data(), nbp_, o);
  }

  double offer_hull(double s) {
    const Vec<Dim> pa = eval<Dim>(ws_.a.data(), na_, s, ws_.work.data());
    const GjkResult<Dim> g = point_to_hull(pa);
    const double d = g.upper - g.rounding;  // ‖pa − q‖ for a point q of the hull
    offer(d, s, s);
    return d;
  }

  void evaluate(Node& node) {
    const double* cpa = ws_.at(node.slot);
    const double* cpb = b_curve_ ? cpa + (na_ + 1) * Dim : ws_.b.data();
    const int nbp = b_curve_ ? nb_ + 1 : nbp_;
    GjkOptions o;
    o.abs_tolerance = kGjkToleranceFraction * tol_;
    o.rel_tolerance = 1e-15;
    o.stop_above = threshold();
    // Once the hulls are proven closer than the pruning threshold the node will be split anyway;
    // its children get their own (tighter) bounds.
    o.stop_below = o.stop_above;
    const GjkResult<Dim> g =
        gjk_distance<Dim>(cpa, na_ + 1, cpb, nbp, o, node.has_dir ? node.dir : nullptr);
    node.evaluated = true;
    if (!g.bounded()) return;  // cannot happen for finite input; keep the inherited bound
    node.lower = std::max(node.lower, g.lower);
    for (int i = 0; i < Dim; ++i) node.dir[i] = g.direction[i];
    node.has_dir = true;
    if (g.status == GjkStatus::kStoppedAbove) return;
    // The closest points of the hulls, mapped to parameters through their weights: close to the
    // closest pair of the sub-curves once they are nearly flat.
    const double before = best;
    const double s = node.sa0 + (node.sa1 - node.sa0) * (na_ > 0 ? g.mean_index_a() / na_ : 0.5);
    if (b_curve_) {
      const double t = node.sb0 + (node.sb1 - node.sb0) * (nb_ > 0 ? g.mean_index_b() / nb_ : 0.5);
      const double d = offer_pair(s, t);
      if ((d < before - tol_ || polishes_ == 0) && polishes_ < kMaxPolish) polish_pair(s, t);
    } else {
      const double d = offer_hull(s);
      if ((d < before - tol_ || polishes_ == 0) && polishes_ < kMaxPolish) polish_hull(s);
    }
  }

  void split(const Node& node, double& settled) {
    const int sa = (na_ + 1) * Dim;
    const double* cpa = ws_.at(node.slot);
    const double ea = node.depth_a < kMaxDepth ? extent2<Dim>(cpa, na_) : 0.0;
    const double eb = b_curve_ && node.depth_b < kMaxDepth ? extent2<Dim>(cpa + sa, nb_) : 0.0;
    if (!(ea > 0.0) && !(eb > 0.0)) {
      // Points (or the depth cap): the hull distance is the distance; nothing left to split.
      if (node.depth_a >= kMaxDepth || node.depth_b >= kMaxDepth) exhausted = true;
      settled = std::min(settled, node.lower);
      ws_.release(node.slot);
      return;
    }
    const bool split_a = ea >= eb;
    const int left = ws_.acquire();
    const int right = ws_.acquire();
    double* src = ws_.at(node.slot);  // the pool may have moved
    double* lp = ws_.at(left);
    double* rp = ws_.at(right);
    Node cl = node, cr = node;
    cl.slot = left;
    cr.slot = right;
    cl.evaluated = cr.evaluated = false;
    if (split_a) {
      detail::de_casteljau_split(src, na_, Dim, 0.5, ws_.work.data(), lp, rp);
      if (b_curve_) {
        std::copy(src + sa, src + sa + (nb_ + 1) * Dim, lp + sa);
        std::copy(src + sa, src + sa + (nb_ + 1) * Dim, rp + sa);
      }
      const double mid = 0.5 * (node.sa0 + node.sa1);
      cl.sa1 = cr.sa0 = mid;
      cl.depth_a = cr.depth_a = node.depth_a + 1;
      if (b_curve_) {
        // The split point a(mid) is an exact curve point: try it against b's end points.
        const Eigen::Map<const Vec<Dim>> pm(lp + na_ * Dim);
        const Eigen::Map<const Vec<Dim>> b0(src + sa), b1(src + sa + nb_ * Dim);
        offer((pm - b0).norm(), mid, node.sb0);
        offer((pm - b1).norm(), mid, node.sb1);
      }
    } else {
      std::copy(src, src + sa, lp);
      std::copy(src, src + sa, rp);
      detail::de_casteljau_split(src + sa, nb_, Dim, 0.5, ws_.work.data(), lp + sa, rp + sa);
      const double mid = 0.5 * (node.sb0 + node.sb1);
      cl.sb1 = cr.sb0 = mid;
      cl.depth_b = cr.depth_b = node.depth_b + 1;
      const Eigen::Map<const Vec<Dim>> pm(lp + sa + nb_ * Dim);
      const Eigen::Map<const Vec<Dim>> a0(src), a1(src + na_ * Dim);
      offer((a0 - pm).norm(), node.sa0, mid);
      offer((a1 - pm).norm(), node.sa1, mid);
    }
    ws_.release(node.slot);
    for (const Node& ch : {cl, cr}) {
      if (ch.lower >= threshold()) {
        settled = std::min(settled, ch.lower);
        ws_.release(ch.slot);
      } else {
        ws_.heap.push_back(ch);
        std::push_heap(ws_.heap.begin(), ws_.heap.end(), NodeGreater{});
      }
    }
  }

  /// Projected Newton iteration on F(s, t) = ½‖a(s) − b(t)‖² over [0, 1]², with a Gauss–Newton
  /// fallback where the Hessian is not positive definite; a step that does not decrease F is
  /// halved (the value comes with the derivatives of the next iterate, so a step costs one
  /// evaluation per curve). Only realised (evaluated) pairs are offered, so it can only improve
  /// the upper bound.
  void polish_pair(double s, double t) {
    ++polishes_;
    double* work = ws_.work.data();
    Vec<Dim> p, ps, pss, q, qt, qtt;
    double s_acc = s, t_acc = t, f_acc = kInf;  // last accepted iterate
    double ds = 0.0, dt = 0.0;
    int halvings = 0;
    for (int it = 0; it < kNewtonIterations; ++it) {
      eval2<Dim>(ws_.a.data(), na_, s, work, p, ps, pss);
      eval2<Dim>(ws_.b.data(), nb_, t, work, q, qt, qtt);
      const Vec<Dim> r = p - q;
      const double f = r.squaredNorm();
      if (!(f < f_acc)) {
        if (++halvings > kMaxHalvings) break;
        ds *= 0.5;
        dt *= 0.5;
        s = std::clamp(s_acc + ds, 0.0, 1.0);
        t = std::clamp(t_acc + dt, 0.0, 1.0);
        if (s == s_acc && t == t_acc) break;
        continue;
      }
      halvings = 0;
      s_acc = s;
      t_acc = t;
      f_acc = f;
      if (!(f > 0.0)) break;
      const double g0 = ps.dot(r), g1 = -qt.dot(r);
      const bool free0 = !((s <= 0.0 && g0 > 0.0) || (s >= 1.0 && g0 < 0.0));
      const bool free1 = !((t <= 0.0 && g1 > 0.0) || (t >= 1.0 && g1 < 0.0));
      const double jj0 = ps.squaredNorm(), jj1 = qt.squaredNorm(), j01 = -ps.dot(qt);
      double h00 = jj0 + pss.dot(r), h11 = jj1 - qtt.dot(r), h01 = j01;
      const double mu = 1e-12 * (jj0 + jj1) + 1e-300;
      double step_s = 0.0, step_t = 0.0;
      if (free0 && free1) {
        double det = h00 * h11 - h01 * h01;
        if (!(h00 > 0.0 && det > 0.0)) {
          h00 = jj0 + mu;
          h11 = jj1 + mu;
          det = h00 * h11 - h01 * h01;
        }
        if (!(det > 0.0)) break;
        step_s = -(h11 * g0 - h01 * g1) / det;
        step_t = -(h00 * g1 - h01 * g0) / det;
      } else if (free0) {
        const double h = h00 > 0.0 ? h00 : jj0 + mu;
        if (!(h > 0.0)) break;
        step_s = -g0 / h;
      } else if (free1) {
        const double h = h11 > 0.0 ? h11 : jj1 + mu;
        if (!(h > 0.0)) break;
        step_t = -g1 / h;
      } else {
        break;
      }
      const double s1 = std::clamp(s + step_s, 0.0, 1.0);
      const double t1 = std::clamp(t + step_t, 0.0, 1.0);
      if (!(std::abs(s1 - s) + std::abs(t1 - t) > 4.0 * kEps)) break;
      ds = s1 - s;
      dt = t1 - t;
      s = s1;
      t = t1;
    }
    // The accepted iterate's distance, computed exactly as an evaluation would.
    offer(std::sqrt(f_acc), s_acc, t_acc);
  }

  /// Newton on ‖a(s) − q‖² with q the closest hull point of a(s), re-projected each iteration.
  void polish_hull(double s) {
    ++polishes_;
    double* work = ws_.work.data();
    Vec<Dim> p, ps, pss;
    for (int it = 0; it < 8; ++it) {
      eval2<Dim>(ws_.a.data(), na_, s, work, p, ps, pss);
      const GjkResult<Dim> g = point_to_hull(p);
      const double d = g.upper - g.rounding;
      if (!(d > 0.0) || g.overlap) break;
      const Vec<Dim> r = p - g.point_b;
      const double g0 = ps.dot(r);
      if ((s <= 0.0 && g0 > 0.0) || (s >= 1.0 && g0 < 0.0)) break;
      double h = ps.squaredNorm() + pss.dot(r);
      if (!(h > 0.0)) h = ps.squaredNorm() * (1.0 + 1e-12) + 1e-300;
      const double ds = -g0 / h;
      bool accepted = false;
      double step = 1.0, s1 = s;
      for (int k = 0; k < 6 && !accepted; ++k, step *= 0.5) {
        s1 = std::clamp(s + step * ds, 0.0, 1.0);
        const GjkResult<Dim> g1 = point_to_hull(eval<Dim>(ws_.a.data(), na_, s1, work));
        accepted = g1.upper - g1.rounding < d;
      }
      if (!accepted) break;
      const bool tiny = std::abs(s1 - s) <= 4.0 * kEps;
      s = s1;
      if (tiny) break;
    }
    offer_hull(s);
  }

  PairWorkspace& ws_;
  int na_, nb_, nbp_;
  bool b_curve_;
  double tol_, r_, check_;
  int max_iterations_;
  int polishes_ = 0;
};

struct PairOutcome {
  Distance distance;
  double best_raw = kInf;
  double lower_raw = 0.0;
  double rounding = 0.0;
};

/// Shared driver: copies (shifted) control points into the workspace, runs the search and maps
/// the result to a Distance. `b` is a curve when b_curve, else `hull` holds hull_count points.
template <int Dim>
PairOutcome run_pair(const detail::CurveView& a, const detail::CurveView* b, const double* hull,
                     int hull_count, double check, const DistanceOptions& options) {
  PairWorkspace& ws = pair_workspace();
  const bool b_curve = b != nullptr;
  const int na = a.degree;
  const int nb = b_curve ? b->degree : 0;
  const int nbp = b_curve ? nb + 1 : hull_count;
  ensure(ws.a, static_cast<size_t>(na + 1) * Dim);
  ensure(ws.b, static_cast<size_t>(nbp) * Dim);
  ensure(ws.work, static_cast<size_t>(std::max(na, nb) + 1) * Dim);
  const double* bp = b_curve ? b->cp : hull;
  // Common shift to the centre of the joint bounding box (rounding relative to the extent).
  double m_ext = 0.0;
  for (int i = 0; i < Dim; ++i) {
    double mn = kInf, mx = -kInf;
    for (int k = 0; k <= na; ++k)
      mn = std::min(mn, a.cp[k * Dim + i]), mx = std::max(mx, a.cp[k * Dim + i]);
    for (int k = 0; k < nbp; ++k)
      mn = std::min(mn, bp[k * Dim + i]), mx = std::max(mx, bp[k * Dim + i]);
    const double c = 0.5 * (mn + mx);
    for (int k = 0; k <= na; ++k) {
      ws.a[k * Dim + i] = a.cp[k * Dim + i] - c;
      m_ext = std::max(m_ext, std::abs(ws.a[k * Dim + i]));
    }
    for (int k = 0; k < nbp; ++k) {
      ws.b[k * Dim + i] = bp[k * Dim + i] - c;
      m_ext = std::max(m_ext, std::abs(ws.b[k * Dim + i]));
    }
  }
  // Per-coordinate error of any subdivided control point or evaluated curve point: the shift, and
  // ≤ n·ε/2·M per midpoint subdivision level (depth ≤ kMaxDepth) or ≈ 2n·ε·M per evaluation.
  const int nmax = std::max(na, nb);
  const double delta = ((kMaxDepth + 3.0) * (nmax + 2.0) + 2.0) * kEps * m_ext;
  const double sqrt_dim = std::sqrt(static_cast<double>(Dim));
  // Both objects' errors, plus the GJK point-to-hull rounding of the polytope case.
  const double r = 2.0 * sqrt_dim * delta + 4.0 * (Dim + 6) * kEps * sqrt_dim * m_ext;
  const double tol = options.tolerance;
  const double tol_eff = std::max(tol - 2.0 * r, 0.5 * tol);

  PairSearch<Dim> search(ws, na, nb, nbp, b_curve, tol_eff, r, check, options.max_iterations);
  search.run();

  PairOutcome out;
  out.best_raw = search.best;
  out.lower_raw = search.lower;
  out.rounding = r;
  Distance& d = out.distance;
  d.lower = std::max(0.0, search.lower - r);
  d.upper = search.best + r;
  d.rounding = r;
  d.iterations = search.iterations;
  d.time_a = a.t0 + search.s_best * (a.tf - a.t0);
  d.time_b = b_curve ? b->t0 + search.t_best * (b->tf - b->t0) : d.time_a;
  const bool wide = d.upper - d.lower > tol + 2.0 * r;
  if (search.exhausted && wide && !(check < kInf)) {
    d.status = BoundStatus::kToleranceNotReached;
    d.message = "stopped after " + std::to_string(search.iterations) + " subdivisions with width " +
                num(d.upper - d.lower) + " m > tolerance " + num(tol) + " m";
  } else if (search.exhausted && wide) {
    d.status = BoundStatus::kToleranceNotReached;
    d.message = "stopped after " + std::to_string(search.iterations) + " subdivisions";
  } else {
    d.status = BoundStatus::kConverged;
  }
  return out;
}

template <int Dim>
SeparationCheck pair_check(const detail::CurveView& a, const detail::CurveView* b,
                           const double* hull, int hull_count, double d,
                           const DistanceOptions& options) {
  const PairOutcome o = run_pair<Dim>(a, b, hull, hull_count, d, options);
  SeparationCheck c;
  c.bounds = o.distance;
  c.time_a = o.distance.time_a;
  c.time_b = o.distance.time_b;
  c.distance = o.best_raw;
  c.margin = c.bounds.lower - d;
  if (o.best_raw + o.rounding < d) {
    c.verdict = Verdict::kViolated;
  } else if (o.lower_raw - o.rounding >= d || !(d > 0.0)) {  // d = 0 holds trivially
    c.verdict = Verdict::kSatisfied;
  } else {
    c.verdict = Verdict::kUndecided;
  }
  return c;
}

/// Near distance 0 the squared formulation resolves the distance only to ≈ √(rounding of f), i.e.
/// ≈ 1e-7 × the largest separation. When that leaves the interval wider than the tolerance, the
/// difference curve g itself is searched (its sub-curve hulls against the origin, by GJK), whose
/// rounding is linear in the coordinates; the two certified intervals are intersected.
template <int Dim>
void refine_by_vector_search(const NormPoly& p, double radius, const DistanceOptions& options,
                             Distance& d) {
  const detail::CurveView g{p.g, p.n, p.lo, p.hi};
  const double origin[Dim] = {};
  const PairOutcome o = run_pair<Dim>(g, nullptr, origin, 1, kInf, options);
  if (!o.distance.bounded()) return;
  const double lower = std::max(0.0, o.distance.lower - p.delta - radius);
  const double upper = std::max(0.0, o.distance.upper + p.delta - radius);
  d.iterations += o.distance.iterations;
  if (upper < d.upper) {
    d.upper = upper;
    d.time_a = d.time_b = o.distance.time_a;
  }
  d.lower = std::max(d.lower, lower);
  // The intersection is at most as wide as either interval: it keeps the squared search's
  // convention, and the vector search's smaller allowance when that search converged.
  if (o.distance.status == BoundStatus::kConverged) {
    d.rounding = std::min(d.rounding, o.distance.rounding + p.delta);
    d.status = BoundStatus::kConverged;
    d.message.clear();
  }
}

Distance norm_distance(const NormPoly& p, double radius, const DistanceOptions& options) {
  Distance d = to_distance(p, norm_minimum(p, options), radius);
  if (d.bounded() && p.hi > p.lo && d.upper - d.lower > options.tolerance) {
    if (p.dim == 2) refine_by_vector_search<2>(p, radius, options, d);
    if (p.dim == 3) refine_by_vector_search<3>(p, radius, options, d);
  }
  return d;
}

std::optional<std::string> check_options(const char* who, const DistanceOptions& options) {
  if (auto why = options.validate()) return std::string(who) + ": " + *why;
  return std::nullopt;
}

}  // namespace

std::optional<std::string> DistanceOptions::validate() const {
  if (!(tolerance > 0.0) || !std::isfinite(tolerance))
    return "DistanceOptions.tolerance = " + num(tolerance) + " m must be finite and > 0";
  if (max_iterations < 1)
    return "DistanceOptions.max_iterations = " + std::to_string(max_iterations) + " must be >= 1";
  return std::nullopt;
}

namespace detail {

Distance temporal_distance(int dim, CurveView a, CurveView b, const DistanceOptions& options) {
  constexpr const char* who = "temporal_distance";
  if (auto why = check_options(who, options)) return invalid(*why);
  if (auto why = check_view(who, "a", dim, a)) return invalid(*why);
  if (auto why = check_view(who, "b", dim, b)) return invalid(*why);
  double lo, hi;
  if (auto why = common_interval(who, a, b, lo, hi)) return invalid(*why);
  const NormPoly p = build_norm_poly(dim, a, b, lo, hi);
  return norm_distance(p, 0.0, options);
}

SeparationCheck temporal_separation(int dim, CurveView a, CurveView b, double d,
                                    const DistanceOptions& options) {
  constexpr const char* who = "check_temporal_separation";
  if (auto why = check_options(who, options)) return invalid_check(*why);
  if (auto why = check_view(who, "a", dim, a)) return invalid_check(*why);
  if (auto why = check_view(who, "b", dim, b)) return invalid_check(*why);
  if (auto why = check_threshold(who, "separation d", d)) return invalid_check(*why);
  double lo, hi;
  if (auto why = common_interval(who, a, b, lo, hi)) return invalid_check(*why);
  const NormPoly p = build_norm_poly(dim, a, b, lo, hi);
  return norm_check(p, 0.0, d, options);
}

Distance point_distance(int dim, CurveView c, const double* point, double radius,
                        const DistanceOptions& options) {
  const char* who = radius > 0.0 ? "distance_to_disc" : "distance_to_point";
  if (auto why = check_options(who, options)) return invalid(*why);
  if (auto why = check_view(who, "c", dim, c)) return invalid(*why);
  if (auto why = check_points(who, "the point", point, 1, dim)) return invalid(*why);
  if (auto why = check_threshold(who, "radius", radius)) return invalid(*why);
  const CurveView b{point, 0, c.t0, c.tf};
  const NormPoly p = build_norm_poly(dim, c, b, c.t0, c.tf);
  return norm_distance(p, radius, options);
}

SeparationCheck point_clearance(int dim, CurveView c, const double* point, double radius, double d,
                                const DistanceOptions& options) {
  constexpr const char* who = "check_clearance";
  if (auto why = check_options(who, options)) return invalid_check(*why);
  if (auto why = check_view(who, "c", dim, c)) return invalid_check(*why);
  if (auto why = check_points(who, "the point", point, 1, dim)) return invalid_check(*why);
  if (auto why = check_threshold(who, "radius", radius)) return invalid_check(*why);
  if (auto why = check_threshold(who, "clearance d", d)) return invalid_check(*why);
  const CurveView b{point, 0, c.t0, c.tf};
  const NormPoly p = build_norm_poly(dim, c, b, c.t0, c.tf);
  return norm_check(p, radius, d, options);
}

Distance spatial_distance(int dim, CurveView a, CurveView b, const DistanceOptions& options) {
  constexpr const char* who = "spatial_distance";
  if (auto why = check_options(who, options)) return invalid(*why);
  if (dim != 2 && dim != 3)
    return invalid(std::string(who) + ": dimension " + std::to_string(dim) + " is not 2 or 3");
  if (auto why = check_view(who, "a", dim, a)) return invalid(*why);
  if (auto why = check_view(who, "b", dim, b)) return invalid(*why);
  return dim == 2 ? run_pair<2>(a, &b, nullptr, 0, kInf, options).distance
                  : run_pair<3>(a, &b, nullptr, 0, kInf, options).distance;
}

SeparationCheck spatial_separation(int dim, CurveView a, CurveView b, double d,
                                   const DistanceOptions& options) {
  constexpr const char* who = "check_spatial_separation";
  if (auto why = check_options(who, options)) return invalid_check(*why);
  if (dim != 2 && dim != 3)
    return invalid_check(std::string(who) + ": dimension " + std::to_string(dim) +
                         " is not 2 or 3");
  if (auto why = check_view(who, "a", dim, a)) return invalid_check(*why);
  if (auto why = check_view(who, "b", dim, b)) return invalid_check(*why);
  if (auto why = check_threshold(who, "separation d", d)) return invalid_check(*why);
  return dim == 2 ? pair_check<2>(a, &b, nullptr, 0, d, options)
                  : pair_check<3>(a, &b, nullptr, 0, d, options);
}

Distance hull_distance(int dim, CurveView c, const double* vertices, int count,
                       const DistanceOptions& options) {
  constexpr const char* who = "distance_to_polygon";
  if (auto why = check_options(who, options)) return invalid(*why);
  if (dim != 2 && dim != 3)
    return invalid(std::string(who) + ": dimension " + std::to_string(dim) + " is not 2 or 3");
  if (auto why = check_view(who, "c", dim, c)) return invalid(*why);
  if (auto why = check_points(who, "the polygon", vertices, count, dim)) return invalid(*why);
  return dim == 2 ? run_pair<2>(c, nullptr, vertices, count, kInf, options).distance
                  : run_pair<3>(c, nullptr, vertices, count, kInf, options).distance;
}

SeparationCheck hull_clearance(int dim, CurveView c, const double* vertices, int count, double d,
                               const DistanceOptions& options) {
  constexpr const char* who = "check_clearance";
  if (auto why = check_options(who, options)) return invalid_check(*why);
  if (dim != 2 && dim != 3)
    return invalid_check(std::string(who) + ": dimension " + std::to_string(dim) +
                         " is not 2 or 3");
  if (auto why = check_view(who, "c", dim, c)) return invalid_check(*why);
  if (auto why = check_points(who, "the polygon", vertices, count, dim)) return invalid_check(*why);
  if (auto why = check_threshold(who, "clearance d", d)) return invalid_check(*why);
  return dim == 2 ? pair_check<2>(c, nullptr, vertices, count, d, options)
                  : pair_check<3>(c, nullptr, vertices, count, d, options);
}

}  // namespace detail

}  // namespace vigil::bernstein
