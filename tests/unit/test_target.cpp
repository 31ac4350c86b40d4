// The target module (target/target.hpp): the closed-form truth against a fine RK4 integration,
// commands and random manoeuvres, certified polynomial pieces against dense sampling, measurement
// noise statistics, the closed-form expected positions of Eq. 1 against quadrature (and against
// independent analytic results), the certified Bernstein prediction, and validation messages.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "../../src/target/detail.hpp"  // internal helpers: quadrature rule and Bernstein fit
#include "vigil/target/target.hpp"

namespace vt = vigil::target;

namespace {

constexpr double kPi = 3.141592653589793;
/// Slack for the rounding of evaluating a curve or a closed form at ~100 m (the certified bounds
/// are exact-arithmetic bounds of the represented polynomials).
constexpr double kEval = 1e-11;  // m

vt::Command command(double t, std::optional<double> speed, std::optional<double> turn_rate,
                    std::optional<double> heading = std::nullopt) {
  vt::Command c;
  c.time = t;
  c.speed = speed;
  c.turn_rate = turn_rate;
  c.heading = heading;
  return c;
}

/// Paper-like start (Scenario 2/3) followed by arcs, a heading jump, a stop and a near-straight
/// stretch. Listed in time order (the RK4 reference below relies on it).
vt::MotionOptions scenario() {
  vt::MotionOptions o;
  o.initial.position = {25.0, 25.0};
  o.initial.heading = 0.0;
  o.initial.speed = 3.0;
  o.commands = {command(1.0, std::nullopt, 0.2),          command(4.0, 5.0, std::nullopt),
                command(6.0, std::nullopt, 0.0, kPi / 4), command(8.0, 2.0, -0.3),
                command(12.0, 0.0, std::nullopt),         command(14.0, 1.0, 1e-9)};
  return o;
}

struct Rk4State {
  double x, y, psi;
};

/// ẋ = v cos ψ, ẏ = v sin ψ, ψ̇ = ω over dt with `steps` classical RK4 steps.
Rk4State rk4(Rk4State s, double v, double omega, double dt, int steps) {
  const double h = dt / steps;
  const auto f = [&](const Rk4State& q) {
    return Rk4State{v * std::cos(q.psi), v * std::sin(q.psi), omega};
  };
  const auto add = [](const Rk4State& a, const Rk4State& b, double k) {
    return Rk4State{a.x + k * b.x, a.y + k * b.y, a.psi + k * b.psi};
  };
  for (int i = 0; i < steps; ++i) {
    const Rk4State k1 = f(s);
    const Rk4State k2 = f(add(s, k1, h / 2));
    const Rk4State k3 = f(add(s, k2, h / 2));
    const Rk4State k4 = f(add(s, k3, h));
    s.x += h / 6 * (k1.x + 2 * k2.x + 2 * k3.x + k4.x);
    s.y += h / 6 * (k1.y + 2 * k2.y + 2 * k3.y + k4.y);
    s.psi += h / 6 * (k1.psi + 2 * k2.psi + 2 * k3.psi + k4.psi);
  }
  return s;
}

vt::Measurement measured(double t0, Eigen::Vector2d p, double heading, double speed,
                         double turn_rate) {
  vt::Measurement m;
  m.state.time = t0;
  m.state.position = p;
  m.state.heading = heading;
  m.state.speed = speed;
  m.state.turn_rate = turn_rate;
  m.available = t0;
  return m;
}

vt::Spread spread(vt::Spread::Kind k, double width) {
  vt::Spread s;
  s.kind = k;
  s.width = width;
  return s;
}

/// ∫_0^τ e^{iωs} ds written directly (independent of the library's stable form; ω not tiny).
Eigen::Vector2d arc_integral(double omega, double tau) {
  if (omega == 0.0) return {tau, 0.0};
  return {std::sin(omega * tau) / omega, (1.0 - std::cos(omega * tau)) / omega};
}
Eigen::Vector2d cmul(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return {a.x() * b.x() - a.y() * b.y(), a.x() * b.y() + a.y() * b.x()};
}

std::string message_of(const std::optional<std::string>& why) {
  return why ? *why : std::string("<valid>");
}

}  // namespace

// ---- internal helpers --------------------------------------------------------------------------

TEST(TargetDetail, GaussLegendreIsExactToDegreeTwoNMinusOne) {
  for (int n : {1, 2, 3, 7, 32, 256}) {
    const auto& rule = vigil::target::detail::gauss_legendre(n);
    for (int k : {0, 2 * n - 2, 2 * n - 1}) {
      double sum = 0.0;
      for (int i = 0; i < n; ++i) sum += rule.weights[i] * std::pow(rule.nodes[i], k);
      EXPECT_NEAR(sum, k % 2 == 0 ? 2.0 / (k + 1) : 0.0, 1e-14) << "n = " << n << ", degree " << k;
    }
    for (int i = 0; i + 1 < n; ++i) EXPECT_LT(rule.nodes[i], rule.nodes[i + 1]);
  }
}

TEST(TargetDetail, ChebyshevFitReproducesPolynomialsAndIsStableForSmallTurns) {
  namespace vd = vigil::target::detail;
  // A cubic in Bernstein form with known control points comes back exactly (up to rounding).
  Eigen::Matrix2Xd c(2, 4);
  c << 1.0, -2.0, 0.5, 3.0, 0.0, 4.0, -1.0, 2.0;
  const vigil::bernstein::Curve2d cubic(c, 0.0, 1.0);
  for (int d : {3, 8, 16}) {
    const vd::BernsteinFit fit = vd::chebyshev_fit([&](double s) { return cubic(s); }, d);
    const vigil::bernstein::Curve2d back(fit.control_points, 0.0, 1.0);
    EXPECT_LE((back.elevate_to(16).control_points() - cubic.elevate_to(16).control_points())
                  .cwiseAbs()
                  .maxCoeff(),
              1e-12)
        << "degree " << d;
    EXPECT_LT(fit.rounding_bound, 1e-12);
  }
  // The arc factor is continuous through its series switch and at 0.
  EXPECT_EQ(vd::arc_factor(0.0), Eigen::Vector2d(1.0, 0.0));
  EXPECT_NEAR((vd::arc_factor(1e-4 * (1 - 1e-12)) - vd::arc_factor(1e-4 * (1 + 1e-12))).norm(), 0.0,
              4e-16);  // an ulp or two of values near 1
}

// ---- the truth ---------------------------------------------------------------------------------

TEST(TargetMotion, AtAgreesWithFineRk4BetweenAndAcrossCommands) {
  const vt::MotionOptions o = scenario();
  const vt::TargetMotion motion(o, 16.0, 1);
  // RK4 from the initial state, applying each command at its time; compare at several instants
  // inside every stretch.
  Rk4State s{o.initial.position.x(), o.initial.position.y(), o.initial.heading};
  double v = o.initial.speed, w = o.initial.turn_rate, t = 0.0;
  std::vector<double> stops;
  for (const auto& c : o.commands) stops.push_back(c.time);
  stops.push_back(16.0);
  std::size_t next = 0;
  double max_err = 0.0;
  for (double stop : stops) {
    // Four check points per stretch.
    for (int k = 1; k <= 4; ++k) {
      const double tk = t + (stop - t) * k / 4.0;
      s = rk4(s, v, w, tk - (t + (stop - t) * (k - 1) / 4.0), 400);
      const vt::TargetState truth = motion.at(tk);
      // The position is continuous, also at a command; the commanded values apply from it on.
      max_err = std::max(max_err, std::hypot(truth.position.x() - s.x, truth.position.y() - s.y));
      if (k < 4 || next >= o.commands.size()) {
        EXPECT_NEAR(truth.heading, s.psi, 1e-10) << "t = " << tk;
        EXPECT_EQ(truth.speed, v) << "t = " << tk;
        EXPECT_EQ(truth.turn_rate, w) << "t = " << tk;
      }
    }
    t = stop;
    if (next < o.commands.size()) {
      const auto& c = o.commands[next++];
      if (c.speed) v = *c.speed;
      if (c.turn_rate) w = *c.turn_rate;
      if (c.heading) s.psi = *c.heading;
    }
  }
  EXPECT_LT(max_err, 1e-9);
}

TEST(TargetMotion, HeadingCommandIsAppliedAtItsInstant) {
  const vt::TargetMotion motion(scenario(), 16.0, 1);
  const vt::TargetState at = motion.at(6.0);
  const vt::TargetState before = motion.at(6.0 - 1e-9);
  EXPECT_EQ(at.heading, kPi / 4);
  EXPECT_EQ(at.turn_rate, 0.0);
  EXPECT_NEAR(before.heading, 0.0 + 0.2 * 5.0, 1e-8);  // still the arc's heading
  EXPECT_LE((at.position - before.position).norm(), 5.0 * 1e-9 * (1 + 1e-6));
}

TEST(TargetMotion, PositionIsContinuousAcrossEveryEvent) {
  const vt::TargetMotion motion(scenario(), 16.0, 1);
  const auto& segs = motion.segments();
  ASSERT_EQ(segs.size(), 7u);
  EXPECT_EQ(segs.front().start.time, 0.0);
  EXPECT_EQ(segs.back().end_time, 16.0);
  for (std::size_t i = 0; i + 1 < segs.size(); ++i) {
    const double te = segs[i].end_time;
    EXPECT_EQ(segs[i + 1].start.time, te);
    const double delta = 1e-7;
    const double v = segs[i].start.speed;
    EXPECT_LE((motion.at(te).position - motion.at(te - delta).position).norm(),
              v * delta * (1 + 1e-6) + 1e-12)
        << "event at t = " << te;
    EXPECT_EQ(motion.at(te).position, segs[i + 1].start.position);
  }
}

TEST(TargetMotion, CommandsAreSortedStablyAndIgnoredBeyondTheDuration) {
  vt::MotionOptions o;
  o.initial.speed = 1.0;
  o.commands = {command(5.0, 1.0, std::nullopt), command(2.0, 4.0, std::nullopt),
                command(5.0, 2.0, std::nullopt), command(30.0, 9.0, std::nullopt)};
  const vt::TargetMotion motion(o, 10.0, 1);
  EXPECT_EQ(motion.at(1.0).speed, 1.0);
  EXPECT_EQ(motion.at(3.0).speed, 4.0);
  EXPECT_EQ(motion.at(5.0).speed, 2.0);  // the later of the two commands at t = 5
  ASSERT_EQ(motion.segments().size(), 3u);
  EXPECT_EQ(motion.segments().back().end_time, 10.0);
  // Beyond the duration the last segment goes on; the command at t = 30 is not applied.
  const vt::TargetState late = motion.at(40.0);
  EXPECT_EQ(late.speed, 2.0);
  EXPECT_NEAR(late.position.x(), 2.0 * 1.0 + 3.0 * 4.0 + 35.0 * 2.0, 1e-12);
}

TEST(TargetMotion, CommandAtTheDurationIsSeenAtTheDuration) {
  vt::MotionOptions o;
  o.initial.speed = 1.0;
  o.commands = {command(10.0, std::nullopt, std::nullopt, 1.0)};
  const vt::TargetMotion motion(o, 10.0, 1);
  EXPECT_EQ(motion.at(10.0).heading, 1.0);
  EXPECT_EQ(motion.segments().back().end_time, 10.0);
  const auto pieces = motion.polynomial_pieces(0.0, 10.0);
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_EQ(pieces[0].curve.tf(), 10.0);
}

TEST(TargetMotion, StraightLineIsExactAndSmallTurnRatesAreContinuous) {
  vt::MotionOptions o;
  o.initial.position = {1.0, -2.0};
  o.initial.heading = 0.3;
  o.initial.speed = 3.0;
  const vt::TargetMotion straight(o, 20.0, 1);
  const Eigen::Vector2d expected =
      o.initial.position + 3.0 * 7.5 * Eigen::Vector2d(std::cos(0.3), std::sin(0.3));
  EXPECT_LE((straight.at(7.5).position - expected).norm(), 1e-13);
  // Across the switch of the stable arc factor (ωτ = 1e-4) and towards ω = 0 the position moves
  // smoothly: at τ = 1 the offsets are the Taylor series v (ω/2 − ω³/24) across and
  // v (1 − ω²/6 + ω⁴/120) along.
  // From the origin with heading 0 the coordinates are the offsets themselves (relative
  // accuracy, no cancellation against the start position).
  for (double omega : {1e-4 * (1 - 1e-9), 1e-4 * (1 + 1e-9), 1e-9, 1e-14, -1e-7}) {
    vt::MotionOptions oc;
    oc.initial.speed = 3.0;
    oc.initial.turn_rate = omega;
    const vt::TargetMotion arc(oc, 20.0, 1);
    const Eigen::Vector2d p = arc.at(1.0).position;
    const double w2 = omega * omega;
    EXPECT_NEAR(p.y(), 3.0 * omega * (0.5 - w2 / 24.0), 1e-14 * std::abs(omega))
        << "omega = " << omega;
    EXPECT_NEAR(p.x(), 3.0 * (1.0 - w2 / 6.0 + w2 * w2 / 120.0), 1e-15) << "omega = " << omega;
  }
}

TEST(TargetMotion, RandomManoeuvresAreSeededAndWithinTheirRanges) {
  vt::MotionOptions o;
  o.initial.speed = 1.0;
  o.random.enabled = true;
  o.random.mean_interval = 2.0;
  o.random.speed_min = 0.5;
  o.random.speed_max = 4.0;
  o.random.turn_rate_max = 0.3;
  o.random.start = 10.0;
  o.commands = {command(5.0, 2.0, std::nullopt)};
  const vt::TargetMotion a(o, 60.0, 42), b(o, 60.0, 42), c(o, 60.0, 43);
  ASSERT_EQ(a.segments().size(), b.segments().size());
  for (std::size_t i = 0; i < a.segments().size(); ++i) {
    EXPECT_EQ(a.segments()[i].start.time, b.segments()[i].start.time);
    EXPECT_EQ(a.segments()[i].start.speed, b.segments()[i].start.speed);
    EXPECT_EQ(a.segments()[i].start.turn_rate, b.segments()[i].start.turn_rate);
  }
  EXPECT_NE(a.at(59.0).position, c.at(59.0).position);
  // ~25 manoeuvres expected on [10, 60]; the explicit command survives.
  EXPECT_GT(a.segments().size(), 8u);
  EXPECT_LT(a.segments().size(), 60u);
  EXPECT_EQ(a.at(7.0).speed, 2.0);
  EXPECT_EQ(a.segments()[1].start.time, 5.0);
  for (std::size_t i = 2; i < a.segments().size(); ++i) {
    const auto& s = a.segments()[i].start;
    EXPECT_GE(s.time, 10.0);
    EXPECT_GE(s.speed, 0.5);
    EXPECT_LE(s.speed, 4.0);
    EXPECT_LE(std::abs(s.turn_rate), 0.3);
  }
  // Always stopping: every manoeuvre sets speed 0.
  o.random.stop_probability = 1.0;
  const vt::TargetMotion stopped(o, 60.0, 42);
  for (std::size_t i = 2; i < stopped.segments().size(); ++i)
    EXPECT_EQ(stopped.segments()[i].start.speed, 0.0);
  // The same manoeuvre times whatever the stop probability (the draws stay aligned).
  ASSERT_EQ(stopped.segments().size(), a.segments().size());
  EXPECT_EQ(stopped.segments()[4].start.time, a.segments()[4].start.time);
}

// ---- polynomial pieces -------------------------------------------------------------------------

TEST(TargetPieces, DenselySampledErrorIsWithinTheCertifiedBound) {
  vt::MotionOptions o = scenario();
  o.commands.push_back(command(15.0, 10.0, 0.6));  // a long, tight spiral at the end
  const vt::TargetMotion motion(o, 40.0, 1);
  for (double tol : {1e-6, 1e-2}) {
    const double a = 0.3, b = 39.7;
    const auto pieces = motion.polynomial_pieces(a, b, tol);
    ASSERT_FALSE(pieces.empty());
    EXPECT_EQ(pieces.front().curve.t0(), a);
    EXPECT_EQ(pieces.back().curve.tf(), b);
    double max_ratio = 0.0;
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      const auto& p = pieces[k];
      if (k + 1 < pieces.size()) {
        EXPECT_EQ(p.curve.tf(), pieces[k + 1].curve.t0());
      }
      EXPECT_LE(p.error_bound, tol);
      const vt::TargetState s = motion.at(p.curve.t0());
      if (s.turn_rate == 0.0 || s.speed == 0.0) {  // a line (or a point): exact
        EXPECT_EQ(p.curve.degree(), 1);
        EXPECT_EQ(p.error_bound, 0.0);
      } else {  // an arc piece turns by at most 0.5 rad
        EXPECT_LE(std::abs(s.turn_rate) * p.curve.duration(), 0.5 + 1e-12);
      }
      double err = 0.0;
      for (int j = 0; j <= 64; ++j) {
        const double t = p.curve.t0() + p.curve.duration() * j / 64.0;
        err = std::max(err, (p.curve(t) - motion.at(t).position).norm());
      }
      EXPECT_LE(err, p.error_bound + kEval) << "piece " << k << " tol " << tol;
      if (p.error_bound > 0) max_ratio = std::max(max_ratio, err / p.error_bound);
    }
    // Not vacuous: somewhere the true error is a sizeable fraction of the bound.
    if (tol > 1e-3) {
      EXPECT_GT(max_ratio, 1e-3);
    }
  }
}

TEST(TargetPieces, LowerToleranceRaisesTheDegreeAndBeyondDurationExtends) {
  vt::MotionOptions o;
  o.initial.speed = 4.0;
  o.initial.turn_rate = 0.1;
  const vt::TargetMotion motion(o, 10.0, 1);
  const auto coarse = motion.polynomial_pieces(0.0, 5.0, 1e-1);
  const auto fine = motion.polynomial_pieces(0.0, 5.0, 1e-9);
  ASSERT_EQ(coarse.size(), 1u);  // 0.5 rad of turn: one piece
  ASSERT_EQ(fine.size(), 1u);
  EXPECT_LT(coarse[0].curve.degree(), fine[0].curve.degree());
  EXPECT_LE(fine[0].error_bound, 1e-9);
  const auto beyond = motion.polynomial_pieces(8.0, 14.0, 1e-6);
  EXPECT_EQ(beyond.back().curve.tf(), 14.0);
  for (const auto& p : beyond)
    EXPECT_LE((p.curve(p.curve.tf()) - motion.at(p.curve.tf()).position).norm(),
              p.error_bound + kEval);
  EXPECT_THROW((void)motion.polynomial_pieces(3.0, 3.0), std::invalid_argument);
  EXPECT_THROW((void)motion.polynomial_pieces(-1.0, 3.0), std::invalid_argument);
  EXPECT_THROW((void)motion.polynomial_pieces(0.0, 3.0, 0.0), std::invalid_argument);
}

// ---- measurements ------------------------------------------------------------------------------

TEST(TargetMeasure, TimesLatencyAndExactnessWithoutNoise) {
  const vt::TargetMotion motion(scenario(), 16.0, 1);
  vt::MeasurementOptions mo;
  mo.period = 0.5;
  mo.latency = 0.25;
  const auto ms = vt::measure(motion, mo, 10.0, 7);
  ASSERT_EQ(ms.size(), 21u);
  for (std::size_t k = 0; k < ms.size(); ++k) {
    EXPECT_EQ(ms[k].state.time, 0.5 * k);
    EXPECT_EQ(ms[k].available, 0.5 * k + 0.25);
    EXPECT_EQ(ms[k].state.position, motion.at(0.5 * k).position);
    EXPECT_EQ(ms[k].state.heading, motion.at(0.5 * k).heading);
  }
  mo.period = 0.1;  // 100 · 0.1 rounds above 10: still measured
  EXPECT_EQ(vt::measure(motion, mo, 10.0, 7).size(), 101u);
}

TEST(TargetMeasure, NoiseHasTheRequestedStatisticsAndAlignedStreams) {
  vt::MotionOptions o;
  o.initial.speed = 5.0;
  o.initial.turn_rate = 0.01;
  const vt::TargetMotion motion(o, 200.0, 1);
  vt::MeasurementOptions mo;
  mo.period = 0.01;
  mo.position_noise = 2.0;
  mo.heading_noise = 0.1;
  mo.speed_noise = 0.1;  // 50 σ from 0: no clipping
  mo.turn_rate_noise = 0.01;
  const auto ms = vt::measure(motion, mo, 200.0, 11);
  const double n = static_cast<double>(ms.size());
  ASSERT_EQ(ms.size(), 20001u);
  const std::array<double, 5> sigma{2.0, 2.0, 0.1, 0.1, 0.01};
  std::array<double, 5> sum{}, sum2{};
  for (const auto& m : ms) {
    const vt::TargetState t = motion.at(m.state.time);
    const std::array<double, 5> e{
        m.state.position.x() - t.position.x(), m.state.position.y() - t.position.y(),
        m.state.heading - t.heading, m.state.speed - t.speed, m.state.turn_rate - t.turn_rate};
    for (int i = 0; i < 5; ++i) sum[i] += e[i], sum2[i] += e[i] * e[i];
  }
  for (int i = 0; i < 5; ++i) {
    const double mean = sum[i] / n;
    const double sd = std::sqrt(sum2[i] / n - mean * mean);
    EXPECT_LT(std::abs(mean), 5.0 * sigma[i] / std::sqrt(n)) << "quantity " << i;
    EXPECT_NEAR(sd / sigma[i], 1.0, 0.05) << "quantity " << i;  // ±7 standard errors
  }
  // The x noise does not depend on which other noises are on.
  vt::MeasurementOptions only_position;
  only_position.period = 0.01;
  only_position.position_noise = 2.0;
  const auto mp = vt::measure(motion, only_position, 1.0, 11);
  for (std::size_t k = 0; k < mp.size(); ++k) EXPECT_EQ(mp[k].state.position, ms[k].state.position);
  // Deterministic per seed, different across seeds.
  EXPECT_EQ(vt::measure(motion, mo, 1.0, 11)[5].state.position, ms[5].state.position);
  EXPECT_NE(vt::measure(motion, mo, 1.0, 12)[5].state.position, ms[5].state.position);
}

TEST(TargetMeasure, NoisySpeedIsClippedAtZero) {
  vt::MotionOptions o;  // a standing target
  const vt::TargetMotion motion(o, 10.0, 1);
  vt::MeasurementOptions mo;
  mo.period = 0.1;
  mo.speed_noise = 1.0;
  int zeros = 0, positive = 0;
  for (const auto& m : vt::measure(motion, mo, 10.0, 3)) {
    EXPECT_GE(m.state.speed, 0.0);
    (m.state.speed == 0.0 ? zeros : positive)++;
  }
  EXPECT_GT(zeros, 20);
  EXPECT_GT(positive, 20);
}

// ---- expected position (Eq. 1) -----------------------------------------------------------------

TEST(TargetExpected, ClosedFormsAgreeWithQuadratureForEveryDensity) {
  using K = vt::Spread::Kind;
  const std::array<vt::Spread, 3> speeds{spread(K::kPoint, 0.0), spread(K::kGaussian, 0.8),
                                         spread(K::kUniform, 1.0)};
  const std::array<vt::Spread, 3> headings{spread(K::kPoint, 0.0), spread(K::kGaussian, 0.3),
                                           spread(K::kUniform, 0.5)};
  // Speed 3 (no truncation to speak of) and 0.5 (truncated Gaussian, clipped uniform).
  for (double speed : {3.0, 0.5}) {
    const vt::Measurement m = measured(2.0, {1.0, 2.0}, 0.7, speed, 0.15);
    for (const auto& s : speeds) {
      for (const auto& h : headings) {
        for (bool turn : {true, false}) {
          vt::PredictionOptions po;
          po.speed = s;
          po.heading = h;
          po.use_turn_rate = turn;
          for (double tau : {0.0, 0.5, 4.0, 15.0}) {
            const Eigen::Vector2d closed = vt::expected_position(m, 2.0 + tau, po);
            const Eigen::Vector2d quad = vt::expected_position_by_quadrature(m, 2.0 + tau, po, 64);
            EXPECT_LE((closed - quad).norm(), 1e-9 * (1.0 + tau))
                << "speed " << vt::to_string(s.kind) << ", heading " << vt::to_string(h.kind)
                << ", turn " << turn << ", v " << speed << ", tau " << tau;
          }
        }
      }
    }
  }
}

TEST(TargetExpected, PointMassIsTheDubinsCar) {
  const vt::Measurement m = measured(0.0, {25.0, 25.0}, 0.4, 3.0, 0.2);
  vt::PredictionOptions po;
  po.use_turn_rate = false;
  for (double t : {0.0, 1.0, 7.0}) {
    const Eigen::Vector2d straight =
        m.state.position + 3.0 * t * Eigen::Vector2d(std::cos(0.4), std::sin(0.4));
    EXPECT_LE((vt::expected_position(m, t, po) - straight).norm(), 1e-12);
  }
  // With the turn rate, the point-mass prediction is the true arc of a target in that state.
  po.use_turn_rate = true;
  vt::MotionOptions o;
  o.initial = m.state;
  const vt::TargetMotion truth(o, 20.0, 1);
  for (double t : {1.0, 7.0, 19.0})
    EXPECT_LE((vt::expected_position(m, t, po) - truth.at(t).position).norm(), 1e-12);
}

TEST(TargetExpected, GaussianHeadingShrinksTheDisplacement) {
  const vt::Measurement m = measured(1.0, {3.0, 4.0}, -0.9, 2.0, 0.1);
  for (bool turn : {false, true}) {
    vt::PredictionOptions point, gauss;
    point.use_turn_rate = gauss.use_turn_rate = turn;
    gauss.heading = spread(vt::Spread::Kind::kGaussian, 0.5);
    for (double t : {2.0, 10.0}) {
      const Eigen::Vector2d d0 = vt::expected_position(m, t, point) - m.state.position;
      const Eigen::Vector2d d1 = vt::expected_position(m, t, gauss) - m.state.position;
      EXPECT_LE((d1 - std::exp(-0.125) * d0).norm(), 1e-12);
    }
  }
  // The truncated-normal speed mean: σ √(2/π) at a measured speed of 0.
  const vt::Measurement still = measured(0.0, {0.0, 0.0}, 0.0, 0.0, 0.0);
  vt::PredictionOptions po;
  po.speed = spread(vt::Spread::Kind::kGaussian, 1.5);
  EXPECT_NEAR(vt::expected_position(still, 2.0, po).x(), 2.0 * 1.5 * std::sqrt(2.0 / kPi), 1e-12);
  // The clipped uniform speed: uniform on [0, 0.5 + 1] has mean 0.75.
  po.speed = spread(vt::Spread::Kind::kUniform, 1.0);
  const vt::Measurement slow = measured(0.0, {0.0, 0.0}, 0.0, 0.5, 0.0);
  EXPECT_NEAR(vt::expected_position(slow, 2.0, po).x(), 1.5, 1e-12);
}

TEST(TargetExpected, CorrelatedGaussianMatchesTheUntruncatedClosedForm) {
  // Far from speed 0 the truncation is negligible and, with z1 = ρ z2 + √(1−ρ²) w,
  // E[θ1 e^{iθ2}] = e^{iψ} e^{−σ2²/2} (v + i ρ σ1 σ2).
  const double v = 10.0, s1 = 0.5, s2 = 0.4, rho = 0.6, psi = 0.3;
  for (double omega : {0.0, 0.25}) {
    const vt::Measurement m = measured(0.0, {5.0, -5.0}, psi, v, omega);
    vt::PredictionOptions po;
    po.speed = spread(vt::Spread::Kind::kGaussian, s1);
    po.heading = spread(vt::Spread::Kind::kGaussian, s2);
    po.correlation = rho;
    po.quadrature_nodes = 48;
    const Eigen::Vector2d M =
        std::exp(-0.5 * s2 * s2) * cmul({std::cos(psi), std::sin(psi)}, {v, rho * s1 * s2});
    for (double t : {1.0, 6.0}) {
      const Eigen::Vector2d expected = m.state.position + cmul(M, arc_integral(omega, t));
      EXPECT_LE((vt::expected_position(m, t, po) - expected).norm(), 1e-9 * t);
      EXPECT_LE((vt::expected_position_by_quadrature(m, t, po, 96) - expected).norm(), 1e-9 * t);
    }
    // A strong correlation and a truncated speed: the default-node expectation agrees with a
    // fine tensor quadrature.
    vt::PredictionOptions strong = po;
    strong.correlation = -0.95;
    strong.quadrature_nodes = 32;
    strong.heading.width = 1.2;
    const vt::Measurement slow = measured(0.0, {5.0, -5.0}, psi, 0.4, omega);
    for (double t : {1.0, 6.0}) {
      EXPECT_LE((vt::expected_position(slow, t, strong) -
                 vt::expected_position_by_quadrature(slow, t, strong, 192))
                    .norm(),
                1e-10 * t);
    }
    // Correlation → 0 joins the independent closed form.
    po.correlation = 1e-12;
    vt::PredictionOptions indep = po;
    indep.correlation = 0.0;
    EXPECT_LE((vt::expected_position(m, 6.0, po) - vt::expected_position(m, 6.0, indep)).norm(),
              1e-9);
  }
}

// ---- prediction --------------------------------------------------------------------------------

TEST(TargetPredict, CurveIsWithinItsBoundOfTheExpectedPosition) {
  using K = vt::Spread::Kind;
  struct Case {
    vt::Spread speed, heading;
    double correlation;
    double turn_rate;
  };
  const std::vector<Case> cases{
      {spread(K::kPoint, 0), spread(K::kPoint, 0), 0.0, 0.3},
      {spread(K::kGaussian, 0.5), spread(K::kUniform, 0.4), 0.0, -0.6},
      {spread(K::kUniform, 1.0), spread(K::kGaussian, 0.2), 0.0, 0.05},
      {spread(K::kGaussian, 0.5), spread(K::kGaussian, 0.3), -0.4, 0.2},
  };
  for (const auto& c : cases) {
    const vt::Measurement m = measured(3.0, {10.0, 20.0}, 1.0, 4.0, c.turn_rate);
    vt::PredictionOptions po;
    po.speed = c.speed;
    po.heading = c.heading;
    po.correlation = c.correlation;
    po.max_degree = 20;
    for (double tol : {1e-3, 1e-7}) {
      po.tolerance = tol;
      const vt::Prediction p = vt::predict(m, 4.0, 14.0, po);
      EXPECT_EQ(p.curve.t0(), 4.0);
      EXPECT_EQ(p.curve.tf(), 14.0);
      EXPECT_LE(p.error_bound, tol);
      double err = 0.0;
      for (int j = 0; j <= 200; ++j) {
        const double t = 4.0 + 10.0 * j / 200.0;
        err = std::max(err, (p.curve(t) - vt::expected_position(m, t, po)).norm());
      }
      EXPECT_LE(err, p.error_bound + kEval)
          << vt::to_string(c.speed.kind) << "/" << vt::to_string(c.heading.kind) << " tol " << tol;
    }
  }
}

TEST(TargetPredict, AffineWithoutTurnRateAndHonestWhenTheDegreeIsTooLow) {
  const vt::Measurement m = measured(0.0, {0.0, 0.0}, 0.5, 3.0, 0.4);
  vt::PredictionOptions po;
  po.use_turn_rate = false;
  po.speed = spread(vt::Spread::Kind::kGaussian, 0.5);
  po.heading = spread(vt::Spread::Kind::kGaussian, 0.5);
  for (double rho : {0.0, 0.5}) {  // affine for any density when the heading does not turn
    po.correlation = rho;
    const vt::Prediction p = vt::predict(m, 0.0, 30.0, po);
    EXPECT_EQ(p.curve.degree(), 1);
    EXPECT_EQ(p.error_bound, 0.0);
    EXPECT_LE((p.curve(17.0) - vt::expected_position(m, 17.0, po)).norm(), kEval);
  }
  // Two full turns at degree ≤ 4 cannot reach 1e-3: the best curve with its larger bound.
  po.use_turn_rate = true;
  po.correlation = 0.0;
  po.max_degree = 4;
  const vt::Prediction p = vt::predict(m, 0.0, 4 * kPi / 0.4, po);
  EXPECT_GT(p.error_bound, po.tolerance);
  EXPECT_LE(p.curve.degree(), 4);
  double err = 0.0;
  for (int j = 0; j <= 400; ++j) {
    const double t = p.curve.t0() + p.curve.duration() * j / 400.0;
    err = std::max(err, (p.curve(t) - vt::expected_position(m, t, po)).norm());
  }
  EXPECT_LE(err, p.error_bound + kEval);
}

TEST(TargetPredict, RejectsBadIntervalsAndMeasurements) {
  const vt::Measurement m = measured(5.0, {0.0, 0.0}, 0.0, 3.0, 0.1);
  const vt::PredictionOptions po;
  EXPECT_THROW((void)vt::predict(m, 4.0, 10.0, po), std::invalid_argument);
  EXPECT_THROW((void)vt::predict(m, 6.0, 6.0, po), std::invalid_argument);
  EXPECT_THROW((void)vt::predict(m, 6.0, std::nan(""), po), std::invalid_argument);
  EXPECT_THROW((void)vt::expected_position(m, 4.0, po), std::invalid_argument);
  try {
    (void)vt::predict(m, 4.0, 10.0, po);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("[4, 10]"), std::string::npos) << e.what();
  }
  vt::Measurement bad = m;
  bad.state.speed = -1.0;
  EXPECT_THROW((void)vt::predict(bad, 6.0, 7.0, po), std::invalid_argument);
  vt::PredictionOptions invalid;
  invalid.tolerance = -1.0;
  EXPECT_THROW((void)vt::predict(m, 6.0, 7.0, invalid), std::invalid_argument);
}

// ---- validation --------------------------------------------------------------------------------

TEST(TargetValidate, MessagesNameTheKeyAndTheValue) {
  const auto contains = [](const std::optional<std::string>& why, const std::string& text) {
    return why && why->find(text) != std::string::npos;
  };
  EXPECT_FALSE(vt::MotionOptions{}.validate());
  EXPECT_FALSE(vt::MeasurementOptions{}.validate());
  EXPECT_FALSE(vt::PredictionOptions{}.validate());
  EXPECT_FALSE(scenario().validate());

  vt::MotionOptions o = scenario();
  o.commands[2].speed = -1.0;
  EXPECT_TRUE(contains(o.validate(), "target.commands[2].speed = -1 m/s"))
      << message_of(o.validate());
  o = scenario();
  o.commands[4].time = -3.0;
  EXPECT_TRUE(contains(o.validate(), "target.commands[4].t = -3")) << message_of(o.validate());
  o = scenario();
  o.initial.time = 1.0;
  EXPECT_TRUE(contains(o.validate(), "target.initial.time = 1 s must be 0"));
  o = scenario();
  o.initial.speed = -2.0;
  EXPECT_TRUE(contains(o.validate(), "target.initial.speed = -2"));
  o = scenario();
  o.random.stop_probability = 2.0;
  EXPECT_TRUE(contains(o.validate(), "target.random.stop_probability = 2 must lie in [0, 1]"));
  o.random.stop_probability = 0.0;
  o.random.speed_max = -1.0;
  EXPECT_TRUE(contains(o.validate("mission.target."), "mission.target.random.speed_max = -1"));
  try {
    vt::TargetMotion motion(o, 10.0, 1);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("target.random.speed_max = -1"), std::string::npos);
  }
  EXPECT_THROW({ const vt::TargetMotion bad(scenario(), -1.0, 1); }, std::invalid_argument);

  vt::MeasurementOptions mo;
  mo.period = -1.0;
  EXPECT_TRUE(contains(mo.validate(), "target.measurement.period = -1 s must be finite and > 0"));
  mo.period = 1.0;
  mo.latency = std::nan("");
  EXPECT_TRUE(contains(mo.validate(), "target.measurement.latency = nan"))
      << message_of(mo.validate());

  vt::PredictionOptions po;
  po.speed = spread(vt::Spread::Kind::kGaussian, 0.0);
  EXPECT_TRUE(contains(po.validate(), "target.prediction.speed.width = 0 m/s must be > 0"));
  po = {};
  po.heading = spread(vt::Spread::Kind::kUniform, -0.1);
  EXPECT_TRUE(contains(po.validate(), "target.prediction.heading.width = -0.1 rad"));
  po = {};
  po.speed = spread(vt::Spread::Kind::kUniform, 1.0);
  po.heading = spread(vt::Spread::Kind::kGaussian, 0.1);
  po.correlation = 0.5;
  EXPECT_TRUE(contains(po.validate(), "target.prediction.correlation = 0.5 must be 0 unless"));
  po.speed = spread(vt::Spread::Kind::kGaussian, 1.0);
  EXPECT_FALSE(po.validate());
  po.correlation = 1.0;
  EXPECT_TRUE(contains(po.validate(), "target.prediction.correlation = 1 must lie in (-1, 1)"));
  po = {};
  po.tolerance = 0.0;
  EXPECT_TRUE(contains(po.validate(), "target.prediction.tolerance = 0 m"));
  po = {};
  po.max_degree = 0;
  EXPECT_TRUE(contains(po.validate(), "target.prediction.max_degree = 0 must lie in [1, 30]"));
  po.max_degree = 31;
  EXPECT_TRUE(contains(po.validate(), "target.prediction.max_degree = 31"));
  po = {};
  po.quadrature_nodes = 3;
  EXPECT_TRUE(
      contains(po.validate(), "target.prediction.quadrature_nodes = 3 must lie in [4, 256]"));
}

TEST(TargetValidate, SpreadKindNames) {
  EXPECT_STREQ(vt::to_string(vt::Spread::Kind::kPoint), "point");
  EXPECT_STREQ(vt::to_string(vt::Spread::Kind::kGaussian), "gaussian");
  EXPECT_STREQ(vt::to_string(vt::Spread::Kind::kUniform), "uniform");
}
