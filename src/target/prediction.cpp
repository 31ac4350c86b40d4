// The expected target position of Eq. 1 (target.hpp): closed forms, quadrature and the certified
// Bernstein representation.
//
// For every density of θ = (speed θ1, heading θ2) the prediction is
//   E[p](t) = p0 + E[θ1 ∫_0^τ e^{i(θ2 + ωs)} ds] = p0 + M · τ · (e^{iωτ} − 1)/(iωτ),
// τ = t − t0, with the complex moment M = E[θ1 e^{iθ2}] (complex numbers as (x, y)): a straight
// line when ω = 0 and a circular arc otherwise, whatever the density. For independent speed and
// heading M = E[θ1] · κ · e^{iψ} with κ = E[e^{i(θ2 − ψ)}] real (symmetric densities); the
// correlated Gaussian's M comes from quadrature.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "detail.hpp"
#include "vigil/target/target.hpp"

namespace vigil::target {

namespace {

/// Shortest round-trip text of v, for messages.
constexpr auto num = &vigil::bernstein::detail::format_number;

constexpr double kPi = 3.141592653589793;
constexpr int kMaxDegree = 30;
constexpr int kMinNodes = 4, kMaxNodes = 256;
/// Quadrature nodes accepted by expected_position_by_quadrature (wider than the options' range,
/// for convergence tests).
constexpr int kMaxQuadratureNodes = 1024;
/// A Gaussian is integrated over its mean ± kGaussianSpan standard deviations (outside lies a
/// mass of 1.2e-15), with the density renormalised over that domain.
constexpr double kGaussianSpan = 8.0;

const double kSqrt2 = std::sqrt(2.0);

bool correlated(const PredictionOptions& o) {
  return o.correlation != 0.0;
}

std::optional<std::string> check_spread(const Spread& s, const std::string& name,
                                        const char* unit) {
  switch (s.kind) {
    case Spread::Kind::kPoint:
    case Spread::Kind::kGaussian:
    case Spread::Kind::kUniform:
      break;
    default:
      return name + "kind = " + std::to_string(static_cast<int>(s.kind)) +
             " must be one of point, gaussian, uniform";
  }
  if (!std::isfinite(s.width) || !(s.width >= 0.0))
    return name + "width = " + num(s.width) + " " + unit + " must be finite and >= 0";
  if (s.kind != Spread::Kind::kPoint && !(s.width > 0.0))
    return name + "width = " + num(s.width) + " " + unit + " must be > 0 for a " +
           to_string(s.kind) + " spread";
  return std::nullopt;
}

std::string point(const Eigen::Vector2d& p) {
  return bernstein::detail::format_point(p.x(), p.y());
}

std::optional<std::string> check_measurement(const Measurement& m) {
  const TargetState& s = m.state;
  if (!std::isfinite(s.time))
    return "measurement state.time = " + num(s.time) + " s must be finite";
  if (!s.position.allFinite())
    return "measurement state.position = " + point(s.position) + " m must be finite";
  if (!std::isfinite(s.heading))
    return "measurement state.heading = " + num(s.heading) + " rad must be finite";
  if (!std::isfinite(s.speed) || !(s.speed >= 0.0))
    return "measurement state.speed = " + num(s.speed) + " m/s must be finite and >= 0";
  if (!std::isfinite(s.turn_rate))
    return "measurement state.turn_rate = " + num(s.turn_rate) + " rad/s must be finite";
  return std::nullopt;
}

void check_inputs(const char* who, const Measurement& m, const PredictionOptions& options) {
  if (auto why = check_measurement(m)) throw std::invalid_argument(std::string(who) + ": " + *why);
  if (auto why = options.validate()) throw std::invalid_argument(std::string(who) + ": " + *why);
}

void check_time(const char* who, double t, double t0) {
  if (!std::isfinite(t) || !(t >= t0)) {
    throw std::invalid_argument(std::string(who) + ": t = " + num(t) +
                                " s must be finite and >= the measurement time " + num(t0) + " s");
  }
}

double turn_rate(const Measurement& m, const PredictionOptions& o) {
  return o.use_turn_rate ? m.state.turn_rate : 0.0;
}

/// Standard normal density and distribution function.
double phi(double z) {
  return std::exp(-0.5 * z * z) / std::sqrt(2.0 * kPi);
}
double big_phi(double z) {
  return 0.5 * std::erfc(-z / std::sqrt(2.0));
}

/// E[θ1] around the measured speed v ≥ 0.
double mean_speed(double v, const Spread& s) {
  switch (s.kind) {
    case Spread::Kind::kGaussian: {
      // Normal N(v, σ²) truncated to θ1 ≥ 0: v + σ φ(α)/Φ(α), α = v/σ ≥ 0 (so Φ(α) ≥ 1/2).
      const double alpha = v / s.width;
      return v + s.width * phi(alpha) / big_phi(alpha);
    }
    case Spread::Kind::kUniform:
      // Uniform on [max(0, v − w), v + w]: the part below 0 is cut off, not piled up at 0.
      return 0.5 * (std::max(0.0, v - s.width) + v + s.width);
    case Spread::Kind::kPoint:
    default:
      return v;
  }
}

/// κ = E[e^{i(θ2 − ψ)}] (real for these symmetric densities).
double heading_factor(const Spread& s) {
  switch (s.kind) {
    case Spread::Kind::kGaussian:
      return std::exp(-0.5 * s.width * s.width);
    case Spread::Kind::kUniform:
      return detail::sinc(s.width);
    case Spread::Kind::kPoint:
    default:
      return 1.0;
  }
}

/// One dimension of the quadrature in the standardised variable u (θ = centre + width · u):
/// nodes and weights = Gauss–Legendre weight × half length × the (unnormalised) density at the
/// node, over the support: u ∈ [−8, 8] for a Gaussian, [−1, 1] for a uniform, cut at θ ≥ 0 for
/// the speed; the single node u = 0 for a point mass.
struct Axis {
  std::vector<double> u, w;
};

Axis axis(double centre, const Spread& s, bool is_speed, int n) {
  Axis a;
  if (s.kind == Spread::Kind::kPoint) {
    a.u = {0.0};
    a.w = {1.0};
    return a;
  }
  const bool gaussian = s.kind == Spread::Kind::kGaussian;
  const double hi = gaussian ? kGaussianSpan : 1.0;
  double lo = -hi;
  if (is_speed) lo = std::max(lo, -centre / s.width);  // θ1 = centre + width · u ≥ 0
  const detail::GaussLegendre& rule = detail::gauss_legendre(n);
  const double mid = 0.5 * (lo + hi), rad = 0.5 * (hi - lo);
  for (int i = 0; i < n; ++i) {
    const double u = mid + rad * rule.nodes[i];
    a.u.push_back(u);
    a.w.push_back(rad * rule.weights[i] * (gaussian ? std::exp(-0.5 * u * u) : 1.0));
  }
  return a;
}

double width_of(const Spread& s) {
  return s.kind == Spread::Kind::kPoint ? 0.0 : s.width;
}

/// Runs f(θ1, θ2, weight) over the tensor rule; returns the total weight (the normaliser, so the
/// density is renormalised over the integration domain). For the correlated Gaussian the rule is
/// laid in whitened coordinates, θ1 = v + σ1 z1, θ2 = ψ + σ2 (ρ z1 + √(1−ρ²) z2) with z1, z2
/// independent standard normals (z1 cut at θ1 ≥ 0), so that a strong correlation does not
/// concentrate the density on a diagonal of the grid.
template <class F>
double for_each_node(const Measurement& m, const PredictionOptions& o, int n, F&& f) {
  const double v = m.state.speed, psi = m.state.heading;
  const Axis sa = axis(v, o.speed, true, n);
  const Axis ha = axis(psi, o.heading, false, n);
  const double s1 = width_of(o.speed), s2 = width_of(o.heading);
  const double rho = o.correlation, rho_c = std::sqrt(1.0 - rho * rho);
  double total = 0.0;
  for (std::size_t i = 0; i < sa.u.size(); ++i) {
    const double theta1 = v + s1 * sa.u[i];
    for (std::size_t j = 0; j < ha.u.size(); ++j) {
      const double theta2 = psi + s2 * (rho * sa.u[i] + rho_c * ha.u[j]);
      const double weight = sa.w[i] * ha.w[j];
      total += weight;
      f(theta1, theta2, weight);
    }
  }
  return total;
}

/// M = E[θ1 e^{iθ2}] for the correlated Gaussian: in whitened coordinates the heading integral
/// is closed, E[e^{iθ2} | z1] = e^{i(ψ + σ2 ρ z1)} exp(−σ2² (1−ρ²)/2), which leaves a
/// one-dimensional Gauss–Legendre quadrature over the truncated z1 (far more accurate than the
/// tensor rule for the same node count).
Eigen::Vector2d correlated_moment(const Measurement& m, const PredictionOptions& o) {
  const double v = m.state.speed, psi = m.state.heading;
  const double s1 = o.speed.width, s2 = o.heading.width, rho = o.correlation;
  const Axis sa = axis(v, o.speed, true, o.quadrature_nodes);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double total = 0.0;
  for (std::size_t i = 0; i < sa.u.size(); ++i) {
    const double phase = s2 * rho * sa.u[i];
    sum += (sa.w[i] * (v + s1 * sa.u[i])) * Eigen::Vector2d(std::cos(phase), std::sin(phase));
    total += sa.w[i];
  }
  const double kappa = std::exp(-0.5 * s2 * s2 * (1.0 - rho * rho));
  return detail::cmul(Eigen::Vector2d(std::cos(psi), std::sin(psi)), (kappa / total) * sum);
}

/// M = E[θ1 e^{iθ2}]: closed form for independent speed and heading, quadrature otherwise.
Eigen::Vector2d moment(const Measurement& m, const PredictionOptions& o) {
  if (correlated(o)) return correlated_moment(m, o);
  const double psi = m.state.heading;
  return mean_speed(m.state.speed, o.speed) * heading_factor(o.heading) *
         Eigen::Vector2d(std::cos(psi), std::sin(psi));
}

/// E[p] − p0 at τ = t − t0 for the moment M and turn rate ω.
Eigen::Vector2d displacement(const Eigen::Vector2d& M, double omega, double tau) {
  return tau * detail::cmul(M, detail::arc_factor(omega * tau));
}

}  // namespace

const char* to_string(Spread::Kind k) {
  switch (k) {
    case Spread::Kind::kPoint:
      return "point";
    case Spread::Kind::kGaussian:
      return "gaussian";
    case Spread::Kind::kUniform:
      return "uniform";
  }
  return "unknown";
}

std::optional<std::string> PredictionOptions::validate(const std::string& prefix) const {
  if (auto why = check_spread(speed, prefix + "speed.", "m/s")) return why;
  if (auto why = check_spread(heading, prefix + "heading.", "rad")) return why;
  if (!(correlation > -1.0 && correlation < 1.0))
    return prefix + "correlation = " + num(correlation) + " must lie in (-1, 1)";
  if (correlation != 0.0 &&
      !(speed.kind == Spread::Kind::kGaussian && heading.kind == Spread::Kind::kGaussian))
    return prefix + "correlation = " + num(correlation) +
           " must be 0 unless speed and heading are both gaussian (speed: " +
           to_string(speed.kind) + ", heading: " + to_string(heading.kind) + ")";
  if (!std::isfinite(tolerance) || !(tolerance > 0.0))
    return prefix + "tolerance = " + num(tolerance) + " m must be finite and > 0";
  if (max_degree < 1 || max_degree > kMaxDegree)
    return prefix + "max_degree = " + std::to_string(max_degree) + " must lie in [1, " +
           std::to_string(kMaxDegree) + "]";
  if (quadrature_nodes < kMinNodes || quadrature_nodes > kMaxNodes)
    return prefix + "quadrature_nodes = " + std::to_string(quadrature_nodes) + " must lie in [" +
           std::to_string(kMinNodes) + ", " + std::to_string(kMaxNodes) + "]";
  return std::nullopt;
}

Eigen::Vector2d expected_position(const Measurement& m, double t,
                                  const PredictionOptions& options) {
  check_inputs("expected_position", m, options);
  check_time("expected_position", t, m.state.time);
  return m.state.position +
         displacement(moment(m, options), turn_rate(m, options), t - m.state.time);
}

Eigen::Vector2d expected_position_by_quadrature(const Measurement& m, double t,
                                                const PredictionOptions& options, int nodes) {
  check_inputs("expected_position_by_quadrature", m, options);
  check_time("expected_position_by_quadrature", t, m.state.time);
  if (nodes < 1 || nodes > kMaxQuadratureNodes) {
    throw std::invalid_argument(
        "expected_position_by_quadrature: nodes = " + std::to_string(nodes) + " must lie in [1, " +
        std::to_string(kMaxQuadratureNodes) + "]");
  }
  // The integrand of Eq. 1 at each node: θ1 ∫_0^τ (cos, sin)(θ2 + ωs) ds, in closed form.
  const double tau = t - m.state.time;
  const Eigen::Vector2d arc = tau * detail::arc_factor(turn_rate(m, options) * tau);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  const double total = for_each_node(m, options, nodes, [&](double s, double h, double w) {
    sum += (w * s) * detail::cmul(Eigen::Vector2d(std::cos(h), std::sin(h)), arc);
  });
  return m.state.position + sum / total;
}

Prediction predict(const Measurement& m, double a, double b, const PredictionOptions& options) {
  check_inputs("predict", m, options);
  const double t0 = m.state.time;
  if (!std::isfinite(a) || !std::isfinite(b) || !(a >= t0) || !(b > a)) {
    throw std::invalid_argument("predict: interval [" + num(a) + ", " + num(b) +
                                "] s must be finite with measurement time " + num(t0) +
                                " s <= a < b");
  }
  const Eigen::Vector2d M = moment(m, options);
  const double omega = turn_rate(m, options);
  const Eigen::Vector2d& p0 = m.state.position;

  if (omega == 0.0) {
    // E[p] is affine in t for every density: exact at degree 1.
    Curve2d::ControlPoints cp(2, 2);
    cp.col(0) = p0 + displacement(M, 0.0, a - t0);
    cp.col(1) = p0 + displacement(M, 0.0, b - t0);
    return {Curve2d(std::move(cp), a, b), 0.0};
  }

  // d^k/dτ^k of M ∫_0^τ e^{iωs} ds is M (iω)^{k−1} e^{iωτ}: each coordinate is bounded by
  // |M| |ω|^{k−1} (|M| = E[θ1]·|κ| for independent speed and heading; for the correlated
  // Gaussian it is at most E[θ1]).
  const double amplitude = M.norm();
  const double h = b - a;
  const auto analytic = [&](int d) {
    return kSqrt2 * detail::chebyshev_bound(amplitude, omega, h, d);
  };
  int first = 1;
  while (first < options.max_degree && analytic(first) > options.tolerance) ++first;
  int last = options.max_degree;
  if (analytic(first) > options.tolerance) {
    // Unreachable: the bound may first grow with the degree (when |ω| h > 8); take the degree
    // with the smallest one.
    for (int k = 1; k <= options.max_degree; ++k)
      if (analytic(k) < analytic(first)) first = k;
    last = first;
  }
  const auto g = [&](double s) { return displacement(M, omega, a + s * h - t0); };
  const detail::CertifiedFit fit =
      detail::certified_fit(g, analytic, first, last, options.tolerance);
  Curve2d::ControlPoints cp = fit.control_points.colwise() + p0;
  const double bound = fit.bound + detail::translation_rounding(cp);
  // E[p] = p0 + iM/ω − (iM/ω) e^{iωτ} is a circle of radius |M|/|ω| around p0 + iM/ω: the
  // constant curve at its centre is within that radius at every instant. For a target turning
  // fast over a long interval (|ω| h ≫ 1) no polynomial of max_degree comes close, and the fit's
  // certified bound grows far beyond the radius (hundreds of metres: a no-fly radius larger than
  // the outer circle); the centre is then the better certified prediction.
  const double radius = amplitude / std::abs(omega);
  if (bound > radius) {
    Curve2d::ControlPoints centre(2, 2);
    centre.col(0) = p0 + Eigen::Vector2d(-M.y(), M.x()) / omega;
    centre.col(1) = centre.col(0);
    const double rounding = detail::translation_rounding(centre);
    return {Curve2d(std::move(centre), a, b), radius * (1.0 + 1e-12) + rounding};
  }
  return {Curve2d(std::move(cp), a, b), bound};
}

}  // namespace vigil::target
