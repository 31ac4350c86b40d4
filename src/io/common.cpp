#include <cmath>

#include "internal.hpp"

namespace vigil::io::detail {

namespace {

/// The enumerator whose name (by `name`) is s, among `all`.
template <typename Enum, std::size_t N, typename Name>
std::optional<Enum> find_named(std::string_view s, const Enum (&all)[N], Name name) {
  for (const Enum e : all)
    if (s == name(e)) return e;
  return std::nullopt;
}

}  // namespace

const char* kind_name(mission::PieceKind k) {
  switch (k) {
    case mission::PieceKind::kFlight:
      return "flight";
    case mission::PieceKind::kMonitoring:
      return "monitoring";
    case mission::PieceKind::kFallback:
      return "fallback";
  }
  return "unknown";
}

std::optional<mission::PieceKind> parse_kind(std::string_view s) {
  using mission::PieceKind;
  static constexpr PieceKind kAll[] = {PieceKind::kFlight, PieceKind::kMonitoring,
                                       PieceKind::kFallback};
  return find_named(s, kAll, kind_name);
}

const char* spread_name(target::Spread::Kind k) {
  switch (k) {
    case target::Spread::Kind::kPoint:
      return "point";
    case target::Spread::Kind::kGaussian:
      return "gaussian";
    case target::Spread::Kind::kUniform:
      return "uniform";
  }
  return "unknown";
}

std::optional<target::Spread::Kind> parse_spread(std::string_view s) {
  using K = target::Spread::Kind;
  static constexpr K kAll[] = {K::kPoint, K::kGaussian, K::kUniform};
  return find_named(s, kAll, spread_name);
}

const char* backend_name(planner::Backend b) {
  switch (b) {
    case planner::Backend::kDenseInteriorPoint:
      return "interior-point";
    case planner::Backend::kNloptSlsqp:
      return "slsqp";
  }
  return "unknown";
}

std::optional<planner::Backend> parse_backend(std::string_view s) {
  using planner::Backend;
  static constexpr Backend kAll[] = {Backend::kDenseInteriorPoint, Backend::kNloptSlsqp};
  if (auto b = find_named(s, kAll, backend_name)) return b;
  return find_named(s, kAll, [](Backend b) { return planner::to_string(b); });
}

std::optional<planner::PlanStatus> parse_plan_status(std::string_view s) {
  using planner::PlanStatus;
  static constexpr PlanStatus kAll[] = {PlanStatus::kSuccess, PlanStatus::kFallbackPrevious,
                                        PlanStatus::kFallbackSafe, PlanStatus::kNoSafePlan,
                                        PlanStatus::kInvalidInput};
  return find_named(s, kAll, [](PlanStatus p) { return planner::to_string(p); });
}

std::optional<solver::Status> parse_solver_status(std::string_view s) {
  using solver::Status;
  static constexpr Status kAll[] = {Status::kConverged,        Status::kMaxIterations,
                                    Status::kTimeLimit,        Status::kLocallyInfeasible,
                                    Status::kInfeasibleResult, Status::kNumericalFailure,
                                    Status::kEvaluationError,  Status::kInvalidProblem,
                                    Status::kInvalidOptions,   Status::kBackendUnavailable};
  return find_named(s, kAll, [](Status x) { return solver::to_string(x); });
}

std::optional<problems::ConstraintKind> parse_constraint(std::string_view s) {
  for (int k = 0; k < problems::kConstraintKinds; ++k) {
    const auto kind = static_cast<problems::ConstraintKind>(k);
    if (s == problems::to_string(kind)) return kind;
  }
  return std::nullopt;
}

std::optional<bernstein::Verdict> parse_verdict(std::string_view s) {
  using bernstein::Verdict;
  static constexpr Verdict kAll[] = {Verdict::kSatisfied, Verdict::kViolated, Verdict::kUndecided};
  return find_named(s, kAll, [](Verdict v) { return bernstein::to_string(v); });
}

std::string one_of(const std::vector<std::string_view>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? " or " : ", ";
    out += names[i];
  }
  return out;
}

Json number(double v) {
  if (std::isfinite(v)) return Json(v);
  if (std::isnan(v)) return Json("nan");
  return Json(v > 0 ? "inf" : "-inf");
}

namespace {

/// A scalar as JSON text; doubles with std::to_chars (the shortest text that reads back exactly),
/// with ".0" kept on whole numbers so that a double stays a double for the reader.
std::string scalar_text(const Json& j) {
  if (!j.is_number_float()) return j.dump();
  std::string s = num(j.get<double>());
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

bool is_flat(const Json& j) {
  if (!j.is_array() || j.empty()) return false;
  for (const auto& e : j)
    if (e.is_structured()) return false;
  return true;
}

void write_text(const Json& j, int indent, std::string& out) {
  const auto newline = [&out](int n) {
    out += '\n';
    out.append(static_cast<std::size_t>(n), ' ');
  };
  if (j.is_object() && !j.empty()) {
    out += '{';
    bool first = true;
    for (const auto& [key, value] : j.items()) {
      if (!first) out += ',';
      first = false;
      newline(indent + 2);
      out += Json(key).dump();
      out += ": ";
      write_text(value, indent + 2, out);
    }
    newline(indent);
    out += '}';
  } else if (j.is_array() && !j.empty() && !is_flat(j)) {
    out += '[';
    bool first = true;
    for (const auto& e : j) {
      if (!first) out += ',';
      first = false;
      newline(indent + 2);
      write_text(e, indent + 2, out);
    }
    newline(indent);
    out += ']';
  } else if (is_flat(j)) {
    out += '[';
    bool first = true;
    for (const auto& e : j) {
      if (!first) out += ", ";
      first = false;
      out += scalar_text(e);
    }
    out += ']';
  } else {
    out += scalar_text(j);  // scalars, {} and []
  }
}

}  // namespace

std::string to_text(const Json& j) {
  std::string out;
  write_text(j, 0, out);
  out += '\n';
  return out;
}

std::vector<double> sample_times(double duration, double period) {
  std::vector<double> times;
  if (!(period > 0.0) || !std::isfinite(period) || !(duration >= 0.0) || !std::isfinite(duration))
    return times;
  const double rate = std::round(1.0 / period);
  const bool integer_rate = rate >= 1.0 && std::abs(rate * period - 1.0) < 1e-12;
  const double slack = 1e-9 * std::max(1.0, duration);
  for (long k = 0;; ++k) {
    const double t = integer_rate ? static_cast<double>(k) / rate : static_cast<double>(k) * period;
    if (t > duration + slack) break;
    times.push_back(std::min(t, duration));
  }
  if (times.empty() || times.back() < duration - slack) times.push_back(duration);
  return times;
}

}  // namespace vigil::io::detail
