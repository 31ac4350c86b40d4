// One campaign mission: vary, run, audit, re-check densely, explain the coverage gaps.
#include "vigil/mission/campaign.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <stdexcept>

#include "vigil/bernstein/curve.hpp"
#include "vigil/problems/dubins.hpp"

namespace vigil::mission {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 6.283185307179586;
constexpr auto num = &vigil::bernstein::detail::format_number;
/// The share of speed_max × time that the simulator's entry-angle draw deems comfortable
/// (simulator.cpp, kBudget): a hand-off needing more is a tight schedule.
constexpr double kComfort = 0.6;

// ---- an evaluator of its own ------------------------------------------------------------------
// The dense re-check evaluates the curves with its own code (Horner's rule on the scaled
// Bernstein coefficients), not with the kernel whose bounds it re-checks.

/// A 2-D polynomial on [t0, tf] with its first two derivatives, ready for evaluation.
class Sampler {
 public:
  explicit Sampler(const Curve2d& c) : t0_(c.t0()), h_(c.tf() - c.t0()) {
    const auto& cp = c.control_points();
    const int n = static_cast<int>(cp.cols()) - 1;
    std::vector<Eigen::Vector2d> b(static_cast<size_t>(n + 1));
    for (int i = 0; i <= n; ++i) b[static_cast<size_t>(i)] = cp.col(i);
    p_ = scaled(b);
    std::vector<Eigen::Vector2d> d = difference(b, n / h_);
    v_ = scaled(d);
    a_ = scaled(difference(d, (n - 1) / h_));
  }
  Eigen::Vector2d position(double t) const { return eval(p_, t); }
  Eigen::Vector2d velocity(double t) const { return eval(v_, t); }
  Eigen::Vector2d acceleration(double t) const { return eval(a_, t); }

 private:
  static std::vector<Eigen::Vector2d> difference(const std::vector<Eigen::Vector2d>& b, double f) {
    std::vector<Eigen::Vector2d> d;
    for (size_t i = 0; i + 1 < b.size(); ++i) d.push_back(f * (b[i + 1] - b[i]));
    if (d.empty()) d.push_back(Eigen::Vector2d::Zero());
    return d;
  }
  /// b_i · C(n, i).
  static std::vector<Eigen::Vector2d> scaled(std::vector<Eigen::Vector2d> b) {
    const int n = static_cast<int>(b.size()) - 1;
    double binom = 1.0;
    for (int i = 0; i <= n; ++i) {
      b[static_cast<size_t>(i)] *= binom;
      binom = binom * (n - i) / (i + 1);
    }
    return b;
  }
  /// Σ c_i s^i (1 − s)^(n − i) by Horner's rule in s/(1 − s) (s ≤ 1/2) or (1 − s)/s.
  Eigen::Vector2d eval(const std::vector<Eigen::Vector2d>& c, double t) const {
    const int n = static_cast<int>(c.size()) - 1;
    const double s = std::clamp((t - t0_) / h_, 0.0, 1.0);
    Eigen::Vector2d acc;
    double scale = 1.0;
    if (s <= 0.5) {
      const double q = s / (1.0 - s);
      acc = c[static_cast<size_t>(n)];
      for (int i = n - 1; i >= 0; --i) acc = acc * q + c[static_cast<size_t>(i)];
      for (int i = 0; i < n; ++i) scale *= 1.0 - s;
    } else {
      const double q = (1.0 - s) / s;
      acc = c[0];
      for (int i = 1; i <= n; ++i) acc = acc * q + c[static_cast<size_t>(i)];
      for (int i = 0; i < n; ++i) scale *= s;
    }
    return scale * acc;
  }

  double t0_, h_;
  std::vector<Eigen::Vector2d> p_, v_, a_;
};

struct Part {
  size_t index = 0;  // into result.uavs[uav]
  double from = 0.0, to = 0.0;
  Sampler trajectory;
  std::optional<Sampler> prediction;  // when it covers the flown part
  bool certified = false;             // the audit's certificate of this flown part holds
  bool violated = false;
};

bool slack_below(double value, double limit) {
  return value < limit - 1e-9 * std::max(1.0, std::abs(limit));
}

/// The true target's highest speed and |turn rate| over [a, b].
std::pair<double, double> target_extremes(const target::TargetMotion& motion, double a, double b) {
  double v = 0.0, w = 0.0;
  for (const auto& seg : motion.segments()) {
    if (seg.end_time < a || seg.start.time > b) continue;
    v = std::max(v, seg.start.speed);
    if (seg.start.speed > 0.0) w = std::max(w, std::abs(seg.start.turn_rate));
  }
  return {v, w};
}

/// The shortest Dubins path (minimum turn radius speed_min/turn_rate_max, a lower bound on any
/// path the limits allow) from the start of `p` to a hand-off pose on the outer circle around
/// its prediction at tf, over a grid of entry angles, m.
double shortest_handoff(const Scenario& s, const Piece& p) {
  const Eigen::Vector2d x0 = p.trajectory(p.t0);
  const Eigen::Vector2d v0 = p.trajectory.derivative_at(p.t0, 1);
  const double psi0 = std::atan2(v0.y(), v0.x());
  const Eigen::Vector2d e = p.prediction(p.tf);
  const double radius = s.limits.speed_min / s.limits.turn_rate_max;
  double best = kInf;
  constexpr int kAngles = 72;
  for (int k = 0; k < kAngles; ++k) {
    const double alpha = kTwoPi * k / kAngles;
    const Eigen::Vector2d u(std::cos(alpha), std::sin(alpha));
    const auto path =
        problems::shortest_dubins(x0, psi0, e - s.monitoring.outer_radius * u, alpha, radius);
    if (path) best = std::min(best, path->length());
  }
  return best;
}

const char* fallback_name(planner::PlanStatus st) {
  switch (st) {
    case planner::PlanStatus::kFallbackSafe:
      return "fallback_safe";
    case planner::PlanStatus::kNoSafePlan:
      return "no_safe_plan";
    default:
      return "none";
  }
}

struct Cancelled {};

}  // namespace

std::string blocked_text(const Piece& piece) {
  if (piece.blocked_by.empty()) return "no candidate";
  return (piece.start_violated ? "start state violates " : "not certified: ") +
         problems::to_string(piece.blocked_by);
}

std::string fallback_cause(const Piece& piece) {
  return std::string(piece.intended == PieceKind::kFlight ? "flight " : "monitoring ") +
         fallback_name(piece.status) + ": " + blocked_text(piece);
}

std::vector<CoverageGap> coverage_gaps(const MissionResult& r, const target::TargetMotion& motion) {
  const Scenario& s = r.scenario;
  const int m = static_cast<int>(r.uavs.size());
  const Schedule schedule(m, s.monitoring.first_start, s.monitoring.window, s.duration);
  std::vector<CoverageGap> gaps;
  for (int k = 0; k < schedule.slots(); ++k) {
    const double a = schedule.slot_start(k), b = std::min(schedule.slot_end(k), s.duration);
    if (!(b > a)) continue;
    // The union of the certified monitoring parts flown in [a, b].
    std::vector<std::pair<double, double>> parts;
    for (const auto& u : r.uavs)
      for (const Piece& p : u)
        if (p.kind == PieceKind::kMonitoring) {
          const double lo = std::max(p.flown_from, a), hi = std::min(p.flown_to, b);
          if (lo < hi) parts.emplace_back(lo, hi);
        }
    std::sort(parts.begin(), parts.end());
    double covered = 0.0, reach = a;
    for (const auto& [lo, hi] : parts) {
      if (hi > reach) covered += hi - std::max(lo, reach);
      reach = std::max(reach, hi);
    }
    const double missed = (b - a) - covered;
    if (!(missed > 1e-9 * (b - a))) continue;

    CoverageGap g;
    g.slot = k;
    g.uav = schedule.owner(k);
    g.from = a;
    g.to = b;
    g.missed = missed;
    g.fallback = "none";
    g.stage = "none";
    g.cause = "unexplained";
    // The first fallback flown for this window: the flight to it, or its monitoring piece.
    const Piece* failed = nullptr;
    for (const Piece& p : r.uavs[static_cast<size_t>(g.uav)])
      if (p.slot == k && p.kind == PieceKind::kFallback && p.flown_to > p.flown_from) {
        failed = &p;
        break;
      }
    if (failed) {
      g.fallback = fallback_name(failed->status);
      g.stage = failed->intended == PieceKind::kFlight ? "flight" : "monitoring";
      g.planned_at = failed->planned_at;
      std::tie(g.target_speed, g.target_turn_rate) =
          target_extremes(motion, failed->t0, std::max(failed->tf, b));
      const double dt = failed->tf - failed->t0;
      const double reach_m = s.limits.speed_max * dt;
      std::string detail;
      const double need =
          failed->intended == PieceKind::kFlight ? shortest_handoff(s, *failed) : 0.0;
      if (g.target_speed >= s.limits.speed_max) {
        g.cause = "target_outran";
        detail = "the target reached " + num(g.target_speed) + " m/s, not below speed_max " +
                 num(s.limits.speed_max) + " m/s";
      } else if (need > reach_m) {
        g.cause = "out_of_reach";
        detail = "the outer circle around the predicted target needed at least " + num(need) +
                 " m of flight with " + num(dt) + " s left, more than speed_max allows (" +
                 num(reach_m) + " m): the target outran the UAV";
      } else if (need > kComfort * reach_m) {
        g.cause = "tight_schedule";
        detail = "the hand-off needed at least " + num(need) + " m of flight with " + num(dt) +
                 " s left, more than " + std::to_string(static_cast<int>(kComfort * 100)) +
                 " % of what speed_max allows (" + num(reach_m) +
                 " m; speeding up, turning and slowing down to the monitoring speed take the "
                 "rest): too little time between windows";
      } else if (g.target_turn_rate > s.limits.turn_rate_max) {
        g.cause = "target_turned_faster";
        detail = "the target turned at " + num(g.target_turn_rate) +
                 " rad/s, faster than turn_rate_max " + num(s.limits.turn_rate_max) + " rad/s";
      } else {
        g.cause = "no_certified_plan";
        detail = "no certified " +
                 std::string(g.stage == "flight" ? "flight" : "monitoring piece") +
                 " was found (target at most " + num(g.target_speed) + " m/s, " +
                 num(g.target_turn_rate) + " rad/s)";
      }
      g.blocked = blocked_text(*failed);
      detail += "; " + g.blocked;
      if (std::find(failed->blocked_by.begin(), failed->blocked_by.end(),
                    problems::ConstraintKind::kNoFly) != failed->blocked_by.end())
        detail += " (no-fly radius " + num(s.monitoring.no_fly_radius) + " m + " +
                  num(failed->prediction_error) + " m prediction uncertainty)";
      // How the solver runs of the failing plan ended (the attempts before the fallback).
      std::map<std::string, int> ends;
      for (const SolveEntry& e : r.solves)
        if (e.uav == g.uav && e.time == failed->planned_at && !e.fallback)
          ++ends[std::string(solver::to_string(e.status)) + (e.certified ? "" : " uncertified")];
      std::string attempts;
      for (const auto& [what, count] : ends)
        attempts += (attempts.empty() ? "" : ", ") + what + " x" + std::to_string(count);
      g.reason = "slot " + std::to_string(k) + " (UAV " + std::to_string(g.uav) + ", [" + num(a) +
                 ", " + num(b) + "] s): " + num(missed) + " s missed; the " + g.stage +
                 " planned at t = " + num(g.planned_at) + " s fell back (" + g.fallback +
                 "): " + detail + (attempts.empty() ? "" : "; solver runs: " + attempts);
    } else {
      g.reason = "slot " + std::to_string(k) + " (UAV " + std::to_string(g.uav) + ", [" + num(a) +
                 ", " + num(b) + "] s): " + num(missed) +
                 " s missed without a fallback flown for it";
    }
    gaps.push_back(std::move(g));
  }
  return gaps;
}

DenseRecheck dense_recheck(const MissionResult& r, const Audit& audit, double step) {
  if (!(step > 0.0) || !std::isfinite(step))
    throw std::invalid_argument("dense_recheck: step = " + num(step) + " s must be > 0");
  const Scenario& s = r.scenario;
  const problems::Limits& lim = s.limits;
  DenseRecheck d;
  d.min_speed = kInf;
  d.min_separation = kInf;
  d.min_no_fly_margin = kInf;

  std::vector<std::vector<Part>> parts(r.uavs.size());
  for (size_t i = 0; i < r.uavs.size(); ++i)
    for (size_t k = 0; k < r.uavs[i].size(); ++k) {
      const Piece& p = r.uavs[i][k];
      if (!(p.flown_to > p.flown_from)) continue;
      Part part{k, p.flown_from, p.flown_to, Sampler(p.trajectory), std::nullopt, false, false};
      if (p.prediction.degree() >= 0 && p.prediction.t0() <= p.flown_from &&
          p.prediction.tf() >= p.flown_to)
        part.prediction.emplace(p.prediction);
      parts[i].push_back(std::move(part));
    }
  for (const PieceAudit& pa : audit.pieces)
    for (Part& part : parts[static_cast<size_t>(pa.uav)])
      if (part.index == static_cast<size_t>(pa.index)) part.certified = pa.certificate.holds;

  const auto flag = [&](Part& part, size_t uav, const std::string& what, double t) {
    if (!part.certified || part.violated) return;
    part.violated = true;
    if (d.failures.size() < 5)
      d.failures.push_back("UAV " + std::to_string(uav) + " piece " + std::to_string(part.index) +
                           " at t = " + num(t) + " s: " + what);
  };
  // The constraints of one part at one instant.
  const auto check = [&](Part& part, size_t uav, double t) {
    const Piece& p = r.uavs[uav][part.index];
    const Eigen::Vector2d x = part.trajectory.position(t), v = part.trajectory.velocity(t);
    const Eigen::Vector2d acc = part.trajectory.acceleration(t);
    const double speed = v.norm();
    ++d.samples;
    d.min_speed = std::min(d.min_speed, speed);
    d.max_speed = std::max(d.max_speed, speed);
    if (slack_below(speed, lim.speed_min)) flag(part, uav, "speed " + num(speed) + " m/s", t);
    if (slack_below(lim.speed_max, speed)) flag(part, uav, "speed " + num(speed) + " m/s", t);
    if (speed > 0.0) {
      const double w = std::abs(v.x() * acc.y() - v.y() * acc.x()) / (speed * speed);
      d.max_turn_rate = std::max(d.max_turn_rate, w);
      if (slack_below(lim.turn_rate_max, w)) flag(part, uav, "turn rate " + num(w) + " rad/s", t);
    }
    if (!part.prediction) return;
    const Eigen::Vector2d los = part.prediction->position(t) - x;
    if (s.monitoring.no_fly_radius > 0.0) {
      const double radius = s.monitoring.no_fly_radius + p.prediction_error;
      d.min_no_fly_margin = std::min(d.min_no_fly_margin, los.norm() - radius);
      if (slack_below(los.norm(), radius))
        flag(part, uav, "distance to the predicted target " + num(los.norm()) + " m", t);
    }
    if (p.kind == PieceKind::kMonitoring && speed > 0.0 && los.norm() > 0.0) {
      const double angle = std::acos(std::clamp(los.dot(v) / (los.norm() * speed), -1.0, 1.0));
      if (slack_below(s.camera_half_angle, angle))
        flag(part, uav, "view angle " + num(angle) + " rad", t);
    }
  };

  // Both ends of every part, then the grid t = k·step over [0, T]: each UAV's constraints and
  // every pair's separation.
  for (size_t i = 0; i < parts.size(); ++i)
    for (Part& part : parts[i]) {
      check(part, i, part.from);
      check(part, i, part.to);
    }
  const double T = s.duration;
  const long long n = static_cast<long long>(std::floor(T / step));
  std::vector<size_t> cursor(parts.size(), 0);
  std::vector<Eigen::Vector2d> pos(parts.size());
  std::vector<Part*> at(parts.size(), nullptr);
  for (long long k = 0; k <= n + 1; ++k) {
    const double t = k <= n ? static_cast<double>(k) * step : T;
    if (k == n + 1 && static_cast<double>(n) * step == T) break;
    for (size_t i = 0; i < parts.size(); ++i) {
      at[i] = nullptr;
      auto& u = parts[i];
      size_t& c = cursor[i];
      while (c < u.size() && u[c].to < t) ++c;
      if (c >= u.size() || u[c].from > t) continue;
      at[i] = &u[c];
      check(u[c], i, t);
      pos[i] = u[c].trajectory.position(t);
    }
    for (size_t i = 0; i < parts.size(); ++i)
      for (size_t j = i + 1; j < parts.size(); ++j) {
        if (!at[i] || !at[j]) continue;
        const double dist = (pos[i] - pos[j]).norm();
        d.min_separation = std::min(d.min_separation, dist);
        if (slack_below(dist, lim.separation_min)) {
          // The audit certifies the separation of a pair in the lower-numbered UAV's part (each
          // pair once): that is the certificate a violation contradicts.
          flag(*at[i], i, "separation from UAV " + std::to_string(j) + " " + num(dist) + " m", t);
        }
      }
  }
  for (const auto& u : parts)
    for (const Part& part : u) {
      if (!part.certified) ++d.uncertified;
      if (part.violated) ++d.violations;
    }
  if (d.min_speed == kInf) d.min_speed = 0.0;
  return d;
}

std::optional<CampaignRecord> run_campaign_mission(const Scenario& base, std::uint64_t seed,
                                                   double dense_step,
                                                   const std::function<bool()>& cancel) {
  CampaignRecord rec;
  rec.seed = seed;
  const Scenario s = vary(base, seed);
  rec.uavs = static_cast<int>(s.uavs.size());
  rec.speed_min = s.limits.speed_min;
  rec.speed_max = s.limits.speed_max;
  rec.turn_rate_max = s.limits.turn_rate_max;
  rec.separation_min = s.limits.separation_min;
  rec.window = s.monitoring.window;
  rec.random_target = s.target.random.enabled;
  rec.random_turn_rate_max = s.target.random.enabled ? s.target.random.turn_rate_max : 0.0;
  rec.random_speed_max = s.target.random.enabled ? s.target.random.speed_max : 0.0;
  rec.position_noise = s.measurement.position_noise;
  if (auto why = s.validate()) {
    rec.outcome = "rejected";
    rec.message = *why;
    return rec;
  }
  try {
    const auto progress = [&cancel](const Progress&) {
      if (cancel && cancel()) throw Cancelled{};
    };
    const MissionResult r = run_mission(s, progress);
    const target::TargetMotion motion(s.target, s.duration, s.seed);
    const Audit a = audit(r, motion);
    rec.metrics = r.metrics;
    const Metrics& m = r.metrics;
    rec.margins = {m.min_speed - s.limits.speed_min, s.limits.speed_max - m.max_speed,
                   s.limits.turn_rate_max - m.max_turn_rate,
                   m.min_separation - s.limits.separation_min,
                   m.min_target_distance - s.monitoring.no_fly_radius};
    for (const auto& u : r.uavs)
      for (const Piece& p : u) {
        if (p.status == planner::PlanStatus::kFallbackPrevious) ++rec.fallbacks.previous_kept;
        if (p.kind != PieceKind::kFallback) continue;
        const bool flight = p.intended == PieceKind::kFlight;
        const bool safe = p.status == planner::PlanStatus::kFallbackSafe;
        (flight ? (safe ? rec.fallbacks.flight_safe : rec.fallbacks.flight_no_safe_plan)
                : (safe ? rec.fallbacks.monitoring_safe : rec.fallbacks.monitoring_no_safe_plan))++;
        ++rec.fallbacks.by_cause[fallback_cause(p)];
      }
    rec.gaps = coverage_gaps(r, motion);
    rec.dense = dense_recheck(r, a, dense_step);
  } catch (const Cancelled&) {
    return std::nullopt;
  } catch (const std::exception& e) {
    rec.outcome = "failed";
    rec.message = e.what();
  }
  return rec;
}

}  // namespace vigil::mission

namespace vigil::mission {

CampaignSummary summarize(std::vector<CampaignRecord> records, int worst) {
  std::sort(records.begin(), records.end(),
            [](const CampaignRecord& a, const CampaignRecord& b) { return a.seed < b.seed; });
  CampaignSummary s;
  std::map<std::string, long long> causes;
  struct Track {
    const char* what;
    double (*get)(const CampaignRecord&);
  };
  const Track tracks[] = {
      {"speed_min", [](const CampaignRecord& r) { return r.margins.speed_min; }},
      {"speed_max", [](const CampaignRecord& r) { return r.margins.speed_max; }},
      {"turn_rate", [](const CampaignRecord& r) { return r.margins.turn_rate; }},
      {"separation", [](const CampaignRecord& r) { return r.margins.separation; }},
      {"target_distance", [](const CampaignRecord& r) { return r.margins.target_distance; }},
      {"coverage", [](const CampaignRecord& r) { return r.metrics.coverage; }},
  };
  std::vector<std::vector<std::pair<double, std::uint64_t>>> values(std::size(tracks));
  for (const CampaignRecord& r : records) {
    ++s.missions;
    if (r.outcome == "rejected") {
      ++s.rejected;
      if (s.rejections.size() < 5) s.rejections.emplace_back(r.seed, r.message);
      continue;
    }
    if (r.outcome != "flown") {
      ++s.failed;
      if (s.failures.size() < 5) s.failures.emplace_back(r.seed, r.message);
      continue;
    }
    ++s.flown;
    if (r.metrics.coverage >= 1.0 - 1e-12) {
      ++s.full_coverage;
    } else {
      ++s.with_gaps;
      if (r.gaps.empty()) ++s.unexplained;
    }
    for (const CoverageGap& g : r.gaps) {
      ++causes[g.cause];
      if (g.cause == "unexplained") ++s.unexplained;
    }
    s.fallbacks.flight_safe += r.fallbacks.flight_safe;
    s.fallbacks.flight_no_safe_plan += r.fallbacks.flight_no_safe_plan;
    s.fallbacks.monitoring_safe += r.fallbacks.monitoring_safe;
    s.fallbacks.monitoring_no_safe_plan += r.fallbacks.monitoring_no_safe_plan;
    s.fallbacks.previous_kept += r.fallbacks.previous_kept;
    for (const auto& [cause, n] : r.fallbacks.by_cause) s.fallbacks.by_cause[cause] += n;
    s.dense_samples += r.dense.samples;
    s.dense_violations += r.dense.violations;
    s.uncertified_pieces += r.dense.uncertified;
    // The safety margins are certified only where every flown piece certified; a mission that
    // flew an uncertified candidate (counted above) would otherwise show its violation here.
    // Coverage is tracked for every flown mission.
    for (size_t k = 0; k < std::size(tracks); ++k) {
      const bool coverage = k + 1 == std::size(tracks);
      if (coverage || r.metrics.all_certified) values[k].emplace_back(tracks[k].get(r), r.seed);
    }
  }
  s.gaps_by_cause.assign(causes.begin(), causes.end());
  for (size_t k = 0; k < std::size(tracks); ++k) {
    auto& v = values[k];
    const size_t n = std::min(v.size(), static_cast<size_t>(std::max(0, worst)));
    std::partial_sort(v.begin(), v.begin() + static_cast<long>(n), v.end());
    v.resize(n);
    s.worst.push_back({tracks[k].what, std::move(v)});
  }
  return s;
}

}  // namespace vigil::mission
