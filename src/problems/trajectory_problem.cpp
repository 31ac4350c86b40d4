#include "vigil/problems/trajectory_problem.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "vigil/bernstein/binomial.hpp"
#include "vigil/problems/dubins.hpp"

namespace vigil::problems {

namespace bz = vigil::bernstein;

namespace {

/// Shortest round-trip text of v, for messages.
constexpr auto num = &vigil::bernstein::detail::format_number;

Eigen::Vector2d perp(const Eigen::Vector2d& u) {
  return {-u.y(), u.x()};
}
double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

std::optional<std::string> check_common(const UavState& start, double tf, const Curve2d& target,
                                        const Limits& limits, double no_fly_radius,
                                        double monitoring_speed, const char* who) {
  if (auto why = limits.validate()) return std::string(who) + ".limits: " + *why;
  const std::string w(who);
  if (!start.position.allFinite() || !start.velocity.allFinite() ||
      !start.acceleration.allFinite() || !std::isfinite(start.time))
    return w + ".start: state must be finite";
  if (!(start.velocity.norm() > 0.0))
    return w + ".start.velocity: speed " + num(start.velocity.norm()) +
           " m/s must be > 0 (heading undefined)";
  if (!std::isfinite(tf) || !(tf > start.time))
    return w + ".tf = " + num(tf) + " s must be finite and > start.time = " + num(start.time) +
           " s";
  if (!(target.t0() <= start.time && target.tf() >= tf))
    return w + ".target: prediction covers [" + num(target.t0()) + ", " + num(target.tf()) +
           "] s, which must contain [" + num(start.time) + ", " + num(tf) + "] s";
  if (!(no_fly_radius >= 0.0) || !std::isfinite(no_fly_radius))
    return w + ".no_fly_radius = " + num(no_fly_radius) + " m must be finite and >= 0";
  if (!(monitoring_speed >= limits.speed_min && monitoring_speed <= limits.speed_max))
    return w + ".monitoring_speed = " + num(monitoring_speed) +
           " m/s must lie in [speed_min, speed_max] = [" + num(limits.speed_min) + ", " +
           num(limits.speed_max) + "] m/s";
  return std::nullopt;
}

}  // namespace

const char* to_string(ConstraintKind k) {
  switch (k) {
    case ConstraintKind::kSpeedMin:
      return "speed_min";
    case ConstraintKind::kSpeedMax:
      return "speed_max";
    case ConstraintKind::kTurnRate:
      return "turn_rate";
    case ConstraintKind::kNoFly:
      return "no_fly";
    case ConstraintKind::kSeparation:
      return "separation";
    case ConstraintKind::kCamera:
      return "camera";
    case ConstraintKind::kEndClearance:
      return "end_clearance";
  }
  return "unknown";
}

std::string to_string(const std::vector<ConstraintKind>& kinds) {
  std::string s;
  for (const auto k : kinds) s += (s.empty() ? "" : ", ") + std::string(to_string(k));
  return s;
}

std::optional<std::string> FormulationOptions::validate() const {
  if (degree < 3 || degree > 40)
    return "FormulationOptions.degree = " + std::to_string(degree) + " must lie in [3, 40]";
  if (pieces < 1 || pieces > 64)
    return "FormulationOptions.pieces = " + std::to_string(pieces) + " must lie in [1, 64]";
  if (end_grading < 0 || end_grading > 8)
    return "FormulationOptions.end_grading = " + std::to_string(end_grading) +
           " must lie in [0, 8]";
  if (clearance_pieces < 1 || clearance_pieces > 64)
    return "FormulationOptions.clearance_pieces = " + std::to_string(clearance_pieces) +
           " must lie in [1, 64]";
  if (!(backoff >= 0.0 && backoff < 0.1))
    return "FormulationOptions.backoff = " + num(backoff) + " must lie in [0, 0.1)";
  if (!(end_speed_horizon >= 0.0) || !std::isfinite(end_speed_horizon))
    return "FormulationOptions.end_speed_horizon = " + num(end_speed_horizon) +
           " s must be finite and >= 0";
  if (!(screening_margin >= 0.0))
    return "FormulationOptions.screening_margin = " + num(screening_margin) +
           " m must be >= 0 (infinity: no screening)";
  return std::nullopt;
}

std::optional<std::string> FlightSpec::validate() const {
  if (auto why =
          check_common(start, tf, target, limits, no_fly_radius, monitoring_speed, "FlightSpec"))
    return why;
  if (!std::isfinite(entry_angle))
    return "FlightSpec.entry_angle = " + num(entry_angle) + " rad must be finite";
  if (!(outer_radius > no_fly_radius) || !std::isfinite(outer_radius))
    return "FlightSpec.outer_radius = " + num(outer_radius) +
           " m must be finite and > no_fly_radius = " + num(no_fly_radius) + " m";
  return std::nullopt;
}

std::optional<std::string> MonitoringSpec::validate() const {
  if (auto why = check_common(start, tf, target, limits, no_fly_radius, monitoring_speed,
                              "MonitoringSpec"))
    return why;
  if (!(camera_half_angle > 0.0 && camera_half_angle < 1.5707963267948966))
    return "MonitoringSpec.camera_half_angle = " + num(camera_half_angle) +
           " rad must lie in (0, pi/2)";
  if (!(outer_radius > 0.0) || !std::isfinite(outer_radius))
    return "MonitoringSpec.outer_radius = " + num(outer_radius) + " m must be finite and > 0";
  if (!(end_clearance >= 0.0) || !std::isfinite(end_clearance))
    return "MonitoringSpec.end_clearance = " + num(end_clearance) + " m must be finite and >= 0";
  for (double w : {weight_line_of_sight, weight_speed, weight_acceleration})
    if (!(w >= 0.0) || !std::isfinite(w))
      return "MonitoringSpec: cost weights must be finite and >= 0, got " + num(w);
  if ((keep_in_view ? weight_line_of_sight : 0.0) + weight_speed + weight_acceleration <= 0.0)
    return "MonitoringSpec: at least one cost weight must be > 0";
  return std::nullopt;
}

// ---- building ----------------------------------------------------------------------------------

/// [a, b] cut into `count` equal sub-intervals (the last one ends exactly at b).
std::vector<std::pair<double, double>> equal_pieces(double a, double b, int count) {
  std::vector<std::pair<double, double>> out;
  for (int i = 0; i < count; ++i)
    out.emplace_back(a + (b - a) * i / count, i + 1 == count ? b : a + (b - a) * (i + 1) / count);
  return out;
}

/// `equal_pieces`, with the first and the last split `grading` times towards their outer ends.
std::vector<std::pair<double, double>> graded_pieces(double a, double b, int count, int grading) {
  const std::vector<std::pair<double, double>> equal = equal_pieces(a, b, count);
  if (grading <= 0) return equal;
  std::vector<std::pair<double, double>> out;
  auto split_left = [&](double lo, double hi) {  // [lo, hi] graded towards lo
    std::vector<double> cuts{lo};
    for (int k = grading; k >= 1; --k) cuts.push_back(lo + (hi - lo) / std::ldexp(1.0, k));
    cuts.push_back(hi);
    for (size_t k = 0; k + 1 < cuts.size(); ++k) out.emplace_back(cuts[k], cuts[k + 1]);
  };
  auto split_right = [&](double lo, double hi) {  // [lo, hi] graded towards hi
    std::vector<double> cuts{lo};
    for (int k = 1; k <= grading; ++k) cuts.push_back(hi - (hi - lo) / std::ldexp(1.0, k));
    cuts.push_back(hi);
    for (size_t k = 0; k + 1 < cuts.size(); ++k) out.emplace_back(cuts[k], cuts[k + 1]);
  };
  if (equal.size() == 1) {  // one piece: graded at both ends, meeting in the middle
    const double mid = 0.5 * (a + b);
    split_left(a, mid);
    split_right(mid, b);
    return out;
  }
  split_left(equal.front().first, equal.front().second);
  for (size_t i = 1; i + 1 < equal.size(); ++i) out.push_back(equal[i]);
  split_right(equal.back().first, equal.back().second);
  return out;
}

class ProblemBuilder {
 public:
  ProblemBuilder(const FormulationOptions& options, const UavState& start, double tf,
                 const Limits& limits)
      : opt_(options), start_(start), limits_(limits), p_(own_) {
    if (auto why = options.validate()) throw std::invalid_argument(*why);
    p_.degree_ = options.degree;
    p_.screening_margin_ = options.screening_margin;
    p_.formulation_ = options;
    p_.limits_ = limits;
    p_.t0_ = start.time;
    p_.tf_ = tf;
  }
  /// Adds to a finished problem (a deferred group's family).
  explicit ProblemBuilder(TrajectoryProblem& finished)
      : opt_(finished.formulation_), limits_(finished.limits_), p_(finished) {}

  /// Builds the family of a clearance on one of its sub-intervals, [lo, hi], now (see
  /// add_clearance), into the group of (kind, other, piece).
  void build_clearance(ConstraintKind kind, const Curve2d& q, double radius, int other, double lo,
                       double hi, int piece) {
    const double r2 = radius * radius;
    auto build = [&](double a, double b) {
      const AffinePolynomial x = p_.px_.restrict(a, b), y = p_.py_.restrict(a, b);
      const Curve2d qr = q.restrict(a, b);
      const AffinePolynomial dx =
          x - AffinePolynomial::constant(qr.control_points().row(0), p_.nx_, a, b);
      const AffinePolynomial dy =
          y - AffinePolynomial::constant(qr.control_points().row(1), p_.nx_, a, b);
      QuadraticFamily d = QuadraticFamily::sum_of_products({{dx, dx}, {dy, dy}});
      d.add_constant(-r2);
      d *= clearance_scale(radius);
      d.add_constant(-opt_.backoff);  // the back-off in the scaled units (≈ the solver's)
      return Families{{kind, d}};
    };
    add_refined(build, lo, hi, other, radius, piece);
  }

  /// Lays out the control points: fixed start (c0, c1, c2); for a flight also the fixed end
  /// (c_{n−2}, c_{n−1}, c_n); every other control point free.
  void layout(const std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>>& end_state,
              double end_turn_rate) {
    const int n = p_.degree_;
    const double T = p_.tf_ - p_.t0_;
    flight_ = end_state.has_value();
    const int last_free = flight_ ? n - 3 : n;
    nfree_points_ = last_free - 2;
    if (nfree_points_ < 1)
      throw std::invalid_argument(
          "FormulationOptions.degree = " + std::to_string(n) +
          " leaves no free control point (need >= " + std::to_string(flight_ ? 6 : 3) + ")");
    const int nx = 2 * nfree_points_;
    p_.nx_ = nx;
    Matrix ax = Matrix::Zero(nx + 1, n + 1), ay = Matrix::Zero(nx + 1, n + 1);
    auto fix = [&](int k, const Eigen::Vector2d& c) {
      ax(nx, k) = c.x();
      ay(nx, k) = c.y();
    };
    const Eigen::Vector2d c0 = start_.position;
    const Eigen::Vector2d c1 = c0 + start_.velocity * T / n;
    const Eigen::Vector2d c2 = start_.acceleration * T * T / (n * (n - 1.0)) + 2.0 * c1 - c0;
    fix(0, c0);
    fix(1, c1);
    fix(2, c2);
    // Variable order [x coordinates, y coordinates]: a factor built from one coordinate then
    // depends on one contiguous range of x, which the evaluation of QuadraticFamily exploits
    // (about half the work).
    const int y_first = nfree_points_;
    for (int j = 0; j < nfree_points_; ++j) {
      ax(j, 3 + j) = 1.0;
      ay(y_first + j, 3 + j) = 1.0;
    }
    if (flight_) {
      const Eigen::Vector2d e = end_state->first, v = end_state->second;
      const double vm = v.norm();
      const Eigen::Vector2d u = v / vm;
      const Eigen::Vector2d cn1 = e - v * T / n;
      fix(n, e);
      fix(n - 1, cn1);
      // c_{n−2} = c_{n−1} − (vm T/n) u + κ u⊥: p̈(tf) = n(n−1)/T² · κ u⊥, so the hand-off is
      // flown without tangential acceleration (the monitoring piece starts with it: a piece
      // that still brakes or speeds up hard leaves the next one no feasible start, see
      // FormulationOptions::end_speed_horizon) and ṗ(tf) × p̈(tf) = vm · n(n−1)/T² · κ sets ω(tf).
      // A free tangential term (one more variable) certified 98.8 % instead of 98.5 % of the
      // benchmark's random flights, but let certified flights end braking at 30 m/s².
      const double kappa = end_turn_rate * vm * T * T / (n * (n - 1.0));
      fix(n - 2, cn1 - vm * T / n * u + kappa * perp(u));
    }
    p_.px_ = AffinePolynomial(std::move(ax), p_.t0_, p_.tf_);
    p_.py_ = AffinePolynomial(std::move(ay), p_.t0_, p_.tf_);
    p_.quadratic_cost_ = Matrix::Zero(nx + 1, nx + 1);
  }

  using Families = std::vector<std::pair<ConstraintKind, QuadraticFamily>>;

  /// Scale of a clearance ‖d‖² − r² ≥ 0: 1/(r·max(r, L)) with L = 100 m, so that near its bound
  /// the constraint changes by ≈ 2/L per metre whatever the radius. The former 1/r² made a 1 m
  /// separation far steeper than the dynamics constraints; with L = 100 m the flights of the
  /// random set needed p90/p99 36/99 iterations instead of 45/126 and certified 98.9 % instead
  /// of 98.5 % (1000 cases; L = 10, 30, 300, 1000 measured too).
  static double clearance_scale(double r) {
    constexpr double kLength = 100.0;  // m
    return 1.0 / (r * std::max(r, kLength));
  }

  /// Adds the families build(a, b) of one piece. A coefficient fixed by the boundary conditions
  /// (independent of x) that is negative makes the problem infeasible; near the fixed ends it is
  /// often only the convex hull's conservatism, so the piece is halved (up to kMaxRefine times)
  /// until the fixed coefficients are non-negative. What remains negative is reported by add() as
  /// a start violation (e.g. a start state that really violates a constraint).
  template <class Build>
  void add_refined(const Build& build, double a, double b, int other, double radius, int piece = -1,
                   int depth = 0) {
    constexpr int kMaxRefine = 5;
    Families fams = build(a, b);
    if (depth < kMaxRefine) {
      bool negative = false;
      for (const auto& kf : fams) negative = negative || fixed_negative(kf.second);
      if (negative) {
        const double mid = 0.5 * (a + b);
        add_refined(build, a, mid, other, radius, piece, depth + 1);
        add_refined(build, mid, b, other, radius, piece, depth + 1);
        return;
      }
    }
    for (const auto& [kind, f] : fams) add(kind, f, other, radius, piece);
  }

  bool fixed_negative(const QuadraticFamily& f) const {
    Vector v0;
    for (int k = 0; k < f.size(); ++k) {
      if (!f.is_constant(k)) continue;
      if (v0.size() == 0) {
        v0.resize(f.size());
        f.values(Vector::Zero(p_.nx_), v0);
      }
      if (v0[k] < 0.0) return true;
    }
    return false;
  }

  /// The speed bounds on the squared-speed coefficients `s`: s − v_min²(1 + b) ≥ 0 and
  /// v_max²(1 − b) − s ≥ 0, both scaled by 1/v_max² (b: the back-off).
  Families speed_bounds(const QuadraticFamily& s) const {
    const double vmin2 = limits_.speed_min * limits_.speed_min;
    const double vmax2 = limits_.speed_max * limits_.speed_max;
    const double b = opt_.backoff;
    QuadraticFamily lo = s;
    lo.add_constant(-vmin2 * (1.0 + b));
    lo *= 1.0 / vmax2;
    QuadraticFamily hi = s;
    hi *= -1.0;
    hi.add_constant(vmax2 * (1.0 - b));
    hi *= 1.0 / vmax2;
    return {{ConstraintKind::kSpeedMin, std::move(lo)}, {ConstraintKind::kSpeedMax, std::move(hi)}};
  }

  /// Speed and turn-rate coefficients on each piece.
  void add_dynamics() {
    const double vmax2 = limits_.speed_max * limits_.speed_max;
    const double wmax = limits_.turn_rate_max;
    const double b = opt_.backoff;
    auto build = [&](double a, double bnd) {
      const AffinePolynomial x = p_.px_.restrict(a, bnd), y = p_.py_.restrict(a, bnd);
      const AffinePolynomial vx = x.derivative(), vy = y.derivative();
      const int m = vx.degree();
      const AffinePolynomial ax = vx.derivative().elevate_to(m), ay = vy.derivative().elevate_to(m);
      const QuadraticFamily s = QuadraticFamily::sum_of_products({{vx, vx}, {vy, vy}});
      Families out = speed_bounds(s);
      QuadraticFamily cr = QuadraticFamily::product(vx, ay);
      QuadraticFamily cr2 = QuadraticFamily::product(vy, ax);
      cr2 *= -1.0;
      cr += cr2;  // ṗ × p̈
      const double scale = 1.0 / (wmax * vmax2);
      for (double sign : {1.0, -1.0}) {
        QuadraticFamily t = s;
        t *= wmax * (1.0 - b);
        QuadraticFamily c = cr;
        c *= -sign;
        t += c;
        t *= scale;
        out.emplace_back(ConstraintKind::kTurnRate, t);
      }
      return out;
    };
    for (const auto& [a, bnd] : graded_pieces(p_.t0_, p_.tf_, opt_.pieces, opt_.end_grading))
      add_refined(build, a, bnd, -1, 0.0);
  }

  /// End viability (FormulationOptions::end_speed_horizon): with v = ṗ(tf), a = p̈(tf) (the last
  /// control points of ṗ and p̈) and H the horizon, ‖v + a τ‖², τ ∈ [0, H], has the Bernstein
  /// coefficients ‖v‖², v·(v + aH), ‖v + aH‖²; the first is the piece's own end speed, the other
  /// two are kept within [v_min², v_max²].
  void add_end_speed_horizon() {
    const double h = opt_.end_speed_horizon;
    if (!(h > 0.0)) return;
    auto last = [&](const AffinePolynomial& f) {
      return AffinePolynomial(f.alpha().rightCols(1), p_.t0_, p_.tf_);
    };
    const AffinePolynomial dx = p_.px_.derivative(), dy = p_.py_.derivative();
    const AffinePolynomial vx = last(dx), vy = last(dy);
    const AffinePolynomial wx = vx + last(dx.derivative()) * h;
    const AffinePolynomial wy = vy + last(dy.derivative()) * h;
    for (const QuadraticFamily& s : {QuadraticFamily::sum_of_products({{vx, wx}, {vy, wy}}),
                                     QuadraticFamily::sum_of_products({{wx, wx}, {wy, wy}})})
      for (const auto& [kind, f] : speed_bounds(s)) add(kind, f);
  }

  /// ‖p − q‖² ≥ r² on the overlap of [t0, tf] with q's interval. Built when the problem is
  /// finished: a clearance that screening leaves out is only built if a solution violates it.
  void add_clearance(ConstraintKind kind, const Curve2d& q, double radius, int other) {
    const double lo = std::max(p_.t0_, q.t0()), hi = std::min(p_.tf_, q.tf());
    if (!(lo < hi) || radius <= 0.0) return;
    pending_.push_back({kind, q, radius, other, lo, hi});
  }

  /// ‖p(tf) − q‖² ≥ r²: the last coefficient of the clearance polynomial is its value at tf
  /// (Property A.1), so this one coefficient is the exact end condition, not a hull bound.
  void add_end_clearance(const Eigen::Vector2d& q, double radius) {
    if (!(radius > 0.0)) return;
    const AffinePolynomial dx =
        p_.px_ -
        AffinePolynomial::constant(Eigen::RowVectorXd::Constant(1, q.x()), p_.nx_, p_.t0_, p_.tf_);
    const AffinePolynomial dy =
        p_.py_ -
        AffinePolynomial::constant(Eigen::RowVectorXd::Constant(1, q.y()), p_.nx_, p_.t0_, p_.tf_);
    QuadraticFamily d = QuadraticFamily::sum_of_products({{dx, dx}, {dy, dy}});
    d.add_constant(-radius * radius);
    d *= clearance_scale(radius);
    d.add_constant(-opt_.backoff);
    add(ConstraintKind::kEndClearance, d.select({d.size() - 1}));
  }

  /// tan β (d·ṗ) ∓ d × ṗ ≥ 0, d = E − p.
  void add_camera(const Curve2d& target, double half_angle, double scale) {
    const double tb = std::tan(half_angle) * (1.0 - opt_.backoff);
    auto build = [&](double a, double b) {
      Families out;
      const auto [dx, dy, vx, vy] = relative(target, a, b);
      const QuadraticFamily dot = QuadraticFamily::sum_of_products({{dx, vx}, {dy, vy}});
      QuadraticFamily cr = QuadraticFamily::product(dx, vy);
      QuadraticFamily cr2 = QuadraticFamily::product(dy, vx);
      cr2 *= -1.0;
      cr += cr2;
      for (double sign : {1.0, -1.0}) {
        QuadraticFamily t = dot;
        t *= tb;
        QuadraticFamily c = cr;
        c *= -sign;
        t += c;
        t *= 1.0 / scale;
        out.emplace_back(ConstraintKind::kCamera, t);
      }
      return out;
    };
    for (const auto& [a, b] : pieces(p_.t0_, p_.tf_)) add_refined(build, a, b, -1, 0.0);
  }

  /// Acceleration energy weight · ∫‖p̈‖² dt as a quadratic form.
  void add_acceleration_energy(double weight) {
    if (weight <= 0.0) return;
    const AffinePolynomial ax = p_.px_.derivative().derivative(),
                           ay = p_.py_.derivative().derivative();
    const Matrix g = gram_matrix(ax.degree(), p_.tf_ - p_.t0_);
    p_.quadratic_cost_ += weight * (ax.alpha() * g * ax.alpha().transpose() +
                                    ay.alpha() * g * ay.alpha().transpose());
  }

  /// weight · ∫ (d × ṗ)² dt and weight · ∫ (‖ṗ‖² − v²)² dt as squared residual polynomials.
  void add_line_of_sight(const Curve2d& target, double weight) {
    if (weight <= 0.0) return;
    const auto [dx, dy, vx, vy] = relative(target, p_.t0_, p_.tf_);
    QuadraticFamily cr = QuadraticFamily::product(dx, vy);
    QuadraticFamily cr2 = QuadraticFamily::product(dy, vx);
    cr2 *= -1.0;
    cr += cr2;
    const int deg = cr.size() - 1;
    p_.squared_.push_back({cr, weight * gram_matrix(deg, p_.tf_ - p_.t0_)});
  }

  void add_speed_regulariser(double speed, double weight) {
    if (weight <= 0.0) return;
    const AffinePolynomial vx = p_.px_.derivative(), vy = p_.py_.derivative();
    QuadraticFamily s = QuadraticFamily::sum_of_products({{vx, vx}, {vy, vy}});
    s.add_constant(-speed * speed);
    const int deg = s.size() - 1;
    p_.squared_.push_back({s, weight * gram_matrix(deg, p_.tf_ - p_.t0_)});
  }

  /// A further start point for retries, fitted like the initial guess (at the same times).
  void add_alternative(const Eigen::Matrix2Xd& points) { alternative_points_.push_back(points); }

  /// Fits the initial guess and the alternatives (one factorisation for all).
  TrajectoryProblem finish_fitting(const Eigen::VectorXd& times, const Eigen::Matrix2Xd& points,
                                   double smoothing = 0.0) {
    alternative_points_.insert(alternative_points_.begin(), points);
    std::vector<Vector> fits = p_.decision_fitting(times, alternative_points_, smoothing);
    p_.initial_ = std::move(fits.front());
    p_.alternatives_.assign(std::make_move_iterator(fits.begin() + 1),
                            std::make_move_iterator(fits.end()));
    return finish_clearances();
  }

  TrajectoryProblem finish(const Curve2d& guess) {
    p_.initial_ = p_.decision_from(guess);
    return finish_clearances();
  }

  /// The pending clearances, piece by piece (the `clearance_pieces` sub-intervals): a piece on
  /// which the start guess keeps `screening_margin` clear (the test of screen(), on the guess
  /// curve's own coefficients) is deferred as a group of its own, the others are built into one
  /// group per clearance. A UAV that crosses the path is near it on a sub-interval or two, and
  /// only those are in the solve. Then finalises and screens the rest.
  TrajectoryProblem finish_clearances() {
    const Curve2d guess = p_.trajectory(p_.initial_);
    const bool screening = std::isfinite(opt_.screening_margin);
    for (const Pending& c : pending_) {
      const double threshold = clearance_threshold(c.radius);
      const auto parts = equal_pieces(c.lo, c.hi, opt_.clearance_pieces);
      for (size_t k = 0; k < parts.size(); ++k) {
        const auto [a, b] = parts[k];
        if (!screening ||
            !(p_.clearance_min_coefficient(guess, c.q, c.radius, a, b) >= threshold)) {
          build_clearance(c.kind, c.q, c.radius, c.other, a, b, -1);
          continue;
        }
        TrajectoryProblem::Group g;
        g.screenable = true;
        g.kind = c.kind;
        g.other = c.other;
        g.piece = static_cast<int>(k);
        g.threshold = threshold;
        g.enabled = false;
        g.built = false;
        g.family = QuadraticFamily(p_.nx_);
        g.other_curve = c.q;
        g.radius = c.radius;
        g.lo = a;
        g.hi = b;
        p_.groups_.push_back(std::move(g));
      }
    }
    p_.finalise();
    return std::move(own_);
  }

  /// Screening threshold of a clearance: every scaled coefficient of ‖d‖² − r² ≥ that of
  /// (r + margin)² − r², i.e. the guess stays `margin` beyond the radius.
  double clearance_threshold(double r) const {
    const double rm = r + opt_.screening_margin;
    return (rm * rm - r * r) * clearance_scale(r);
  }

  double duration() const { return p_.tf_ - p_.t0_; }

 private:
  /// FormulationOptions::pieces equal sub-intervals of [a, b].
  std::vector<std::pair<double, double>> pieces(double a, double b) const {
    return equal_pieces(a, b, opt_.pieces);
  }

  /// d = E − p and ṗ on [a, b], all four at the degree of d·ṗ's factors' common form.
  std::tuple<AffinePolynomial, AffinePolynomial, AffinePolynomial, AffinePolynomial> relative(
      const Curve2d& target, double a, double b) const {
    const AffinePolynomial x = p_.px_.restrict(a, b), y = p_.py_.restrict(a, b);
    const Curve2d e = target.restrict(a, b);
    const AffinePolynomial dx =
        AffinePolynomial::constant(e.control_points().row(0), p_.nx_, a, b) - x;
    const AffinePolynomial dy =
        AffinePolynomial::constant(e.control_points().row(1), p_.nx_, a, b) - y;
    return {dx, dy, x.derivative(), y.derivative()};
  }

  void add(ConstraintKind kind, const QuadraticFamily& f, int other = -1, double radius = 0.0,
           int piece = -1) {
    // Keep only the coefficients that depend on x; report fixed ones that are already violated.
    std::vector<int> keep;
    Vector v0;  // values at x = 0: a constant coefficient's value
    for (int k = 0; k < f.size(); ++k) {
      if (f.is_constant(k)) {
        if (v0.size() == 0) {
          v0.resize(f.size());
          f.values(Vector::Zero(p_.nx_), v0);
        }
        if (v0[k] < 0.0) p_.start_violations_.push_back({kind, other, v0[k]});
      } else {
        keep.push_back(k);
      }
    }
    if (keep.empty()) return;
    // Usually every coefficient depends on x: then f itself is what select() would copy.
    std::optional<QuadraticFamily> selected;
    if (keep.size() != static_cast<size_t>(f.size())) selected = f.select(keep);
    const QuadraticFamily& kept = selected ? *selected : f;
    // Groups: each clearance (the no-fly zone, each other UAV) and each speed bound on its own,
    // all screenable; the turn-rate pair and the camera together, never screened (they are
    // usually active).
    const bool clearance = kind == ConstraintKind::kNoFly || kind == ConstraintKind::kSeparation;
    const bool speed = kind == ConstraintKind::kSpeedMin || kind == ConstraintKind::kSpeedMax;
    const bool screenable = clearance || speed;
    TrajectoryProblem::Group* g = nullptr;
    for (auto& h : p_.groups_)
      if (h.screenable == screenable &&
          (!screenable || (h.kind == kind && h.other == other && h.piece == piece)))
        g = &h;
    if (g == nullptr) {
      p_.groups_.push_back({});
      g = &p_.groups_.back();
      g->screenable = screenable;
      g->kind = kind;
      g->other = other;
      g->piece = piece;
      g->family = QuadraticFamily(p_.nx_);
      // Screening thresholds on the scaled coefficients (convex hull, Property A.1).
      const double vmin = limits_.speed_min, vmax = limits_.speed_max;
      if (clearance) {
        g->threshold = clearance_threshold(radius);
      } else if (kind == ConstraintKind::kSpeedMin) {
        // (‖ṗ‖² − v_min²)/v_max² ≥ ((1.5 v_min)² − v_min²)/v_max²: the guess flies ≥ 1.5 v_min.
        g->threshold = 1.25 * vmin * vmin / (vmax * vmax);
      } else if (kind == ConstraintKind::kSpeedMax) {
        // (v_max² − ‖ṗ‖²)/v_max² ≥ 1 − 0.8²: the guess flies ≤ 0.8 v_max.
        g->threshold = 0.36;
      }
    }
    if (!g->blocks.empty() && g->blocks.back().kind == kind && g->blocks.back().other == other) {
      g->blocks.back().count += kept.size();
    } else {
      g->blocks.push_back({kind, g->family.size(), kept.size(), other});
    }
    g->family.append(kept);
  }

  FormulationOptions opt_;
  UavState start_;
  Limits limits_;
  TrajectoryProblem own_;
  TrajectoryProblem& p_;  // own_, or a finished problem that gets a deferred group
  struct Pending {
    ConstraintKind kind;
    Curve2d q;
    double radius;
    int other;
    double lo, hi;
  };
  std::vector<Pending> pending_;
  std::vector<Eigen::Matrix2Xd> alternative_points_;
  bool flight_ = false;
  int nfree_points_ = 0;
};

TrajectoryProblem make_flight_problem(const FlightSpec& spec, const FormulationOptions& options) {
  if (auto why = spec.validate()) throw std::invalid_argument(*why);
  ProblemBuilder b(options, spec.start, spec.tf, spec.limits);
  const Eigen::Vector2d u(std::cos(spec.entry_angle), std::sin(spec.entry_angle));
  const Eigen::Vector2d e_target = spec.target(spec.tf);
  const Eigen::Vector2d end = e_target - spec.outer_radius * u;
  const Eigen::Vector2d end_velocity = spec.monitoring_speed * u;
  // Line-of-sight rate at the hand-off, λ̇ = (u × Ė)/R_O (ṗ ∥ u drops out): ending with ω = λ̇
  // lets the monitoring piece start already turning with the line of sight.
  const Eigen::Vector2d e_rate = spec.target.derivative_at(spec.tf);
  const double end_turn_rate =
      std::clamp(cross2(u, e_rate) / spec.outer_radius, -0.5 * spec.limits.turn_rate_max,
                 0.5 * spec.limits.turn_rate_max);
  b.layout(std::pair{end, end_velocity}, end_turn_rate);
  b.add_dynamics();
  b.add_clearance(ConstraintKind::kNoFly, spec.target, spec.no_fly_radius, -1);
  for (size_t i = 0; i < spec.others.size(); ++i)
    b.add_clearance(ConstraintKind::kSeparation, spec.others[i].trajectory,
                    spec.limits.separation_min, static_cast<int>(i));
  const double T = b.duration();
  const double a_ref = spec.limits.turn_rate_max * spec.monitoring_speed;
  b.add_acceleration_energy(1.0 / (T * a_ref * a_ref));
  // Start point: the shortest Dubins path between the end poses, with a turning radius that uses
  // half the turn-rate limit at the larger end speed, flown at constant speed; else a cubic.
  const double radius =
      std::max(spec.start.speed(), spec.monitoring_speed) / (0.5 * spec.limits.turn_rate_max);
  const auto path =
      shortest_dubins(spec.start.position, spec.start.heading(), end, spec.entry_angle, radius);
  if (path) {
    const int samples = 4 * (options.degree + 1);
    Eigen::VectorXd times(samples);
    Eigen::Matrix2Xd points(2, samples);
    // Time warp w(f) = f + a f (1 − f) (monotone for |a| < 1): a = 0 is constant speed.
    auto sample = [&](double a) {
      for (int i = 0; i < samples; ++i) {
        const double f = static_cast<double>(i) / (samples - 1);
        times[i] = spec.start.time + f * T;
        points.col(i) = path->at((f + a * f * (1.0 - f)) * path->length()).head<2>();
      }
    };
    // The fit is smoothed with the acceleration energy: a plain least-squares fit of the
    // Dubins path's curvature jumps (straight ↔ arc) wiggles and exceeds the turn-rate limit;
    // smoothing 0.3 cut the median iterations from 19 to 15 and p90 from 57 to 45 (600 random
    // flights).
    constexpr double kSmoothing = 0.3;
    for (double a : {-0.5, 0.5}) {
      sample(a);
      b.add_alternative(points);
    }
    sample(0.0);
    return b.finish_fitting(times, points, kSmoothing);
  }
  Curve2d::ControlPoints h(2, 4);
  h.col(0) = spec.start.position;
  h.col(1) = spec.start.position + spec.start.velocity * T / 3.0;
  h.col(2) = end - end_velocity * T / 3.0;
  h.col(3) = end;
  return b.finish(Curve2d(h, spec.start.time, spec.tf).elevate_to(options.degree));
}

std::optional<ConstraintKind> end_speed_violation(const UavState& end, const Limits& limits,
                                                  double horizon_s) {
  const double v2 = end.velocity.squaredNorm();
  const double ends[2] = {v2, v2 + horizon_s * end.velocity.dot(end.acceleration)};
  for (const double s : ends) {  // linear in τ: its ends bound it
    if (!(s >= limits.speed_min * limits.speed_min)) return ConstraintKind::kSpeedMin;
    if (!(s <= limits.speed_max * limits.speed_max)) return ConstraintKind::kSpeedMax;
  }
  return std::nullopt;
}

TrajectoryProblem make_monitoring_problem(const MonitoringSpec& spec,
                                          const FormulationOptions& options) {
  if (auto why = spec.validate()) throw std::invalid_argument(*why);
  ProblemBuilder b(options, spec.start, spec.tf, spec.limits);
  b.layout(std::nullopt, 0.0);
  b.add_dynamics();
  b.add_end_speed_horizon();
  b.add_clearance(ConstraintKind::kNoFly, spec.target, spec.no_fly_radius, -1);
  for (size_t i = 0; i < spec.others.size(); ++i)
    b.add_clearance(ConstraintKind::kSeparation, spec.others[i].trajectory,
                    spec.limits.separation_min, static_cast<int>(i));
  b.add_end_clearance(spec.target(spec.tf), spec.end_clearance);
  const double T = b.duration();
  const double rv = spec.outer_radius * spec.monitoring_speed;
  if (spec.keep_in_view) {
    b.add_camera(spec.target, spec.camera_half_angle, rv);
    b.add_line_of_sight(spec.target, spec.weight_line_of_sight / (T * rv * rv));
  }
  const double v2 = spec.monitoring_speed * spec.monitoring_speed;
  b.add_speed_regulariser(spec.monitoring_speed, spec.weight_speed / (T * v2 * v2));
  const double a_ref = spec.limits.turn_rate_max * spec.monitoring_speed;
  b.add_acceleration_energy(spec.weight_acceleration / (T * a_ref * a_ref));
  // Start point: a unicycle simulated from the start state and fitted by least squares: it
  // steers towards the predicted target (pure pursuit, at most half the turn-rate limit) while its
  // speed relaxes to v_m; a safe piece lets its turn rate decay instead.
  const int samples = 4 * (options.degree + 1);
  const int steps = 400;
  const double dt = T / steps;
  Eigen::VectorXd times(samples);
  Eigen::Matrix2Xd points(2, samples);
  // Per-step factors of the turn-rate decay and the speed relaxation (time constants 1 s, 2 s).
  const double omega_decay = std::exp(-dt), speed_gain = 1.0 - std::exp(-dt / 2.0);
  // The predicted target at every step, shared by the three simulations below.
  Eigen::Matrix2Xd aim;
  if (spec.keep_in_view) {
    aim.resize(2, steps + 1);
    for (int k = 0; k <= steps; ++k)
      aim.col(k) = spec.target(std::min(spec.start.time + k * dt, spec.tf));
  }
  auto simulate = [&](double speed_goal) {
    Eigen::Vector2d pos = spec.start.position;
    double psi = spec.start.heading(), speed = spec.start.speed(), omega = spec.start.turn_rate();
    const double omega_cap = 0.5 * spec.limits.turn_rate_max;
    int next = 0;
    for (int k = 0; k <= steps && next < samples; ++k) {
      const double t = spec.start.time + k * dt;
      while (next < samples && spec.start.time + T * next / (samples - 1) <= t + 1e-12) {
        times[next] = spec.start.time + T * next / (samples - 1);
        points.col(next) = pos;
        ++next;
      }
      if (spec.keep_in_view) {
        const Eigen::Vector2d d = aim.col(k) - pos;
        omega = std::clamp(
            2.0 * std::remainder(std::atan2(d.y(), d.x()) - psi, 2.0 * 3.141592653589793),
            -omega_cap, omega_cap);
      } else {
        omega *= omega_decay;
      }
      speed += (speed_goal - speed) * speed_gain;
      psi += omega * dt;
      pos += speed * dt * Eigen::Vector2d(std::cos(psi), std::sin(psi));
    }
    for (; next < samples; ++next) {
      times[next] = spec.tf;
      points.col(next) = pos;
    }
  };
  // Alternatives for retries: the same steering with the speed relaxing to 30 % less or more
  // (within the limits), which shifts when the UAV passes a crossing UAV's path.
  const double lo = spec.limits.speed_min + 0.1 * (spec.limits.speed_max - spec.limits.speed_min);
  const double hi = spec.limits.speed_max - 0.1 * (spec.limits.speed_max - spec.limits.speed_min);
  for (double f : {0.7, 1.3}) {
    simulate(std::clamp(f * spec.monitoring_speed, lo, hi));
    b.add_alternative(points);
  }
  simulate(spec.monitoring_speed);
  return b.finish_fitting(times, points);
}

// ---- the problem -------------------------------------------------------------------------------

void TrajectoryProblem::finalise() {
  int kmax = 1;
  for (const auto& g : groups_)
    if (g.built) g.family.prepare();
  screen();  // before the one rebuild: the constraint vector is assembled once per problem
  rebuild();
  for (const auto& s : squared_) {
    s.residual.prepare();
    kmax = std::max(kmax, s.residual.size());
  }
  xt_.resize(nx_ + 1);
  qx_.resize(nx_ + 1);
  r_.resize(kmax);
  gr_.resize(kmax);
  jr_.resize(kmax, nx_);
  gj_.resize(kmax, nx_);
}

void TrajectoryProblem::rebuild() {
  constraints_ = QuadraticFamily(nx_);
  blocks_.clear();
  for (const auto& g : groups_) {
    if (!g.enabled) continue;
    for (const auto& b : g.blocks)
      blocks_.push_back({b.kind, constraints_.size() + b.first, b.count, b.other});
    constraints_.append(g.family);
  }
  constraints_.prepare();
}

void TrajectoryProblem::screen() {
  if (!std::isfinite(screening_margin_)) return;
  Vector v;
  for (auto& g : groups_) {
    if (!g.screenable || !g.built) continue;
    v.resize(g.family.size());
    g.family.values(initial_, v);
    g.enabled = !(v.minCoeff() >= g.threshold);
  }
}

int TrajectoryProblem::screened_out() const {
  int k = 0;
  for (const auto& g : groups_) k += !g.enabled;
  return k;
}

int TrajectoryProblem::enable_violated(const Eigen::Ref<const Vector>& x) {
  int k = 0;
  Vector v;
  std::optional<Curve2d> p;  // formed only for deferred groups
  for (Group& g : groups_) {
    if (g.enabled) continue;
    bool violated;
    if (g.built) {
      v.resize(g.family.size());
      g.family.values(x, v);
      violated = !(v.minCoeff() >= 0.0);
    } else {
      if (!p) p = trajectory(x);
      violated = !(clearance_min_coefficient(*p, g.other_curve, g.radius, g.lo, g.hi) >= 0.0);
      if (violated) build_deferred(g);
    }
    if (violated) {
      g.enabled = true;
      ++k;
    }
  }
  if (k > 0) rebuild();
  return k;
}

void TrajectoryProblem::enable_all() {
  bool changed = false;
  for (Group& g : groups_) {
    if (!g.built) build_deferred(g);
    changed = changed || !g.enabled;
    g.enabled = true;
  }
  if (changed) rebuild();
}

double TrajectoryProblem::clearance_min_coefficient(const Curve2d& p, const Curve2d& q,
                                                    double radius, double lo, double hi) const {
  // The coefficients of the family on the same sub-interval (the refinement only splits it when
  // its fixed coefficients are negative, and then this minimum is negative too).
  const auto d = bz::difference(p.restrict(lo, hi), q.restrict(lo, hi));
  if (!d) return -std::numeric_limits<double>::infinity();
  const double lowest = bz::squared_norm(*d).control_points().minCoeff();
  return (lowest - radius * radius) * ProblemBuilder::clearance_scale(radius) -
         formulation_.backoff;
}

void TrajectoryProblem::build_deferred(Group& g) {
  // The builder finds this group by its kind, other UAV and piece and appends to it (groups_ does
  // not grow, so the reference stays valid).
  g.built = true;
  ProblemBuilder b(*this);
  b.build_clearance(g.kind, g.other_curve, g.radius, g.other, g.lo, g.hi, g.piece);
  g.family.prepare();
}

void solve(solver::Solver& solver, TrajectoryProblem& problem, const Eigen::Ref<const Vector>& x0,
           const solver::Multipliers* warm, solver::Result& result) {
  solver.solve(problem, x0, warm, result);
  int iterations = result.iterations, fe = result.function_evaluations,
      ge = result.gradient_evaluations, he = result.hessian_evaluations;
  double time = result.wall_time;
  // Each round enables at least one group, so this ends after at most screened_out() rounds.
  while (result.x.allFinite() && problem.enable_violated(result.x) > 0) {
    const Vector x = result.x;
    solver.solve(problem, x, nullptr, result);
    iterations += result.iterations;
    fe += result.function_evaluations;
    ge += result.gradient_evaluations;
    he += result.hessian_evaluations;
    time += result.wall_time;
  }
  result.iterations = iterations;
  result.function_evaluations = fe;
  result.gradient_evaluations = ge;
  result.hessian_evaluations = he;
  result.wall_time = time;
}

double TrajectoryProblem::objective(const solver::ConstVectorRef& x) {
  xt_.head(nx_) = x;
  xt_[nx_] = 1.0;
  qx_.noalias() = quadratic_cost_ * xt_;
  double f = xt_.dot(qx_);
  for (const auto& s : squared_) {
    const int k = s.residual.size();
    auto r = r_.head(k);
    auto gr = gr_.head(k);
    s.residual.values(x, r);
    gr.noalias() = s.gram * r;
    f += r.dot(gr);
  }
  return f;
}

double TrajectoryProblem::objective_gradient(const solver::ConstVectorRef& x,
                                             solver::VectorRef gradient) {
  // x̃ᵀ Q x̃ with symmetric Q: gradient 2 (Q x̃)[0:nx].
  xt_.head(nx_) = x;
  xt_[nx_] = 1.0;
  gradient.noalias() = 2.0 * quadratic_cost_.topRows(nx_) * xt_;
  double f = 0.5 * gradient.dot(x) + xt_.dot(quadratic_cost_.col(nx_));
  for (const auto& s : squared_) {
    const int k = s.residual.size();
    auto r = r_.head(k);
    auto j = jr_.topRows(k);
    s.residual.values_jacobian(x, r, j);
    auto gr = gr_.head(k);
    gr.noalias() = s.gram * r;
    f += r.dot(gr);
    gradient.noalias() += 2.0 * j.transpose() * gr;
  }
  return f;
}

void TrajectoryProblem::constraints(const solver::ConstVectorRef& x, solver::VectorRef values) {
  constraints_.values(x, values);
}

void TrajectoryProblem::constraints_jacobian(const solver::ConstVectorRef& x,
                                             solver::VectorRef values, solver::MatrixRef jacobian) {
  constraints_.values_jacobian(x, values, jacobian);
}

void TrajectoryProblem::constraints_jacobian_t(const solver::ConstVectorRef& x,
                                               solver::VectorRef values,
                                               solver::MatrixRef jacobian_t) {
  constraints_.values_jacobian_t(x, values, jacobian_t);
}

bool TrajectoryProblem::lagrangian_hessian(const solver::ConstVectorRef& x, double sigma,
                                           const solver::ConstVectorRef& weights_c,
                                           const solver::ConstVectorRef& weights_h,
                                           solver::MatrixRef hessian) {
  (void)weights_h;
  hessian.setZero();
  constraints_.add_weighted_hessian(weights_c, hessian);
  if (sigma != 0.0) {
    hessian.noalias() += (2.0 * sigma) * quadratic_cost_.topLeftCorner(nx_, nx_);
    for (const auto& s : squared_) {
      // ∇²(rᵀGr) = 2 JᵀGJ + Σ_k 2 (G r)_k ∇²r_k.
      const int k = s.residual.size();
      auto r = r_.head(k);
      auto j = jr_.topRows(k);
      s.residual.values_jacobian(x, r, j);
      auto gr = gr_.head(k);
      gr.noalias() = (2.0 * sigma) * (s.gram * r);
      s.residual.add_weighted_hessian(gr, hessian);
      auto gj = gj_.topRows(k);
      gj.noalias() = s.gram * j;
      hessian.noalias() += (2.0 * sigma) * j.transpose() * gj;
    }
  }
  return true;
}

Curve2d TrajectoryProblem::trajectory(const Eigen::Ref<const Vector>& x) const {
  Curve2d::ControlPoints cp(2, degree_ + 1);
  cp.row(0) = px_.coefficients(x).transpose();
  cp.row(1) = py_.coefficients(x).transpose();
  return Curve2d(cp, t0_, tf_);
}

Vector TrajectoryProblem::decision_from(const Curve2d& reference) const {
  if (reference.degree() != degree_)
    throw std::invalid_argument("TrajectoryProblem::decision_from: reference degree " +
                                std::to_string(reference.degree()) +
                                " != " + std::to_string(degree_));
  // Least squares on the affine map cp = A x + a (exact for the free control points).
  Matrix a(2 * (degree_ + 1), nx_);
  Vector rhs(2 * (degree_ + 1));
  for (int k = 0; k <= degree_; ++k) {
    a.row(2 * k) = px_.alpha().col(k).head(nx_).transpose();
    a.row(2 * k + 1) = py_.alpha().col(k).head(nx_).transpose();
    rhs[2 * k] = reference.control_points()(0, k) - px_.alpha()(nx_, k);
    rhs[2 * k + 1] = reference.control_points()(1, k) - py_.alpha()(nx_, k);
  }
  return a.colPivHouseholderQr().solve(rhs);
}

Vector TrajectoryProblem::decision_fitting(const Eigen::VectorXd& times,
                                           const Eigen::Matrix2Xd& points, double smoothing) const {
  return decision_fitting(times, std::vector<Eigen::Matrix2Xd>{points}, smoothing).front();
}

std::vector<Vector> TrajectoryProblem::decision_fitting(const Eigen::VectorXd& times,
                                                        const std::vector<Eigen::Matrix2Xd>& points,
                                                        double smoothing) const {
  // p(t_s) = Σ_k b_k(t_s) c_k(x) is affine in x: stack both coordinates of every sample.
  const int ns = static_cast<int>(times.size());
  Matrix a(2 * ns, nx_);
  Matrix rhs(2 * ns, static_cast<int>(points.size()));
  Eigen::RowVectorXd basis(degree_ + 1);
  for (int s = 0; s < ns; ++s) {
    // Bernstein basis b_k(τ) = C(n,k) τ^k (1 − τ)^(n−k), τ = (t − t0)/(tf − t0), by products.
    const double tau = std::clamp((times[s] - t0_) / (tf_ - t0_), 0.0, 1.0);
    double up = 1.0;
    for (int k = 0; k <= degree_; ++k, up *= tau) basis[k] = bz::binomial(degree_, k) * up;
    double down = 1.0;
    for (int k = degree_; k >= 0; --k, down *= 1.0 - tau) basis[k] *= down;
    a.row(2 * s) = basis * px_.alpha().topRows(nx_).transpose();
    a.row(2 * s + 1) = basis * py_.alpha().topRows(nx_).transpose();
    const double cx = basis.dot(px_.alpha().row(nx_)), cy = basis.dot(py_.alpha().row(nx_));
    for (size_t j = 0; j < points.size(); ++j) {
      rhs(2 * s, static_cast<int>(j)) = points[j](0, s) - cx;
      rhs(2 * s + 1, static_cast<int>(j)) = points[j](1, s) - cy;
    }
  }
  Matrix x;
  if (smoothing > 0.0 && quadratic_cost_.rows() == nx_ + 1 &&
      quadratic_cost_.topLeftCorner(nx_, nx_).trace() > 0.0) {
    // Normal equations of ‖A x − b‖² + λ x̃ᵀ Q x̃, λ = smoothing · tr(AᵀA) / tr(Q).
    const Matrix ata = a.transpose() * a;
    const Matrix q = quadratic_cost_.topLeftCorner(nx_, nx_);
    const double lam = smoothing * ata.trace() / q.trace();
    const Matrix lhs = ata + lam * q;
    Matrix r = a.transpose() * rhs;
    r.colwise() -= lam * quadratic_cost_.col(nx_).head(nx_);
    x = lhs.ldlt().solve(r);
  } else {
    x = a.colPivHouseholderQr().solve(rhs);
  }
  std::vector<Vector> out;
  out.reserve(points.size());
  for (int j = 0; j < x.cols(); ++j) out.emplace_back(x.col(j));
  return out;
}

}  // namespace vigil::problems
