// mission.json ("vigil.mission/1", docs/mission-schema.md): written with ordered keys and
// shortest round-trip doubles, so the same mission always gives the same bytes.
#include <cmath>
#include <limits>

#include "internal.hpp"

namespace vigil::io {

namespace {

using detail::Json;
using detail::number;
using mission::Curve2d;

constexpr const char* kSchema = "vigil.mission/1";

Json control_points_json(const Curve2d& c) {
  Json cps = Json::array();
  const auto& cp = c.control_points();
  for (Eigen::Index k = 0; k < cp.cols(); ++k)
    cps.push_back(Json::array({number(cp(0, k)), number(cp(1, k))}));
  return cps;
}

Json certificate_json(const problems::Certificate& c) {
  Json j = Json::object();
  j["holds"] = c.holds;
  Json checks = Json::array();
  for (const auto& ch : c.checks) {
    Json e = Json::object();
    e["kind"] = problems::to_string(ch.kind);
    e["other"] = ch.other;
    e["verdict"] = bernstein::to_string(ch.verdict);
    e["worst"] = number(ch.worst);
    e["limit"] = number(ch.limit);
    e["margin"] = number(ch.margin);
    e["time"] = number(ch.time);
    e["note"] = ch.note;
    checks.push_back(std::move(e));
  }
  j["checks"] = std::move(checks);
  return j;
}

Json piece_json(const mission::Piece& p) {
  Json j = Json::object();
  j["kind"] = detail::kind_name(p.kind);
  j["intended"] = detail::kind_name(p.intended);
  j["slot"] = p.slot;
  j["t0"] = number(p.t0);
  j["tf"] = number(p.tf);
  j["flown_from"] = number(p.flown_from);
  j["flown_to"] = number(p.flown_to);
  j["control_points"] = control_points_json(p.trajectory);
  j["planned_at"] = number(p.planned_at);
  j["status"] = planner::to_string(p.status);
  j["certificate"] = certificate_json(p.certificate);
  j["entry_angle"] = number(p.entry_angle);
  j["replan"] = p.replan;
  j["message"] = p.message;
  Json blocked = Json::array();
  for (const auto k : p.blocked_by) blocked.push_back(problems::to_string(k));
  j["blocked_by"] = std::move(blocked);
  j["start_violated"] = p.start_violated;
  Json pred = Json::object();
  pred["t0"] = number(p.prediction.t0());
  pred["tf"] = number(p.prediction.tf());
  pred["control_points"] = control_points_json(p.prediction);
  pred["error_bound"] = number(p.prediction_error);
  j["prediction"] = std::move(pred);
  return j;
}

Json summary_json(const mission::Summary& s) {
  Json j = Json::object();
  j["min"] = number(s.min);
  j["median"] = number(s.median);
  j["p90"] = number(s.p90);
  j["max"] = number(s.max);
  return j;
}

Json metrics_json(const mission::Metrics& m) {
  Json j = Json::object();
  j["coverage"] = number(m.coverage);
  j["view_fraction"] = number(m.view_fraction);
  j["los_error_mean"] = number(m.los_error_mean);
  j["los_error_rms"] = number(m.los_error_rms);
  j["los_error_p95"] = number(m.los_error_p95);
  j["los_error_max"] = number(m.los_error_max);
  j["min_speed"] = number(m.min_speed);
  j["max_speed"] = number(m.max_speed);
  j["max_turn_rate"] = number(m.max_turn_rate);
  j["min_separation"] = number(m.min_separation);
  j["min_target_distance"] = number(m.min_target_distance);
  j["violations"] = m.violations;
  j["all_certified"] = m.all_certified;
  j["plans"] = m.plans;
  j["replans"] = m.replans;
  j["fallbacks"] = m.fallbacks;
  j["conflicts"] = m.conflicts;
  j["unresolved_conflicts"] = m.unresolved_conflicts;
  j["solves"] = m.solves;
  j["solve_time"] = summary_json(m.solve_time);
  j["planning_wall_time"] = number(m.planning_wall_time);
  j["wall_time"] = number(m.wall_time);
  return j;
}

// ---- reading -----------------------------------------------------------------------------------

/// Typed access to the parsed document, naming the JSON path in every message.
class Reader {
 public:
  explicit Reader(std::string origin) : origin_(std::move(origin)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw InputError(origin_ + ": " + path + ": " + what);
  }

  static std::string describe(const nlohmann::json& j) {
    if (j.is_string()) {
      std::string s = j.get<std::string>();
      if (s.size() > 40) s = s.substr(0, 37) + "...";
      return "the string '" + s + "'";
    }
    if (j.is_array()) return "an array of " + std::to_string(j.size());
    if (j.is_object()) return "an object";
    if (j.is_null()) return "null";
    return j.dump();
  }

  const nlohmann::json& field(const nlohmann::json& obj, const std::string& path,
                              const char* key) const {
    if (!obj.is_object()) fail(path, "expected an object, got " + describe(obj));
    const auto it = obj.find(key);
    if (it == obj.end()) fail(join(path, key), "missing required key '" + std::string(key) + "'");
    return *it;
  }
  static std::string join(const std::string& path, const char* key) {
    return path.empty() ? std::string(key) : path + "." + key;
  }
  static std::string at(const std::string& path, std::size_t i) {
    return path + "[" + std::to_string(i) + "]";
  }

  double number(const nlohmann::json& j, const std::string& path) const {
    if (j.is_number()) return j.get<double>();
    if (j.is_string()) {
      const auto& s = j.get_ref<const std::string&>();
      if (s == "inf") return std::numeric_limits<double>::infinity();
      if (s == "-inf") return -std::numeric_limits<double>::infinity();
      if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
    }
    fail(path, "expected a number (or \"inf\", \"-inf\", \"nan\"), got " + describe(j));
  }
  double finite(const nlohmann::json& j, const std::string& path) const {
    const double v = number(j, path);
    if (!std::isfinite(v)) fail(path, "expected a finite number, got " + describe(j));
    return v;
  }
  int integer(const nlohmann::json& j, const std::string& path) const {
    if (j.is_number_integer()) {
      const auto v = j.get<long long>();
      if (v >= std::numeric_limits<int>::min() && v <= std::numeric_limits<int>::max())
        return static_cast<int>(v);
    }
    fail(path, "expected an integer, got " + describe(j));
  }
  bool boolean(const nlohmann::json& j, const std::string& path) const {
    if (j.is_boolean()) return j.get<bool>();
    fail(path, "expected true or false, got " + describe(j));
  }
  const std::string& text(const nlohmann::json& j, const std::string& path) const {
    if (j.is_string()) return j.get_ref<const std::string&>();
    fail(path, "expected a string, got " + describe(j));
  }
  const nlohmann::json& array(const nlohmann::json& j, const std::string& path) const {
    if (!j.is_array()) fail(path, "expected an array, got " + describe(j));
    return j;
  }

  double number(const nlohmann::json& obj, const std::string& path, const char* key) const {
    return number(field(obj, path, key), join(path, key));
  }
  double finite(const nlohmann::json& obj, const std::string& path, const char* key) const {
    return finite(field(obj, path, key), join(path, key));
  }
  int integer(const nlohmann::json& obj, const std::string& path, const char* key) const {
    return integer(field(obj, path, key), join(path, key));
  }
  bool boolean(const nlohmann::json& obj, const std::string& path, const char* key) const {
    return boolean(field(obj, path, key), join(path, key));
  }

  template <typename Enum, typename Parse>
  Enum name(const nlohmann::json& obj, const std::string& path, const char* key, Parse parse,
            const char* what) const {
    const std::string& s = text(field(obj, path, key), join(path, key));
    if (auto e = parse(s)) return *e;
    fail(join(path, key), "unknown " + std::string(what) + " '" + s + "'");
  }

  Curve2d curve(const nlohmann::json& obj, const std::string& path) const {
    const double t0 = finite(obj, path, "t0"), tf = finite(obj, path, "tf");
    const std::string cpath = join(path, "control_points");
    const auto& cps = array(field(obj, path, "control_points"), cpath);
    if (cps.empty()) fail(cpath, "expected at least one control point, got none");
    Curve2d::ControlPoints cp(2, static_cast<Eigen::Index>(cps.size()));
    for (std::size_t k = 0; k < cps.size(); ++k) {
      const auto& p = cps[k];
      if (!p.is_array() || p.size() != 2)
        fail(at(cpath, k), "expected a point [x, y], got " + describe(p));
      cp(0, static_cast<Eigen::Index>(k)) = finite(p[0], at(cpath, k) + "[0]");
      cp(1, static_cast<Eigen::Index>(k)) = finite(p[1], at(cpath, k) + "[1]");
    }
    if (!(tf > t0))
      fail(path, "the interval [t0, tf] = [" + detail::num(t0) + ", " + detail::num(tf) +
                     "] must have tf > t0");
    return Curve2d(std::move(cp), t0, tf);
  }

  problems::Certificate certificate(const nlohmann::json& obj, const std::string& path) const {
    problems::Certificate c;
    c.holds = boolean(obj, path, "holds");
    const std::string cpath = join(path, "checks");
    const auto& checks = array(field(obj, path, "checks"), cpath);
    for (std::size_t i = 0; i < checks.size(); ++i) {
      const std::string p = at(cpath, i);
      const auto& e = checks[i];
      problems::Check ch;
      ch.kind =
          name<problems::ConstraintKind>(e, p, "kind", detail::parse_constraint, "constraint kind");
      ch.other = integer(e, p, "other");
      ch.verdict = name<bernstein::Verdict>(e, p, "verdict", detail::parse_verdict, "verdict");
      ch.worst = number(e, p, "worst");
      ch.limit = number(e, p, "limit");
      ch.margin = number(e, p, "margin");
      ch.time = number(e, p, "time");
      if (e.contains("note")) ch.note = text(e["note"], join(p, "note"));
      c.checks.push_back(std::move(ch));
    }
    return c;
  }

  mission::Piece piece(const nlohmann::json& e, const std::string& p) const {
    mission::Piece piece;
    piece.kind = name<mission::PieceKind>(e, p, "kind", detail::parse_kind, "piece kind");
    piece.intended = name<mission::PieceKind>(e, p, "intended", detail::parse_kind, "piece kind");
    piece.slot = integer(e, p, "slot");
    piece.trajectory = curve(e, p);
    piece.t0 = piece.trajectory.t0();
    piece.tf = piece.trajectory.tf();
    piece.flown_from = finite(e, p, "flown_from");
    piece.flown_to = finite(e, p, "flown_to");
    piece.planned_at = finite(e, p, "planned_at");
    piece.status =
        name<planner::PlanStatus>(e, p, "status", detail::parse_plan_status, "plan status");
    piece.certificate = certificate(field(e, p, "certificate"), join(p, "certificate"));
    piece.entry_angle = finite(e, p, "entry_angle");
    piece.replan = boolean(e, p, "replan");
    // The planner's account (absent from files written before it was recorded).
    if (e.contains("message")) piece.message = text(e["message"], join(p, "message"));
    if (e.contains("blocked_by")) {
      const std::string bp = join(p, "blocked_by");
      const auto& blocked = array(e["blocked_by"], bp);
      for (std::size_t k = 0; k < blocked.size(); ++k) {
        const std::string& s = text(blocked[k], at(bp, k));
        const auto kind = detail::parse_constraint(s);
        if (!kind) fail(at(bp, k), "unknown constraint kind '" + s + "'");
        piece.blocked_by.push_back(*kind);
      }
    }
    if (e.contains("start_violated"))
      piece.start_violated = boolean(e["start_violated"], join(p, "start_violated"));
    const std::string pp = join(p, "prediction");
    const auto& pred = field(e, p, "prediction");
    piece.prediction = curve(pred, pp);
    piece.prediction_error = number(pred, pp, "error_bound");
    return piece;
  }

  mission::Metrics metrics(const nlohmann::json& m, const std::string& p) const {
    mission::Metrics x;
    x.coverage = number(m, p, "coverage");
    x.view_fraction = number(m, p, "view_fraction");
    x.los_error_mean = number(m, p, "los_error_mean");
    x.los_error_rms = number(m, p, "los_error_rms");
    x.los_error_p95 = number(m, p, "los_error_p95");
    x.los_error_max = number(m, p, "los_error_max");
    x.min_speed = number(m, p, "min_speed");
    x.max_speed = number(m, p, "max_speed");
    x.max_turn_rate = number(m, p, "max_turn_rate");
    x.min_separation = number(m, p, "min_separation");
    x.min_target_distance = number(m, p, "min_target_distance");
    x.violations = integer(m, p, "violations");
    x.all_certified = boolean(m, p, "all_certified");
    x.plans = integer(m, p, "plans");
    x.replans = integer(m, p, "replans");
    x.fallbacks = integer(m, p, "fallbacks");
    // Absent in files written before the fault injection existed: none then.
    if (m.contains("conflicts")) x.conflicts = integer(m, p, "conflicts");
    if (m.contains("unresolved_conflicts"))
      x.unresolved_conflicts = integer(m, p, "unresolved_conflicts");
    x.solves = integer(m, p, "solves");
    const std::string sp = join(p, "solve_time");
    const auto& st = field(m, p, "solve_time");
    x.solve_time = {number(st, sp, "min"), number(st, sp, "median"), number(st, sp, "p90"),
                    number(st, sp, "max")};
    x.planning_wall_time = number(m, p, "planning_wall_time");
    x.wall_time = number(m, p, "wall_time");
    return x;
  }

  const std::string& origin() const { return origin_; }

 private:
  std::string origin_;
};

}  // namespace

std::string mission_json(const mission::MissionResult& result, double truth_period) {
  const mission::Scenario& s = result.scenario;
  Json j = Json::object();
  j["schema"] = kSchema;
  j["scenario"] = detail::scenario_to_json(s);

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

  Json target = Json::object();
  Json truth = Json::array();
  const target::TargetMotion motion(s.target, s.duration, s.seed);
  for (const double t : detail::sample_times(s.duration, truth_period)) {
    const target::TargetState st = motion.at(t);
    truth.push_back(Json::array({number(t), number(st.position.x()), number(st.position.y()),
                                 number(st.heading), number(st.speed)}));
  }
  target["truth"] = std::move(truth);
  Json measurements = Json::array();
  for (const auto& m : result.measurements) {
    measurements.push_back(
        Json::array({number(m.state.time), number(m.available), number(m.state.position.x()),
                     number(m.state.position.y()), number(m.state.heading), number(m.state.speed),
                     number(m.state.turn_rate)}));
  }
  target["measurements"] = std::move(measurements);
  j["target"] = std::move(target);

  Json solves = Json::array();
  for (const auto& e : result.solves) {
    Json x = Json::object();
    x["uav"] = e.uav;
    x["kind"] = detail::kind_name(e.kind);
    x["t"] = number(e.time);
    x["wall_time_s"] = number(e.wall_time);
    x["iterations"] = e.iterations;
    x["status"] = solver::to_string(e.status);
    x["certified"] = e.certified;
    x["backend"] = detail::backend_name(e.backend);
    x["fallback"] = e.fallback;
    solves.push_back(std::move(x));
  }
  j["solves"] = std::move(solves);
  j["metrics"] = metrics_json(result.metrics);
  return detail::to_text(j);
}

mission::MissionResult parse_mission(const std::string& text, const std::string& origin) {
  const Reader r(origin);
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // parse_error, and out_of_range for a number beyond a double (406: "number overflow").
    // e.what() reads "[json.exception.parse_error.101] parse error at line 3, column 5: …".
    std::string what = e.what();
    if (const auto at = what.find("] "); at != std::string::npos) what = what.substr(at + 2);
    throw InputError(origin + ": not valid JSON: " + what);
  }
  if (!doc.is_object()) r.fail("document", "expected an object, got " + Reader::describe(doc));
  const auto& schema = r.text(r.field(doc, "", "schema"), "schema");
  if (schema != kSchema)
    r.fail("schema", "expected \"" + std::string(kSchema) + "\", got \"" + schema + "\"");

  mission::MissionResult result;
  // The scenario object is parsed by the scenario reader (JSON is YAML): same keys, same checks.
  result.scenario = detail::parse_scenario(r.field(doc, "", "scenario").dump(),
                                           detail::Source{origin, "scenario.", false});

  const auto& uavs = r.array(r.field(doc, "", "uavs"), "uavs");
  if (uavs.size() != result.scenario.uavs.size())
    r.fail("uavs", "expected " + std::to_string(result.scenario.uavs.size()) +
                       " UAVs (as in scenario.uav.initial), got " + std::to_string(uavs.size()));
  for (std::size_t i = 0; i < uavs.size(); ++i) {
    const std::string up = Reader::at("uavs", i);
    const int id = r.integer(uavs[i], up, "id");
    if (id != static_cast<int>(i))
      r.fail(Reader::join(up, "id"), "expected " + std::to_string(i) + ", got " +
                                         std::to_string(id) + " (UAVs are listed in id order)");
    const std::string pp = Reader::join(up, "pieces");
    const auto& pieces = r.array(r.field(uavs[i], up, "pieces"), pp);
    std::vector<mission::Piece> list;
    list.reserve(pieces.size());
    for (std::size_t k = 0; k < pieces.size(); ++k)
      list.push_back(r.piece(pieces[k], Reader::at(pp, k)));
    result.uavs.push_back(std::move(list));
  }

  const auto& target = r.field(doc, "", "target");
  r.array(r.field(target, "target", "truth"), "target.truth");
  const auto& ms = r.array(r.field(target, "target", "measurements"), "target.measurements");
  for (std::size_t k = 0; k < ms.size(); ++k) {
    const std::string p = Reader::at("target.measurements", k);
    const auto& row = ms[k];
    if (!row.is_array() || row.size() != 7)
      r.fail(p, "expected [t, available, x, y, heading, speed, turn_rate], got " +
                    Reader::describe(row));
    target::Measurement m;
    m.state.time = r.finite(row[0], p + "[0]");
    m.available = r.finite(row[1], p + "[1]");
    m.state.position = {r.finite(row[2], p + "[2]"), r.finite(row[3], p + "[3]")};
    m.state.heading = r.finite(row[4], p + "[4]");
    m.state.speed = r.finite(row[5], p + "[5]");
    m.state.turn_rate = r.finite(row[6], p + "[6]");
    result.measurements.push_back(m);
  }

  const auto& solves = r.array(r.field(doc, "", "solves"), "solves");
  for (std::size_t k = 0; k < solves.size(); ++k) {
    const std::string p = Reader::at("solves", k);
    const auto& e = solves[k];
    mission::SolveEntry s;
    s.uav = r.integer(e, p, "uav");
    if (s.uav < 0 || s.uav >= static_cast<int>(result.uavs.size()))
      r.fail(Reader::join(p, "uav"), "expected a UAV id in [0, " +
                                         std::to_string(result.uavs.size() - 1) + "], got " +
                                         std::to_string(s.uav));
    s.kind = r.name<mission::PieceKind>(e, p, "kind", detail::parse_kind, "piece kind");
    s.time = r.finite(e, p, "t");
    s.wall_time = r.finite(e, p, "wall_time_s");
    s.iterations = r.integer(e, p, "iterations");
    s.status = r.name<solver::Status>(e, p, "status", detail::parse_solver_status, "solver status");
    s.certified = r.boolean(e, p, "certified");
    s.backend = r.name<planner::Backend>(e, p, "backend", detail::parse_backend, "back end");
    s.fallback = r.boolean(e, p, "fallback");
    result.solves.push_back(s);
  }

  result.metrics = r.metrics(r.field(doc, "", "metrics"), "metrics");
  return result;
}

}  // namespace vigil::io
