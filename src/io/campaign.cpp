// Campaign JSON lines ("vigil.campaign/1", docs/campaign.md): one mission per line.
#include <cstdio>
#include <map>

#include "internal.hpp"

namespace vigil::io {

namespace {

using detail::Json;
using detail::number;

constexpr const char* kSchema = "vigil.campaign/1";

std::string hex(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

Json by_cause_json(const std::map<std::string, int>& by_cause) {
  Json j = Json::object();
  for (const auto& [cause, n] : by_cause) j[cause] = n;
  return j;
}

/// Typed access to one parsed line, naming the key in every message.
class LineReader {
 public:
  explicit LineReader(std::string origin) : origin_(std::move(origin)) {}
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InputError(origin_ + ": " + key + ": " + what);
  }
  const nlohmann::json& field(const nlohmann::json& obj, const std::string& path,
                              const char* key) const {
    const std::string full = path.empty() ? std::string(key) : path + "." + key;
    if (!obj.is_object()) fail(path.empty() ? "line" : path, "expected an object");
    const auto it = obj.find(key);
    if (it == obj.end()) fail(full, "missing");
    return *it;
  }
  double num(const nlohmann::json& obj, const std::string& path, const char* key) const {
    const auto& j = field(obj, path, key);
    if (j.is_number()) return j.get<double>();
    if (j.is_string()) {
      const auto& s = j.get_ref<const std::string&>();
      if (s == "inf") return std::numeric_limits<double>::infinity();
      if (s == "-inf") return -std::numeric_limits<double>::infinity();
      if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
    }
    fail(path + "." + key, "expected a number");
  }
  long long integer(const nlohmann::json& obj, const std::string& path, const char* key) const {
    const auto& j = field(obj, path, key);
    if (j.is_number_integer()) return j.get<long long>();
    fail(path + "." + key, "expected an integer");
  }
  int small(const nlohmann::json& obj, const std::string& path, const char* key) const {
    const long long v = integer(obj, path, key);
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
      fail(path + "." + key, "out of range");
    return static_cast<int>(v);
  }
  bool boolean(const nlohmann::json& obj, const std::string& path, const char* key) const {
    const auto& j = field(obj, path, key);
    if (j.is_boolean()) return j.get<bool>();
    fail(path + "." + key, "expected true or false");
  }
  std::string text(const nlohmann::json& obj, const std::string& path, const char* key) const {
    const auto& j = field(obj, path, key);
    if (j.is_string()) return j.get<std::string>();
    fail(path + "." + key, "expected a string");
  }

 private:
  std::string origin_;
};

}  // namespace

std::uint64_t scenario_fingerprint(const mission::Scenario& scenario) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const unsigned char c : scenario_json(scenario)) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

std::string campaign_line(const mission::CampaignRecord& r, std::uint64_t fingerprint) {
  Json j = Json::object();
  j["schema"] = kSchema;
  j["seed"] = r.seed;
  j["fingerprint"] = hex(fingerprint);
  j["outcome"] = r.outcome;
  j["message"] = r.message;
  Json sc = Json::object();
  sc["uavs"] = r.uavs;
  sc["speed_min"] = number(r.speed_min);
  sc["speed_max"] = number(r.speed_max);
  sc["turn_rate_max"] = number(r.turn_rate_max);
  sc["separation_min"] = number(r.separation_min);
  sc["window"] = number(r.window);
  sc["random_target"] = r.random_target;
  sc["random_speed_max"] = number(r.random_speed_max);
  sc["random_turn_rate_max"] = number(r.random_turn_rate_max);
  sc["position_noise"] = number(r.position_noise);
  j["scenario"] = std::move(sc);
  if (r.outcome == "flown") {
    const auto& m = r.metrics;
    Json mj = Json::object();
    mj["coverage"] = number(m.coverage);
    mj["view_fraction"] = number(m.view_fraction);
    mj["min_speed"] = number(m.min_speed);
    mj["max_speed"] = number(m.max_speed);
    mj["max_turn_rate"] = number(m.max_turn_rate);
    mj["min_separation"] = number(m.min_separation);
    mj["min_target_distance"] = number(m.min_target_distance);
    mj["violations"] = m.violations;
    mj["all_certified"] = m.all_certified;
    mj["plans"] = m.plans;
    mj["replans"] = m.replans;
    mj["fallbacks"] = m.fallbacks;
    mj["solves"] = m.solves;
    mj["wall_time"] = number(m.wall_time);
    j["metrics"] = std::move(mj);
    Json g = Json::object();
    g["speed_min"] = number(r.margins.speed_min);
    g["speed_max"] = number(r.margins.speed_max);
    g["turn_rate"] = number(r.margins.turn_rate);
    g["separation"] = number(r.margins.separation);
    g["target_distance"] = number(r.margins.target_distance);
    j["margins"] = std::move(g);
    Json f = Json::object();
    f["flight_safe"] = r.fallbacks.flight_safe;
    f["flight_no_safe_plan"] = r.fallbacks.flight_no_safe_plan;
    f["monitoring_safe"] = r.fallbacks.monitoring_safe;
    f["monitoring_no_safe_plan"] = r.fallbacks.monitoring_no_safe_plan;
    f["previous_kept"] = r.fallbacks.previous_kept;
    f["by_cause"] = by_cause_json(r.fallbacks.by_cause);
    j["fallbacks"] = std::move(f);
    Json gaps = Json::array();
    for (const auto& x : r.gaps) {
      Json e = Json::object();
      e["slot"] = x.slot;
      e["uav"] = x.uav;
      e["from"] = number(x.from);
      e["to"] = number(x.to);
      e["missed"] = number(x.missed);
      e["stage"] = x.stage;
      e["fallback"] = x.fallback;
      e["cause"] = x.cause;
      e["blocked"] = x.blocked;
      e["planned_at"] = number(x.planned_at);
      e["target_speed"] = number(x.target_speed);
      e["target_turn_rate"] = number(x.target_turn_rate);
      e["reason"] = x.reason;
      gaps.push_back(std::move(e));
    }
    j["gaps"] = std::move(gaps);
    const auto& d = r.dense;
    Json dj = Json::object();
    dj["samples"] = d.samples;
    dj["violations"] = d.violations;
    dj["uncertified"] = d.uncertified;
    dj["min_speed"] = number(d.min_speed);
    dj["max_speed"] = number(d.max_speed);
    dj["max_turn_rate"] = number(d.max_turn_rate);
    dj["min_separation"] = number(d.min_separation);
    dj["min_no_fly_margin"] = number(d.min_no_fly_margin);
    dj["failures"] = d.failures;
    j["dense"] = std::move(dj);
  }
  return j.dump();
}

mission::CampaignRecord parse_campaign_line(const std::string& line, const std::string& origin,
                                            std::uint64_t* fingerprint) {
  const LineReader r(origin);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(line);
  } catch (const nlohmann::json::exception& e) {
    // parse_error, and out_of_range for a number beyond a double (406: "number overflow").
    std::string what = e.what();
    if (const auto at = what.find("] "); at != std::string::npos) what = what.substr(at + 2);
    throw InputError(origin + ": not a campaign line (not valid JSON: " + what + ")");
  }
  if (!j.is_object()) throw InputError(origin + ": not a campaign line (not a JSON object)");
  if (r.text(j, "", "schema") != kSchema)
    r.fail("schema", "expected \"" + std::string(kSchema) + "\"");
  mission::CampaignRecord c;
  const auto& seed = r.field(j, "", "seed");
  if (!seed.is_number_unsigned() && !(seed.is_number_integer() && seed.get<long long>() >= 0))
    r.fail("seed", "expected an integer >= 0");
  c.seed = seed.get<std::uint64_t>();
  const std::string fp = r.text(j, "", "fingerprint");
  if (fingerprint) {
    if (fp.size() != 16 || fp.find_first_not_of("0123456789abcdef") != std::string::npos)
      r.fail("fingerprint", "expected 16 hexadecimal digits");
    *fingerprint = std::stoull(fp, nullptr, 16);
  }
  c.outcome = r.text(j, "", "outcome");
  if (c.outcome != "flown" && c.outcome != "rejected" && c.outcome != "failed")
    r.fail("outcome", "expected flown, rejected or failed, got '" + c.outcome + "'");
  c.message = r.text(j, "", "message");
  const auto& sc = r.field(j, "", "scenario");
  c.uavs = r.small(sc, "scenario", "uavs");
  c.speed_min = r.num(sc, "scenario", "speed_min");
  c.speed_max = r.num(sc, "scenario", "speed_max");
  c.turn_rate_max = r.num(sc, "scenario", "turn_rate_max");
  c.separation_min = r.num(sc, "scenario", "separation_min");
  c.window = r.num(sc, "scenario", "window");
  c.random_target = r.boolean(sc, "scenario", "random_target");
  c.random_speed_max = r.num(sc, "scenario", "random_speed_max");
  c.random_turn_rate_max = r.num(sc, "scenario", "random_turn_rate_max");
  c.position_noise = r.num(sc, "scenario", "position_noise");
  if (c.outcome != "flown") return c;
  const auto& mj = r.field(j, "", "metrics");
  auto& m = c.metrics;
  m.coverage = r.num(mj, "metrics", "coverage");
  m.view_fraction = r.num(mj, "metrics", "view_fraction");
  m.min_speed = r.num(mj, "metrics", "min_speed");
  m.max_speed = r.num(mj, "metrics", "max_speed");
  m.max_turn_rate = r.num(mj, "metrics", "max_turn_rate");
  m.min_separation = r.num(mj, "metrics", "min_separation");
  m.min_target_distance = r.num(mj, "metrics", "min_target_distance");
  m.violations = r.small(mj, "metrics", "violations");
  m.all_certified = r.boolean(mj, "metrics", "all_certified");
  m.plans = r.small(mj, "metrics", "plans");
  m.replans = r.small(mj, "metrics", "replans");
  m.fallbacks = r.small(mj, "metrics", "fallbacks");
  m.solves = r.small(mj, "metrics", "solves");
  m.wall_time = r.num(mj, "metrics", "wall_time");
  const auto& g = r.field(j, "", "margins");
  c.margins = {r.num(g, "margins", "speed_min"), r.num(g, "margins", "speed_max"),
               r.num(g, "margins", "turn_rate"), r.num(g, "margins", "separation"),
               r.num(g, "margins", "target_distance")};
  const auto& f = r.field(j, "", "fallbacks");
  c.fallbacks.flight_safe = r.small(f, "fallbacks", "flight_safe");
  c.fallbacks.flight_no_safe_plan = r.small(f, "fallbacks", "flight_no_safe_plan");
  c.fallbacks.monitoring_safe = r.small(f, "fallbacks", "monitoring_safe");
  c.fallbacks.monitoring_no_safe_plan = r.small(f, "fallbacks", "monitoring_no_safe_plan");
  c.fallbacks.previous_kept = r.small(f, "fallbacks", "previous_kept");
  if (f.is_object() && f.contains("by_cause")) {  // absent from files of earlier versions
    const auto& b = f["by_cause"];
    if (!b.is_object()) r.fail("fallbacks.by_cause", "expected an object");
    for (const auto& [cause, n] : b.items())
      c.fallbacks.by_cause[cause] = r.small(b, "fallbacks.by_cause", cause.c_str());
  }
  const auto& gaps = r.field(j, "", "gaps");
  if (!gaps.is_array()) r.fail("gaps", "expected an array");
  for (std::size_t k = 0; k < gaps.size(); ++k) {
    const std::string p = "gaps[" + std::to_string(k) + "]";
    const auto& e = gaps[k];
    mission::CoverageGap x;
    x.slot = r.small(e, p, "slot");
    x.uav = r.small(e, p, "uav");
    x.from = r.num(e, p, "from");
    x.to = r.num(e, p, "to");
    x.missed = r.num(e, p, "missed");
    x.stage = r.text(e, p, "stage");
    x.fallback = r.text(e, p, "fallback");
    x.cause = r.text(e, p, "cause");
    if (e.is_object() && e.contains("blocked")) x.blocked = r.text(e, p, "blocked");
    x.planned_at = r.num(e, p, "planned_at");
    x.target_speed = r.num(e, p, "target_speed");
    x.target_turn_rate = r.num(e, p, "target_turn_rate");
    x.reason = r.text(e, p, "reason");
    c.gaps.push_back(std::move(x));
  }
  const auto& dj = r.field(j, "", "dense");
  auto& d = c.dense;
  d.samples = r.integer(dj, "dense", "samples");
  d.violations = r.small(dj, "dense", "violations");
  d.uncertified = r.small(dj, "dense", "uncertified");
  d.min_speed = r.num(dj, "dense", "min_speed");
  d.max_speed = r.num(dj, "dense", "max_speed");
  d.max_turn_rate = r.num(dj, "dense", "max_turn_rate");
  d.min_separation = r.num(dj, "dense", "min_separation");
  d.min_no_fly_margin = r.num(dj, "dense", "min_no_fly_margin");
  const auto& fl = r.field(dj, "dense", "failures");
  if (!fl.is_array()) r.fail("dense.failures", "expected an array");
  for (const auto& x : fl) {
    if (!x.is_string()) r.fail("dense.failures", "expected strings");
    d.failures.push_back(x.get<std::string>());
  }
  return c;
}

std::string campaign_summary_json(const mission::CampaignSummary& s) {
  Json j = Json::object();
  j["schema"] = "vigil.campaign-summary/1";
  j["missions"] = s.missions;
  j["flown"] = s.flown;
  j["rejected"] = s.rejected;
  j["failed"] = s.failed;
  j["full_coverage"] = s.full_coverage;
  j["with_gaps"] = s.with_gaps;
  j["unexplained"] = s.unexplained;
  Json causes = Json::object();
  for (const auto& [cause, n] : s.gaps_by_cause) causes[cause] = n;
  j["gaps_by_cause"] = std::move(causes);
  Json f = Json::object();
  f["flight_safe"] = s.fallbacks.flight_safe;
  f["flight_no_safe_plan"] = s.fallbacks.flight_no_safe_plan;
  f["monitoring_safe"] = s.fallbacks.monitoring_safe;
  f["monitoring_no_safe_plan"] = s.fallbacks.monitoring_no_safe_plan;
  f["previous_kept"] = s.fallbacks.previous_kept;
  f["by_cause"] = by_cause_json(s.fallbacks.by_cause);
  j["fallbacks"] = std::move(f);
  j["dense_samples"] = s.dense_samples;
  j["dense_violations"] = s.dense_violations;
  j["uncertified_pieces"] = s.uncertified_pieces;
  Json worst = Json::object();
  for (const auto& w : s.worst) {
    Json list = Json::array();
    for (const auto& [v, seed] : w.cases)
      list.push_back(Json{{"value", number(v)}, {"seed", seed}});
    worst[w.what] = std::move(list);
  }
  j["worst"] = std::move(worst);
  const auto pairs = [](const std::vector<std::pair<std::uint64_t, std::string>>& v) {
    Json a = Json::array();
    for (const auto& [seed, msg] : v) a.push_back(Json{{"seed", seed}, {"message", msg}});
    return a;
  };
  j["rejections"] = pairs(s.rejections);
  j["failures"] = pairs(s.failures);
  return detail::to_text(j) + "\n";
}

}  // namespace vigil::io
