// The replay page: the mission's data as compact JSON, spliced with the embedded web files into
// web/replay/replay.html's template.
#include "vigil/replay/replay.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "../io/internal.hpp"  // kind_name: the names mission.json uses
#include "assets.hpp"

namespace vigil::replay {

namespace {

using Json = nlohmann::ordered_json;
using io::detail::kind_name;

constexpr const char* kSchema = "vigil.replay/1";
/// Upper bound on the samples of one series: keeps a mistyped period from building a huge page.
constexpr double kMaxSamples = 1e6;

/// A double as JSON; non-finite values as the strings of mission.json ("inf", "-inf", "nan").
Json number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

/// v rounded to a multiple of `step`. When 1/step is an integer r the result is round(v·r)/r,
/// the double nearest to the decimal, so that it prints as "12.34", not "12.340000000000002".
double rounded(double v, double step) {
  const double r = 1.0 / step;
  if (std::abs(r - std::round(r)) < 1e-9 * r) return std::round(v * std::round(r)) / std::round(r);
  return std::round(v / step) * step;
}

/// Times k·period, k = 0, 1, …, up to `duration`, which is appended when the steps miss it (k/r
/// when 1/period is an integer r, so that the times print as 0.1, 0.2, 0.3).
std::vector<double> sample_times(double duration, double period) {
  std::vector<double> times;
  const double r = 1.0 / period;
  const bool whole = std::abs(r - std::round(r)) < 1e-9 * r;
  for (long k = 0;; ++k) {
    const double t =
        whole ? static_cast<double>(k) / std::round(r) : static_cast<double>(k) * period;
    if (t > duration + 1e-9 * std::max(1.0, duration)) break;
    times.push_back(std::min(t, duration));
  }
  if (times.back() < duration) times.push_back(duration);
  return times;
}

/// Control points at full precision: the page evaluates the same polynomial as the library.
Json points_json(const bernstein::Curve2d& c) {
  Json cps = Json::array();
  const auto& cp = c.control_points();
  for (Eigen::Index k = 0; k < cp.cols(); ++k) cps.push_back(Json::array({cp(0, k), cp(1, k)}));
  return cps;
}

Json piece_json(const mission::Piece& p) {
  Json j = Json::object();
  j["kind"] = kind_name(p.kind);
  j["intended"] = kind_name(p.intended);
  j["slot"] = p.slot;
  j["t0"] = p.trajectory.t0();
  j["tf"] = p.trajectory.tf();
  j["planned_at"] = p.planned_at;
  j["flown_from"] = p.flown_from;
  j["flown_to"] = p.flown_to;
  j["replan"] = p.replan;
  j["status"] = planner::to_string(p.status);
  j["certified"] = p.certificate.holds;
  j["cp"] = points_json(p.trajectory);
  Json pred = Json::object();
  pred["t0"] = p.prediction.t0();
  pred["tf"] = p.prediction.tf();
  pred["cp"] = points_json(p.prediction);
  j["prediction"] = std::move(pred);
  return j;
}

/// The metrics that do not depend on the wall clock (the page is deterministic).
Json metrics_json(const mission::Metrics& m) {
  Json j = Json::object();
  j["coverage"] = number(m.coverage);
  j["view_fraction"] = number(m.view_fraction);
  j["los_error_mean"] = number(m.los_error_mean);
  j["los_error_p95"] = number(m.los_error_p95);
  j["los_error_max"] = number(m.los_error_max);
  j["min_speed"] = number(m.min_speed);
  j["max_speed"] = number(m.max_speed);
  j["max_turn_rate"] = number(m.max_turn_rate);
  j["min_separation"] = number(m.min_separation);
  j["min_target_distance"] = number(m.min_target_distance);
  j["all_certified"] = m.all_certified;
  j["plans"] = m.plans;
  j["replans"] = m.replans;
  j["fallbacks"] = m.fallbacks;
  return j;
}

Json data(const mission::MissionResult& result, const target::TargetMotion& motion,
          const ReplayOptions& o) {
  const mission::Scenario& s = result.scenario;
  Json j = Json::object();
  j["schema"] = kSchema;
  j["title"] = o.title.empty() ? "vigil replay — " + s.name : o.title;
  j["name"] = s.name;
  j["seed"] = s.seed;
  j["duration"] = s.duration;
  j["history_period"] = o.history_period;

  Json limits = Json::object();
  limits["speed_min"] = s.limits.speed_min;
  limits["speed_max"] = s.limits.speed_max;
  limits["turn_rate_max"] = s.limits.turn_rate_max;
  limits["separation_min"] = s.limits.separation_min;
  j["limits"] = std::move(limits);
  j["camera_half_angle"] = s.camera_half_angle;
  const mission::MonitoringOptions& mo = s.monitoring;
  Json mon = Json::object();
  mon["first_start"] = mo.first_start;
  mon["window"] = mo.window;
  mon["outer_radius"] = mo.outer_radius;
  mon["no_fly_radius"] = mo.no_fly_radius;
  mon["monitoring_speed"] = mo.monitoring_speed;
  mon["replan_threshold"] = mo.replan_threshold;
  j["monitoring"] = std::move(mon);

  // The hand-off schedule (Eq. 2): slot k and its owner.
  const int m = static_cast<int>(s.uavs.size());
  const mission::Schedule schedule(m, mo.first_start, mo.window, s.duration);
  Json windows = Json::array();
  for (int k = 0; k < schedule.slots(); ++k)
    windows.push_back(Json::array(
        {schedule.slot_start(k), std::min(schedule.slot_end(k), s.duration), schedule.owner(k)}));
  j["windows"] = std::move(windows);

  Json uavs = Json::array();
  for (std::size_t i = 0; i < result.uavs.size(); ++i) {
    Json u = Json::object();
    u["id"] = static_cast<int>(i);
    Json pieces = Json::array();
    for (const auto& p : result.uavs[i]) pieces.push_back(piece_json(p));
    u["pieces"] = std::move(pieces);
    uavs.push_back(std::move(u));
  }
  j["uavs"] = std::move(uavs);

  // The true target, rows [t, x, y, heading] (s, m, m, rad; heading not wrapped, so that it
  // interpolates linearly).
  const double res = o.position_resolution;
  Json samples = Json::array();
  for (const double t : sample_times(s.duration, o.target_period)) {
    const target::TargetState st = motion.at(t);
    samples.push_back(Json::array({rounded(t, 1e-6), rounded(st.position.x(), res),
                                   rounded(st.position.y(), res), rounded(st.heading, res / 10)}));
  }
  Json tgt = Json::object();
  tgt["period"] = o.target_period;
  tgt["samples"] = std::move(samples);
  j["target"] = std::move(tgt);
  j["metrics"] = metrics_json(result.metrics);
  return j;
}

/// JSON text safe inside a <script> element: '<' only occurs in strings, where \u003c is the
/// same character, so no "</script>" or "<!--" can end or confuse the element.
std::string script_safe(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    if (c == '<')
      out += "\\u003c";
    else
      out += c;
  }
  return out;
}

std::string html_escaped(std::string_view text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

/// Text safe inside an HTML comment (which "--" would end early in old parsers).
std::string comment_safe(std::string_view text) {
  std::string out(text);
  for (std::size_t at = out.find("--"); at != std::string::npos; at = out.find("--", at))
    out.replace(at, 2, "- -");
  return out;
}

/// Replaces the one `<!--@name@-->` marker of the template.
void splice(std::string& page, std::string_view name, std::string_view content) {
  const std::string marker = "<!--@" + std::string(name) + "@-->";
  const std::size_t at = page.find(marker);
  if (at == std::string::npos || page.find(marker, at + 1) != std::string::npos)
    throw std::logic_error("replay template: marker " + marker + " must occur exactly once");
  page.replace(at, marker.size(), content);
}

}  // namespace

std::optional<std::string> ReplayOptions::validate(double duration) const {
  const auto period_problem = [duration](const char* key, double v) -> std::optional<std::string> {
    if (!std::isfinite(v) || !(v > 0.0))
      return std::string(key) + ": " + bernstein::detail::format_number(v) + " s must be > 0";
    if (std::isfinite(duration) && duration / v > kMaxSamples)
      return std::string(key) + ": " + bernstein::detail::format_number(v) + " s gives more than " +
             "10^6 samples over the " + bernstein::detail::format_number(duration) +
             " s mission (must be >= duration / 10^6)";
    return std::nullopt;
  };
  if (auto why = period_problem("target_period", target_period)) return why;
  if (auto why = period_problem("history_period", history_period)) return why;
  if (!std::isfinite(position_resolution) || !(position_resolution > 0.0))
    return "position_resolution: " + bernstein::detail::format_number(position_resolution) +
           " m must be > 0";
  return std::nullopt;
}

std::string data_json(const mission::MissionResult& result, const target::TargetMotion& motion,
                      const ReplayOptions& options) {
  if (auto why = options.validate(result.scenario.duration)) throw std::invalid_argument(*why);
  return data(result, motion, options).dump();
}

std::string html(const mission::MissionResult& result, const target::TargetMotion& motion,
                 const ReplayOptions& options) {
  const std::string json = data_json(result, motion, options);
  const std::string title =
      options.title.empty() ? "vigil replay — " + result.scenario.name : options.title;
  std::string page(assets::page_html());
  splice(page, "TITLE", html_escaped(title));
  splice(page, "LICENCE",
         "<!-- The time histories are drawn by uPlot, embedded below under its licence:\n\n" +
             comment_safe(assets::uplot_licence()) + "-->");
  splice(page, "UPLOT_CSS", assets::uplot_css());
  splice(page, "PAGE_CSS", assets::page_css());
  splice(page, "DATA", script_safe(json));
  splice(page, "UPLOT_JS", assets::uplot_js());
  splice(page, "PAGE_JS", assets::page_js());
  return page;
}

}  // namespace vigil::replay
