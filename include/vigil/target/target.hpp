#pragma once
/// \file
/// The monitored target (paper Sect. 2): a Dubins car ẋ = v cos ψ, ẏ = v sin ψ, ψ̇ = ω driven by
/// time-stamped commands (and optionally seeded random manoeuvres); its measurements; and the
/// expected position E[p_T(t0, t)] of Eq. 1 for a density of speed and heading, as a Bernstein
/// polynomial with a certified bound on its approximation error.
///
/// Everything here is exact where a closed form exists: the truth between commands is a straight
/// segment or a circular arc evaluated in closed form (never integrated numerically), and the
/// expected position has closed forms for the point-mass, Gaussian (speed truncated at 0) and
/// uniform densities of independent speed and heading. A correlated Gaussian has none and is
/// integrated by tensor Gauss–Legendre quadrature.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vigil/bernstein/curve.hpp"
#include "vigil/core/random.hpp"

namespace vigil::target {

using bernstein::Curve2d;

/// Dubins-car state at one instant: time s, position m, heading rad, speed m/s (≥ 0), turn rate
/// rad/s.
struct TargetState {
  double time = 0.0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double heading = 0.0;
  double speed = 0.0;
  double turn_rate = 0.0;
};

/// From `time` on, each given field replaces the current value: speed (m/s, ≥ 0; 0 stops the
/// target), turn rate (rad/s), heading (rad; an instantaneous change of heading, as in the
/// paper's Scenario 3).
struct Command {
  double time = 0.0;  ///< s (the scenario file's key `t`)
  std::optional<double> speed;
  std::optional<double> turn_rate;
  std::optional<double> heading;
  /// Instantaneous displacement of the target, m (a fault: sensors or tracking jump; the Dubins
  /// car itself cannot do it). Applied before speed, turn rate and heading.
  std::optional<Eigen::Vector2d> jump;
};

/// Seeded random manoeuvres, added to the explicit commands: at exponentially distributed
/// intervals the target draws a new speed (uniform in [speed_min, speed_max], or 0 with
/// `stop_probability`) and a new turn rate (uniform in ±turn_rate_max), held until the next one.
struct RandomManoeuvres {
  bool enabled = false;
  double mean_interval = 10.0;    ///< s, > 0
  double speed_min = 0.0;         ///< m/s, ≥ 0
  double speed_max = 3.0;         ///< m/s, ≥ speed_min
  double turn_rate_max = 0.2;     ///< rad/s, ≥ 0
  double stop_probability = 0.0;  ///< in [0, 1]
  double start = 0.0;             ///< s: no random manoeuvre before this time

  /// Empty when valid; otherwise a message naming the field (as `prefix` + name), its value and
  /// the allowed range.
  std::optional<std::string> validate(const std::string& prefix = "target.random.") const;
};

struct MotionOptions {
  TargetState initial;            ///< at time 0 (initial.time must be 0)
  std::vector<Command> commands;  ///< any order on input; times in [0, ∞)
  RandomManoeuvres random;

  std::optional<std::string> validate(const std::string& prefix = "target.") const;
};

/// The true motion on [0, ∞): piecewise constant speed and turn rate between events (commands
/// and random manoeuvres), closed-form arcs and segments.
class TargetMotion {
 public:
  /// Resolves the commands (sorted by time; equal times applied in input order) and, when
  /// enabled, draws the random manoeuvres on [random.start, duration] from `Rng(seed,
  /// streams::kTargetManoeuvres)`. Throws std::invalid_argument with validate()'s message.
  ///
  /// Random manoeuvres fall at random.start + E1, + E1 + E2, … (E_k exponential with mean
  /// `mean_interval`) while < duration; each one draws, in this order, its interval, a uniform
  /// for the stop decision, a speed and a turn rate (always all four, so a seed gives the same
  /// times whatever the probabilities). At equal times explicit commands are applied first.
  /// Commands after `duration` are ignored. duration (s) must be finite and ≥ 0.
  TargetMotion(const MotionOptions& options, double duration, std::uint64_t seed);

  /// The exact state at t ≥ 0 (a heading command at exactly t is already applied). Beyond
  /// `duration` the last segment is propagated. Throws std::invalid_argument for t < 0 or not
  /// finite.
  TargetState at(double t) const;

  /// One stretch of constant speed and turn rate, [start.time, end_time). Heading is not wrapped.
  struct Segment {
    TargetState start;
    double end_time = 0.0;
  };
  /// The segments covering [0, duration] (the last one ends at `duration`; it has zero length
  /// when an event falls exactly at `duration`).
  const std::vector<Segment>& segments() const { return segments_; }

  /// A polynomial stand-in for the truth on [a, b] ⊂ [0, duration]: consecutive Bernstein pieces
  /// (one or more per segment) whose distance to the true position is at most `error_bound` for
  /// every instant (a certified interpolation-error bound, not a sampled one). Used to certify
  /// distances to the true target.
  ///
  /// Straight (or standing) stretches are one exact degree-1 piece (bound 0). Arcs are split into
  /// pieces turning by at most 0.5 rad and interpolated at Chebyshev nodes, the degree (≤ 16)
  /// raised until the bound — the analytic interpolation error plus the Lebesgue-constant bound
  /// of the fit's rounding — is ≤ `tolerance` (m, > 0); pieces are halved if 16 is not enough.
  /// A bound above `tolerance` is only returned when the tolerance is below what double
  /// precision can certify. b may exceed `duration` (the last segment is extended, as in at()).
  /// The bound is for the stored polynomial against the exact truth (it covers the fit's and the
  /// control points' rounding); evaluating either in double adds ~degree·u·|position|.
  /// Throws std::invalid_argument unless 0 ≤ a < b are finite and tolerance > 0.
  struct Piece {
    Curve2d curve;
    double error_bound = 0.0;  ///< m
  };
  std::vector<Piece> polynomial_pieces(double a, double b, double tolerance = 1e-6) const;

  double duration() const { return duration_; }

 private:
  std::vector<Segment> segments_;
  double duration_ = 0.0;
};

/// How the target is measured: every `period` seconds from t = 0, with zero-mean Gaussian noise
/// (standard deviations: position per axis, heading, speed, turn rate), available to the UAVs
/// `latency` seconds after it was taken.
struct MeasurementOptions {
  double period = 1.0;           ///< s, > 0
  double position_noise = 0.0;   ///< m, ≥ 0 (per axis)
  double heading_noise = 0.0;    ///< rad, ≥ 0
  double speed_noise = 0.0;      ///< m/s, ≥ 0 (a noisy speed is clipped at 0)
  double turn_rate_noise = 0.0;  ///< rad/s, ≥ 0
  double latency = 0.0;          ///< s, ≥ 0

  std::optional<std::string> validate(const std::string& prefix = "target.measurement.") const;
};

/// A measurement of the target's state; `state.time` is when it was taken (its time stamp, used
/// as t0 of the prediction), `available` when the UAVs receive it.
struct Measurement {
  TargetState state;
  double available = 0.0;
};

/// Every measurement taken at k·period ≤ duration (k = 0, 1, …), in order, noise drawn from
/// `Rng(seed, streams::kMeasurementNoise)` in that order: five standard normals per measurement
/// (x, y, heading, speed, turn rate), always, whichever noises are zero. The comparison
/// k·period ≤ duration allows 1e-9·period of rounding (100 · 0.1 ≤ 10).
/// `available` = time + latency.
std::vector<Measurement> measure(const TargetMotion& motion, const MeasurementOptions& options,
                                 double duration, std::uint64_t seed);

/// A one-dimensional density of the speed or of the heading around the measured value.
struct Spread {
  enum class Kind {
    kPoint,     ///< the measured value (a point mass; `width` unused)
    kGaussian,  ///< normal with standard deviation `width` (speed: truncated to ≥ 0)
    kUniform,   ///< uniform on measured ± `width` (speed: on [max(0, v − width), v + width])
  };
  Kind kind = Kind::kPoint;
  double width = 0.0;  ///< m/s or rad, ≥ 0 (> 0 for kGaussian and kUniform)
};
const char* to_string(Spread::Kind k);

/// The density p_θ of Eq. 1 around a measurement: θ = (speed, heading), centred on the measured
/// speed and heading. With `use_turn_rate` the heading turns at the measured turn rate (the
/// prediction is a family of arcs), without it the target is predicted to go straight (the paper's
/// θ-conditioned straight line).
struct PredictionOptions {
  Spread speed;
  Spread heading;
  /// Correlation of speed and heading for two Gaussians, in (−1, 1); non-zero has no closed form
  /// and is integrated by quadrature.
  double correlation = 0.0;
  bool use_turn_rate = true;
  /// Target accuracy of the Bernstein representation, m (> 0): the degree is raised until the
  /// certified approximation error is below it, up to `max_degree`.
  double tolerance = 1e-3;
  int max_degree = 12;        ///< ≥ 1
  int quadrature_nodes = 32;  ///< Gauss–Legendre nodes per dimension for quadrature (≥ 4)

  std::optional<std::string> validate(const std::string& prefix = "target.prediction.") const;
};

/// E[p_T(t0, t)] (Eq. 1) from measurement `m` (t0 = m.state.time), at t ≥ t0: the closed form where
/// one exists, quadrature otherwise. For every density E[p_T] = p0 + M ∫_0^τ e^{iωs} ds (complex
/// notation) with M = E[θ1 e^{iθ2}]: for independent speed and heading M = E[θ1] κ e^{iψ}
/// (κ = 1, exp(−σ²/2) or sin(w)/w); for the correlated Gaussian the heading integral is done in
/// closed form in whitened coordinates and the speed one by `quadrature_nodes`-point
/// Gauss–Legendre. Throws std::invalid_argument for invalid options, a non-finite measurement or
/// negative measured speed, or t < t0.
Eigen::Vector2d expected_position(const Measurement& m, double t, const PredictionOptions& options);
/// The same expectation by tensor Gauss–Legendre quadrature of Eq. 1, whatever the density (for
/// tests of the closed forms, and the correlated case): `nodes` ∈ [1, 1024] per dimension over
/// the support (Gaussian: ±8σ, speed cut at 0, density renormalised over the domain; the
/// correlated Gaussian in whitened coordinates; a point mass is one node).
Eigen::Vector2d expected_position_by_quadrature(const Measurement& m, double t,
                                                const PredictionOptions& options, int nodes);

/// The expected position over [a, b] (m.state.time ≤ a < b) as a Bernstein polynomial, with a
/// certified bound on ‖curve(t) − E[p_T(t0, t)]‖ for every t ∈ [a, b]. Without turning (ω = 0
/// or !use_turn_rate) E is affine for every density: degree 1, bound 0. Otherwise Chebyshev
/// interpolation with |d^k E/dt^k| ≤ |M| |ω|^{k−1}, the degree raised up to max_degree until the
/// bound is ≤ tolerance; if it cannot be reached, the curve with the smallest bound and that
/// (larger) bound. Throws std::invalid_argument for bad options, measurement or interval.
struct Prediction {
  Curve2d curve;
  double error_bound = 0.0;  ///< m
};
Prediction predict(const Measurement& m, double a, double b, const PredictionOptions& options);

}  // namespace vigil::target
