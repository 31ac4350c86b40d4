// Scenario files: YAML in (yaml-cpp), the resolved scenario out as JSON (nlohmann). The keys are
// listed once, in kLevels; docs/scenario.md describes each.
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "internal.hpp"

namespace vigil::io {

namespace detail {

namespace {

// ---- the keys ----------------------------------------------------------------------------------

/// The keys allowed in one mapping of the scenario file; `path` as in messages, with "[]" for the
/// entries of a list.
struct Level {
  std::string_view path;
  std::vector<std::string_view> keys;
};

const std::vector<Level>& levels() {
  static const std::vector<Level> kLevels = {
      {"",
       {"name", "seed", "duration", "uav", "monitoring", "target", "planner", "metrics",
        "variations", "faults"}},
      {"uav", {"initial", "limits", "camera"}},
      {"uav.initial[]", {"position", "heading", "speed", "turn_rate"}},
      {"uav.limits", {"speed_min", "speed_max", "turn_rate_max", "separation_min"}},
      {"uav.camera", {"half_angle"}},
      {"monitoring",
       {"first_start", "window", "outer_radius", "no_fly_radius", "monitoring_speed",
        "replan_threshold", "min_replan_horizon", "end_clearance", "continuation_horizon"}},
      {"target", {"initial", "commands", "random", "measurement", "prediction"}},
      {"target.initial", {"position", "heading", "speed", "turn_rate"}},
      {"target.commands[]", {"t", "speed", "turn_rate", "heading", "jump"}},
      {"target.random",
       {"enabled", "mean_interval", "speed_min", "speed_max", "turn_rate_max", "stop_probability",
        "start"}},
      {"target.measurement",
       {"period", "position_noise", "heading_noise", "speed_noise", "turn_rate_noise", "latency"}},
      {"target.prediction",
       {"speed", "heading", "correlation", "use_turn_rate", "tolerance", "max_degree",
        "quadrature_nodes"}},
      {"target.prediction.speed", {"kind", "width"}},
      {"target.prediction.heading", {"kind", "width"}},
      {"planner",
       {"degree", "pieces", "end_grading", "clearance_pieces", "backend", "backup_backend",
        "max_attempts", "screening_margin", "solver_tolerance"}},
      {"metrics", {"sample_period"}},
      {"faults[]", {"kind", "from", "to", "uav", "sender", "delay"}},
      {"variations",
       {"uavs", "start_jitter", "heading_jitter", "limits", "monitoring", "target", "random_target",
        "measurement"}},
      {"variations.limits", {"speed_min", "speed_max", "turn_rate_max", "separation_min"}},
      {"variations.monitoring", {"window"}},
      {"variations.target", {"speed", "heading"}},
      {"variations.random_target",
       {"probability", "mean_interval", "speed_max", "turn_rate_max", "stop_probability"}},
      {"variations.measurement",
       {"position_noise", "heading_noise", "speed_noise", "turn_rate_noise", "latency"}},
  };
  return kLevels;
}

const Level& level(std::string_view path) {
  for (const Level& l : levels())
    if (l.path == path) return l;
  throw std::logic_error("io: no key table for '" + std::string(path) + "'");
}

/// Edit distance (insertions, deletions, substitutions, adjacent transpositions), ignoring case.
/// Three rolling rows of the table: O(|a|·|b|) time, O(|b|) memory and three allocations.
int edit_distance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<int> before(m + 1), prev(m + 1), row(m + 1);  // rows i - 2, i - 1 and i
  for (std::size_t j = 0; j <= m; ++j) prev[j] = static_cast<int>(j);
  const auto lower = [](char c) { return std::tolower(static_cast<unsigned char>(c)); };
  for (std::size_t i = 1; i <= n; ++i) {
    row[0] = static_cast<int>(i);
    for (std::size_t j = 1; j <= m; ++j) {
      const int cost = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
      row[j] = std::min({prev[j] + 1, row[j - 1] + 1, prev[j - 1] + cost});
      if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) &&
          lower(a[i - 2]) == lower(b[j - 1]))
        row[j] = std::min(row[j], before[j - 2] + 1);
    }
    std::swap(before, prev);
    std::swap(prev, row);
  }
  return prev[m];
}

/// " (did you mean 'x'?)" for the nearest allowed key, or where the key belongs when it is one of
/// another level's; empty when nothing is close.
std::string suggestion(std::string_view key, const Level& here) {
  // A key is close when at most `close` edits away. The distance is at least the difference of
  // the lengths, so a key much longer or shorter than an allowed one is not compared with it
  // (a long key, e.g. a run of garbage bytes, then costs nothing: the allowed keys are short).
  const int close = std::max<int>(2, static_cast<int>(key.size()) / 3);
  std::string_view best;
  int best_distance = std::numeric_limits<int>::max();
  for (const auto k : here.keys) {
    const std::size_t lo = std::min(key.size(), k.size()), hi = std::max(key.size(), k.size());
    if (hi - lo > static_cast<std::size_t>(close)) continue;
    const int dist = edit_distance(key, k);
    if (dist < best_distance) {
      best_distance = dist;
      best = k;
    }
  }
  if (best_distance <= close) return "; did you mean '" + std::string(best) + "'?";
  for (const Level& l : levels()) {
    if (l.path == here.path) continue;
    for (const auto k : l.keys) {
      if (k == key) {
        std::string where(l.path);
        if (where.ends_with("[]")) where = where.substr(0, where.size() - 2) + " entries";
        return "; '" + std::string(key) + "' belongs under " +
               (where.empty() ? std::string("the top level") : where);
      }
    }
  }
  return "";
}

// ---- reading YAML nodes ------------------------------------------------------------------------

/// `s` cut to 40 characters ("..." after the first 37) for a message.
std::string shortened(std::string s) {
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

/// A short description of a node's value for messages: 'text', a list of 3 items, a mapping.
std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing (null)";
  if (node.IsSequence())
    return "a list of " + std::to_string(node.size()) + (node.size() == 1 ? " item" : " items");
  if (node.IsMap()) return "a mapping";
  return (node.Tag() == "!" ? "the string '" : "'") + shortened(node.Scalar()) + "'";
}

/// Reads one scenario document, remembering where each key was (for the messages of validate()).
class Reader {
 public:
  explicit Reader(const Source& source) : source_(source) {}

  [[noreturn]] void fail(const YAML::Node* at, const std::string& path,
                         const std::string& what) const {
    throw InputError(where(at ? at->Mark() : YAML::Mark::null_mark()) + source_.prefix + path +
                     ": " + what);
  }

  /// "origin:line:column: " (or "origin: " without a usable mark).
  std::string where(const YAML::Mark& mark) const {
    if (!source_.line_numbers || mark.is_null()) return source_.origin + ": ";
    return source_.origin + ":" + std::to_string(mark.line + 1) + ":" +
           std::to_string(mark.column + 1) + ": ";
  }

  /// Remembers where a value is, for validate()'s messages. Only values (scalars, points): a
  /// section's name ("target") is too likely to appear in a message as a plain word.
  void remember(const std::string& path, const YAML::Node& node) {
    if (node.IsMap() || (node.IsSequence() && node.size() > 0 && !node[0].IsScalar())) return;
    marks_.emplace(source_.prefix + path, node.Mark());
  }

  /// The mark of the longest remembered key path that `message` names, if any.
  std::optional<YAML::Mark> mark_named_in(const std::string& message) const {
    std::optional<YAML::Mark> best;
    std::size_t best_length = 0;
    const auto is_key_char = [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '[' ||
             c == ']';
    };
    for (const auto& [path, mark] : marks_) {
      if (path.size() <= best_length || mark.is_null()) continue;
      for (std::size_t at = message.find(path); at != std::string::npos;
           at = message.find(path, at + 1)) {
        const std::size_t end = at + path.size();
        const bool starts = at == 0 || !is_key_char(message[at - 1]);
        const bool ends =
            end == message.size() || !is_key_char(message[end]) ||
            (message[end] == '.' && (end + 1 == message.size() || !is_key_char(message[end + 1])));
        if (starts && ends) {
          best = mark;
          best_length = path.size();
          break;
        }
      }
    }
    return best;
  }

  double number(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar()) fail(&node, path, "expected a number, got " + describe(node));
    if (node.Tag() == "!") fail(&node, path, "expected a number, got " + describe(node));
    const std::string& s = node.Scalar();
    std::string lower(s);
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (lower == ".nan" || lower == ".inf" || lower == "+.inf" || lower == "-.inf" ||
        lower == "nan" || lower == "inf" || lower == "+inf" || lower == "-inf" ||
        lower == "infinity" || lower == "-infinity")
      fail(&node, path, "expected a finite number, got '" + s + "'");
    std::string_view text(s);
    if (text.size() > 1 && text[0] == '+' && text[1] != '-') text.remove_prefix(1);
    double v = 0.0;
    const auto res = std::from_chars(text.data(), text.data() + text.size(), v);
    if (res.ec == std::errc::result_out_of_range)
      fail(&node, path, "expected a finite number, got '" + s + "' (beyond the range of a double)");
    if (text.empty() || res.ec != std::errc() || res.ptr != text.data() + text.size())
      fail(&node, path, "expected a number, got " + describe(node));
    if (!std::isfinite(v)) fail(&node, path, "expected a finite number, got '" + s + "'");
    return v;
  }

  /// A number ≥ 0 where +∞ is meaningful (.inf, inf or "inf" — the JSON writer's spelling).
  double number_or_infinity(const YAML::Node& node, const std::string& path) const {
    if (node.IsScalar()) {
      const std::string& s = node.Scalar();
      if (s == ".inf" || s == "+.inf" || s == ".Inf" || s == ".INF" || s == "inf" || s == "+inf")
        return std::numeric_limits<double>::infinity();
    }
    return number(node, path);
  }

  long long integer(const YAML::Node& node, const std::string& path, long long lo,
                    long long hi) const {
    if (!node.IsScalar() || node.Tag() == "!")
      fail(&node, path, "expected an integer, got " + describe(node));
    std::string_view text(node.Scalar());
    if (text.size() > 1 && text[0] == '+' && text[1] != '-') text.remove_prefix(1);
    long long v = 0;
    const auto res = std::from_chars(text.data(), text.data() + text.size(), v);
    if (text.empty() || res.ec == std::errc::invalid_argument ||
        res.ptr != text.data() + text.size())
      fail(&node, path, "expected an integer, got " + describe(node));
    if (res.ec == std::errc::result_out_of_range || v < lo || v > hi)
      fail(&node, path,
           "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
               "], got '" + node.Scalar() + "'");
    return v;
  }

  std::uint64_t seed(const YAML::Node& node, const std::string& path) const {
    const auto fail_range = [&] {
      fail(&node, path,
           "expected an integer in [0, " +
               std::to_string(std::numeric_limits<std::uint64_t>::max()) + "], got " +
               describe(node));
    };
    if (!node.IsScalar() || node.Tag() == "!") fail_range();
    std::string_view text(node.Scalar());
    if (text.size() > 1 && text[0] == '+' && text[1] != '-') text.remove_prefix(1);
    if (text.empty() || text[0] == '-') fail_range();
    std::uint64_t v = 0;
    const auto res = std::from_chars(text.data(), text.data() + text.size(), v);
    if (res.ec != std::errc() || res.ptr != text.data() + text.size()) fail_range();
    return v;
  }

  bool boolean(const YAML::Node& node, const std::string& path) const {
    if (node.IsScalar() && node.Tag() != "!") {
      const std::string& s = node.Scalar();
      if (s == "true" || s == "True" || s == "TRUE") return true;
      if (s == "false" || s == "False" || s == "FALSE") return false;
    }
    fail(&node, path, "expected true or false, got " + describe(node));
  }

  std::string text(const YAML::Node& node, const std::string& path) const {
    if (!node.IsScalar()) fail(&node, path, "expected a string, got " + describe(node));
    // The scenario's strings go into mission.json, which is UTF-8 (and nlohmann refuses anything
    // else when writing it).
    if (const auto bad = invalid_utf8(node.Scalar()))
      fail(&node, path,
           "expected UTF-8 text, got an invalid byte at offset " + std::to_string(*bad));
    return node.Scalar();
  }

  /// The offset of the first byte that is not part of a valid UTF-8 sequence, if any.
  static std::optional<std::size_t> invalid_utf8(const std::string& s) {
    const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(s[i]); };
    for (std::size_t i = 0; i < s.size();) {
      const unsigned char c = byte(i);
      std::size_t n = 0;
      unsigned min = 0;
      if (c < 0x80) {
        ++i;
        continue;
      } else if ((c & 0xE0) == 0xC0) {
        n = 1, min = 0x80;
      } else if ((c & 0xF0) == 0xE0) {
        n = 2, min = 0x800;
      } else if ((c & 0xF8) == 0xF0) {
        n = 3, min = 0x10000;
      } else {
        return i;
      }
      unsigned cp = c & (0x3F >> n);
      for (std::size_t k = 1; k <= n; ++k) {
        if (i + k >= s.size() || (byte(i + k) & 0xC0) != 0x80) return i;
        cp = (cp << 6) | (byte(i + k) & 0x3F);
      }
      if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return i;
      i += n + 1;
    }
    return std::nullopt;
  }

  Eigen::Vector2d point(const YAML::Node& node, const std::string& path) const {
    if (!node.IsSequence() || node.size() != 2)
      fail(&node, path, "expected a position [x, y] (2 numbers, m), got " + describe(node));
    return {number(node[0], path + "[0]"), number(node[1], path + "[1]")};
  }

 private:
  Source source_;
  std::map<std::string, YAML::Mark> marks_;
};

/// One mapping of the file: its keys checked against the level's table on construction (unknown
/// and duplicate keys are errors), then read by key.
class Mapping {
 public:
  Mapping(Reader& reader, const YAML::Node& node, std::string path, std::string_view table)
      : reader_(reader), node_(node), path_(std::move(path)) {
    const Level& lvl = level(table);
    if (!node.IsMap()) {
      reader_.fail(&node, path_.empty() ? std::string("scenario") : path_,
                   "expected a mapping with keys " + one_of(lvl.keys) + ", got " + describe(node));
    }
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node key = it->first;
      if (!key.IsScalar())
        reader_.fail(&key, path_.empty() ? std::string("scenario") : path_,
                     "expected a key, got " + describe(key));
      const std::string& name = key.Scalar();
      if (std::find(lvl.keys.begin(), lvl.keys.end(), name) == lvl.keys.end()) {
        // A long key (the longest allowed one has 18 characters) is shortened as describe()
        // shortens values, with its length; the line and column say where it is.
        const std::string shown = shortened(name);
        const bool long_key = shown != name;
        reader_.fail(
            &key, child_path(shown),
            "unknown key '" + shown + "'" +
                (long_key ? " (" + std::to_string(name.size()) + " bytes)" : std::string()) +
                "; allowed " +
                (path_.empty() ? std::string("at the top level") : "under " + std::string(path_)) +
                ": " + one_of(lvl.keys) + suggestion(name, lvl));
      }
      for (const auto& [seen, unused] : entries_) {
        if (seen == name) reader_.fail(&key, child_path(name), "key given twice");
      }
      entries_.emplace_back(name, it->second);
      reader_.remember(child_path(name), it->second);
    }
  }

  std::string child_path(std::string_view key) const {
    return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
  }
  const std::string& path() const { return path_; }
  const YAML::Node& node() const { return node_; }

  /// The value of `key`, or nullopt when it is absent.
  std::optional<YAML::Node> get(std::string_view key) const {
    for (const auto& [name, value] : entries_)
      if (name == key) return value;
    return std::nullopt;
  }
  YAML::Node required(std::string_view key) const {
    if (auto v = get(key)) return *v;
    reader_.fail(&node_, child_path(key), "missing required key '" + std::string(key) + "'");
  }

  void read(std::string_view key, double& out) const {
    if (auto v = get(key)) out = reader_.number(*v, child_path(key));
  }
  void read_unbounded(std::string_view key, double& out) const {
    if (auto v = get(key)) out = reader_.number_or_infinity(*v, child_path(key));
  }
  void read(std::string_view key, int& out) const {
    if (auto v = get(key))
      out = static_cast<int>(reader_.integer(*v, child_path(key), std::numeric_limits<int>::min(),
                                             std::numeric_limits<int>::max()));
  }
  void read(std::string_view key, bool& out) const {
    if (auto v = get(key)) out = reader_.boolean(*v, child_path(key));
  }
  void read(std::string_view key, std::optional<double>& out) const {
    if (auto v = get(key)) out = reader_.number(*v, child_path(key));
  }
  void read(std::string_view key, Eigen::Vector2d& out) const {
    if (auto v = get(key)) out = reader_.point(*v, child_path(key));
  }
  /// A range [lo, hi] of a campaign's variations, or one number (lo = hi).
  void read(std::string_view key, std::optional<mission::Range>& out) const {
    const auto v = get(key);
    if (!v) return;
    const std::string path = child_path(key);
    if (v->IsSequence()) {
      if (v->size() != 2)
        reader_.fail(&*v, path,
                     "expected a range [lo, hi] (2 numbers) or one number, got " + describe(*v));
      out = mission::Range{reader_.number((*v)[0], path + "[0]"),
                           reader_.number((*v)[1], path + "[1]")};
      return;
    }
    const double x = reader_.number(*v, path);
    out = mission::Range{x, x};
  }
  double required_number(std::string_view key) const {
    return reader_.number(required(key), child_path(key));
  }

  Reader& reader() const { return reader_; }

 private:
  Reader& reader_;
  YAML::Node node_;
  std::string path_;
  std::vector<std::pair<std::string, YAML::Node>> entries_;
};

target::Spread read_spread(Reader& r, const YAML::Node& node, const std::string& path,
                           const std::string& table, target::Spread spread) {
  static const std::vector<std::string_view> kKinds = {"point", "gaussian", "uniform"};
  if (node.IsScalar()) {  // shorthand: speed: point
    const auto k = parse_spread(node.Scalar());
    if (!k || *k != target::Spread::Kind::kPoint)
      r.fail(&node, path,
             "expected a mapping {kind: " + one_of(kKinds) + ", width: …} or 'point', got " +
                 describe(node));
    spread.kind = *k;
    return spread;
  }
  const Mapping m(r, node, path, table);
  if (auto kind = m.get("kind")) {
    const std::string s = r.text(*kind, m.child_path("kind"));
    const auto k = parse_spread(s);
    if (!k)
      r.fail(&*kind, m.child_path("kind"), "expected " + one_of(kKinds) + ", got '" + s + "'");
    spread.kind = *k;
  }
  m.read("width", spread.width);
  return spread;
}

planner::Backend read_backend(Reader& r, const YAML::Node& node, const std::string& path,
                              bool allow_none, bool& none) {
  const std::string s = r.text(node, path);
  none = false;
  if (allow_none && s == "none") {
    none = true;
    return planner::Backend::kDenseInteriorPoint;
  }
  if (auto b = parse_backend(s)) return *b;
  std::vector<std::string_view> names = {"interior-point", "slsqp"};
  if (allow_none) names.push_back("none");
  r.fail(&node, path, "expected " + one_of(names) + ", got '" + s + "'");
}

const std::vector<std::string_view>& fault_kind_names() {
  static const std::vector<std::string_view> kNames = {"solver_failure", "solver_timeout",
                                                       "measurement_loss", "measurement_delay",
                                                       "broadcast_loss"};
  return kNames;
}

std::optional<mission::Fault::Kind> parse_fault_kind(const std::string& s) {
  const auto& names = fault_kind_names();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (s == names[i]) return static_cast<mission::Fault::Kind>(i);
  return std::nullopt;
}

mission::Scenario read_scenario(Reader& r, const YAML::Node& root) {
  mission::Scenario s;
  const Mapping top(r, root, "", "");

  s.name = r.text(top.required("name"), "name");
  s.seed = r.seed(top.required("seed"), "seed");
  s.duration = top.required_number("duration");

  // uav
  {
    const Mapping uav(r, top.required("uav"), "uav", "uav");
    const YAML::Node initial = uav.required("initial");
    const std::string ipath = uav.child_path("initial");
    if (!initial.IsSequence())
      r.fail(&initial, ipath,
             "expected a list of UAV states ({position: [x, y], heading, speed, turn_rate}), "
             "got " +
                 describe(initial));
    if (initial.size() < 2)
      r.fail(&initial, ipath, "expected at least 2 UAVs, got " + std::to_string(initial.size()));
    for (std::size_t i = 0; i < initial.size(); ++i) {
      const std::string path = ipath + "[" + std::to_string(i) + "]";
      const Mapping e(r, initial[i], path, "uav.initial[]");
      mission::UavInitial u;
      u.position = r.point(e.required("position"), e.child_path("position"));
      e.read("heading", u.heading);
      e.read("speed", u.speed);
      e.read("turn_rate", u.turn_rate);
      s.uavs.push_back(u);
    }
    if (auto node = uav.get("limits")) {
      const Mapping l(r, *node, "uav.limits", "uav.limits");
      l.read("speed_min", s.limits.speed_min);
      l.read("speed_max", s.limits.speed_max);
      l.read("turn_rate_max", s.limits.turn_rate_max);
      l.read("separation_min", s.limits.separation_min);
    }
    if (auto node = uav.get("camera")) {
      const Mapping c(r, *node, "uav.camera", "uav.camera");
      c.read("half_angle", s.camera_half_angle);
    }
  }

  // monitoring
  if (auto node = top.get("monitoring")) {
    const Mapping m(r, *node, "monitoring", "monitoring");
    auto& o = s.monitoring;
    m.read("first_start", o.first_start);
    m.read("window", o.window);
    m.read("outer_radius", o.outer_radius);
    m.read("no_fly_radius", o.no_fly_radius);
    m.read("monitoring_speed", o.monitoring_speed);
    m.read("replan_threshold", o.replan_threshold);
    m.read("min_replan_horizon", o.min_replan_horizon);
    m.read("continuation_horizon", o.continuation_horizon);
    if (auto v = m.get("end_clearance")) {
      if (v->IsScalar() && v->Scalar() == "auto")
        o.end_clearance = std::nullopt;
      else
        o.end_clearance = r.number(*v, m.child_path("end_clearance"));
    }
  }

  // target
  {
    const Mapping t(r, top.required("target"), "target", "target");
    {
      const Mapping i(r, t.required("initial"), "target.initial", "target.initial");
      auto& st = s.target.initial;
      st.time = 0.0;
      st.position = r.point(i.required("position"), i.child_path("position"));
      i.read("heading", st.heading);
      i.read("speed", st.speed);
      i.read("turn_rate", st.turn_rate);
    }
    if (auto node = t.get("commands")) {
      const std::string cpath = "target.commands";
      if (!node->IsSequence())
        r.fail(&*node, cpath,
               "expected a list of commands ({t, speed, turn_rate, heading, jump}), got " +
                   describe(*node));
      for (std::size_t k = 0; k < node->size(); ++k) {
        const std::string path = cpath + "[" + std::to_string(k) + "]";
        const Mapping c(r, (*node)[k], path, "target.commands[]");
        target::Command cmd;
        cmd.time = c.required_number("t");
        c.read("speed", cmd.speed);
        c.read("turn_rate", cmd.turn_rate);
        c.read("heading", cmd.heading);
        if (auto j = c.get("jump")) cmd.jump = r.point(*j, c.child_path("jump"));
        if (!cmd.speed && !cmd.turn_rate && !cmd.heading && !cmd.jump)
          r.fail(&c.node(), path,
                 "a command must set at least one of speed, turn_rate, heading or jump");
        s.target.commands.push_back(cmd);
      }
    }
    if (auto node = t.get("random")) {
      const Mapping m(r, *node, "target.random", "target.random");
      auto& o = s.target.random;
      m.read("enabled", o.enabled);
      m.read("mean_interval", o.mean_interval);
      m.read("speed_min", o.speed_min);
      m.read("speed_max", o.speed_max);
      m.read("turn_rate_max", o.turn_rate_max);
      m.read("stop_probability", o.stop_probability);
      m.read("start", o.start);
    }
    if (auto node = t.get("measurement")) {
      const Mapping m(r, *node, "target.measurement", "target.measurement");
      auto& o = s.measurement;
      m.read("period", o.period);
      m.read("position_noise", o.position_noise);
      m.read("heading_noise", o.heading_noise);
      m.read("speed_noise", o.speed_noise);
      m.read("turn_rate_noise", o.turn_rate_noise);
      m.read("latency", o.latency);
    }
    if (auto node = t.get("prediction")) {
      const std::string ppath = "target.prediction";
      auto& o = s.prediction;
      if (node->IsScalar()) {  // shorthand: prediction: point
        if (node->Scalar() != "point")
          r.fail(&*node, ppath,
                 "expected a mapping {speed, heading, correlation, use_turn_rate, tolerance, "
                 "max_degree, quadrature_nodes} or 'point', got " +
                     describe(*node));
        o.speed.kind = target::Spread::Kind::kPoint;
        o.heading.kind = target::Spread::Kind::kPoint;
      } else {
        const Mapping m(r, *node, ppath, ppath);
        if (auto sp = m.get("speed"))
          o.speed = read_spread(r, *sp, m.child_path("speed"), ppath + ".speed", o.speed);
        if (auto hd = m.get("heading"))
          o.heading = read_spread(r, *hd, m.child_path("heading"), ppath + ".heading", o.heading);
        m.read("correlation", o.correlation);
        m.read("use_turn_rate", o.use_turn_rate);
        m.read("tolerance", o.tolerance);
        m.read("max_degree", o.max_degree);
        m.read("quadrature_nodes", o.quadrature_nodes);
      }
    }
  }

  // planner
  if (auto node = top.get("planner")) {
    const Mapping m(r, *node, "planner", "planner");
    auto& o = s.planner;
    m.read("degree", o.formulation.degree);
    m.read("pieces", o.formulation.pieces);
    m.read("end_grading", o.formulation.end_grading);
    m.read("clearance_pieces", o.formulation.clearance_pieces);
    m.read_unbounded("screening_margin", o.formulation.screening_margin);
    m.read("max_attempts", o.max_attempts);
    m.read("solver_tolerance", o.solver.tolerance);
    bool none = false;
    if (auto b = m.get("backend")) o.backend = read_backend(r, *b, "planner.backend", false, none);
    if (auto b = m.get("backup_backend")) {
      const auto backend = read_backend(r, *b, "planner.backup_backend", true, none);
      o.backup_backend = none ? std::nullopt : std::optional<planner::Backend>(backend);
    }
  }

  // metrics
  if (auto node = top.get("metrics")) {
    const Mapping m(r, *node, "metrics", "metrics");
    m.read("sample_period", s.metrics_sample_period);
  }

  // faults
  if (auto node = top.get("faults")) {
    if (!node->IsSequence())
      r.fail(&*node, "faults",
             "expected a list of faults ({kind, from, to, uav, sender, delay}), got " +
                 describe(*node));
    for (std::size_t k = 0; k < node->size(); ++k) {
      const std::string path = "faults[" + std::to_string(k) + "]";
      const Mapping f(r, (*node)[k], path, "faults[]");
      mission::Fault fault;
      const YAML::Node kind_node = f.required("kind");
      const std::string kind = r.text(kind_node, f.child_path("kind"));
      const auto parsed = parse_fault_kind(kind);
      if (!parsed)
        r.fail(&kind_node, f.child_path("kind"),
               "expected " + one_of(fault_kind_names()) + ", got '" + kind + "'");
      fault.kind = *parsed;
      fault.from = f.required_number("from");
      fault.to = f.required_number("to");
      f.read("uav", fault.uav);
      f.read("sender", fault.sender);
      f.read("delay", fault.delay);
      s.faults.push_back(fault);
    }
  }

  // variations (campaigns)
  if (auto node = top.get("variations")) {
    const Mapping m(r, *node, "variations", "variations");
    auto& v = s.variations;
    if (auto u = m.get("uavs")) {
      const std::string path = m.child_path("uavs");
      if (u->IsSequence() && u->size() == 2) {
        v.uavs = std::array<int, 2>{static_cast<int>(r.integer((*u)[0], path + "[0]", 2, 64)),
                                    static_cast<int>(r.integer((*u)[1], path + "[1]", 2, 64))};
      } else if (u->IsScalar()) {
        const int n = static_cast<int>(r.integer(*u, path, 2, 64));
        v.uavs = std::array<int, 2>{n, n};
      } else {
        r.fail(&*u, path,
               "expected a range [lo, hi] of UAV counts (2 integers) or one integer, got " +
                   describe(*u));
      }
    }
    m.read("start_jitter", v.start_jitter);
    m.read("heading_jitter", v.heading_jitter);
    if (auto n = m.get("limits")) {
      const Mapping l(r, *n, "variations.limits", "variations.limits");
      l.read("speed_min", v.speed_min);
      l.read("speed_max", v.speed_max);
      l.read("turn_rate_max", v.turn_rate_max);
      l.read("separation_min", v.separation_min);
    }
    if (auto n = m.get("monitoring")) {
      const Mapping l(r, *n, "variations.monitoring", "variations.monitoring");
      l.read("window", v.window);
    }
    if (auto n = m.get("target")) {
      const Mapping l(r, *n, "variations.target", "variations.target");
      l.read("speed", v.target_speed);
      l.read("heading", v.target_heading);
    }
    if (auto n = m.get("random_target")) {
      const Mapping l(r, *n, "variations.random_target", "variations.random_target");
      l.read("probability", v.random_probability);
      l.read("mean_interval", v.random_mean_interval);
      l.read("speed_max", v.random_speed_max);
      l.read("turn_rate_max", v.random_turn_rate_max);
      l.read("stop_probability", v.random_stop_probability);
    }
    if (auto n = m.get("measurement")) {
      const Mapping l(r, *n, "variations.measurement", "variations.measurement");
      l.read("position_noise", v.position_noise);
      l.read("heading_noise", v.heading_noise);
      l.read("speed_noise", v.speed_noise);
      l.read("turn_rate_noise", v.turn_rate_noise);
      l.read("latency", v.latency);
    }
  }
  return s;
}

Json point_json(const Eigen::Vector2d& p) {
  return Json::array({number(p.x()), number(p.y())});
}

Json spread_json(const target::Spread& s) {
  Json j = Json::object();
  j["kind"] = spread_name(s.kind);
  j["width"] = number(s.width);
  return j;
}

}  // namespace

mission::Scenario parse_scenario(const std::string& text, const Source& source) {
  Reader reader(source);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {  // yaml-cpp's own message is "bad file"
    throw InputError(reader.where(e.mark) +
                     "YAML syntax error: lists and mappings nested deeper than the YAML reader's "
                     "limit of " +
                     std::to_string(e.depth()) + " levels (a scenario nests at most 5 deep)");
  } catch (const YAML::Exception& e) {
    throw InputError(reader.where(e.mark) + "YAML syntax error: " + e.msg);
  }
  if (!root.IsDefined() || root.IsNull())
    throw InputError(source.origin + ": empty scenario (expected a mapping with keys " +
                     one_of(level("").keys) + ")");
  mission::Scenario s;
  try {
    s = read_scenario(reader, root);
  } catch (const YAML::Exception& e) {  // yaml-cpp's own failures while walking the document
    throw InputError(reader.where(e.mark) + e.msg);
  }
  if (auto why = s.validate()) {
    const auto mark = reader.mark_named_in(*why);
    std::string within;  // "scenario: " inside mission.json
    if (!source.prefix.empty()) within = source.prefix.substr(0, source.prefix.size() - 1) + ": ";
    throw InputError(reader.where(mark ? *mark : YAML::Mark::null_mark()) + within + *why);
  }
  return s;
}

Json scenario_to_json(const mission::Scenario& s) {
  Json j = Json::object();
  j["name"] = s.name;
  j["seed"] = s.seed;
  j["duration"] = number(s.duration);

  Json uav = Json::object();
  Json initial = Json::array();
  for (const auto& u : s.uavs) {
    Json e = Json::object();
    e["position"] = point_json(u.position);
    e["heading"] = number(u.heading);
    e["speed"] = number(u.speed);
    e["turn_rate"] = number(u.turn_rate);
    initial.push_back(std::move(e));
  }
  uav["initial"] = std::move(initial);
  uav["limits"] = Json::object();
  uav["limits"]["speed_min"] = number(s.limits.speed_min);
  uav["limits"]["speed_max"] = number(s.limits.speed_max);
  uav["limits"]["turn_rate_max"] = number(s.limits.turn_rate_max);
  uav["limits"]["separation_min"] = number(s.limits.separation_min);
  uav["camera"] = Json::object();
  uav["camera"]["half_angle"] = number(s.camera_half_angle);
  j["uav"] = std::move(uav);

  Json m = Json::object();
  m["first_start"] = number(s.monitoring.first_start);
  m["window"] = number(s.monitoring.window);
  m["outer_radius"] = number(s.monitoring.outer_radius);
  m["no_fly_radius"] = number(s.monitoring.no_fly_radius);
  m["monitoring_speed"] = number(s.monitoring.monitoring_speed);
  m["replan_threshold"] = number(s.monitoring.replan_threshold);
  m["min_replan_horizon"] = number(s.monitoring.min_replan_horizon);
  m["end_clearance"] =
      s.monitoring.end_clearance ? number(*s.monitoring.end_clearance) : Json("auto");
  m["continuation_horizon"] = number(s.monitoring.continuation_horizon);
  j["monitoring"] = std::move(m);

  Json t = Json::object();
  const auto& ti = s.target.initial;
  t["initial"] = Json::object();
  t["initial"]["position"] = point_json(ti.position);
  t["initial"]["heading"] = number(ti.heading);
  t["initial"]["speed"] = number(ti.speed);
  t["initial"]["turn_rate"] = number(ti.turn_rate);
  Json commands = Json::array();
  for (const auto& c : s.target.commands) {
    Json e = Json::object();
    e["t"] = number(c.time);
    if (c.speed) e["speed"] = number(*c.speed);
    if (c.turn_rate) e["turn_rate"] = number(*c.turn_rate);
    if (c.heading) e["heading"] = number(*c.heading);
    if (c.jump) e["jump"] = point_json(*c.jump);
    commands.push_back(std::move(e));
  }
  t["commands"] = std::move(commands);
  const auto& rnd = s.target.random;
  Json random = Json::object();
  random["enabled"] = rnd.enabled;
  random["mean_interval"] = number(rnd.mean_interval);
  random["speed_min"] = number(rnd.speed_min);
  random["speed_max"] = number(rnd.speed_max);
  random["turn_rate_max"] = number(rnd.turn_rate_max);
  random["stop_probability"] = number(rnd.stop_probability);
  random["start"] = number(rnd.start);
  t["random"] = std::move(random);
  const auto& me = s.measurement;
  Json measurement = Json::object();
  measurement["period"] = number(me.period);
  measurement["position_noise"] = number(me.position_noise);
  measurement["heading_noise"] = number(me.heading_noise);
  measurement["speed_noise"] = number(me.speed_noise);
  measurement["turn_rate_noise"] = number(me.turn_rate_noise);
  measurement["latency"] = number(me.latency);
  t["measurement"] = std::move(measurement);
  const auto& p = s.prediction;
  Json prediction = Json::object();
  prediction["speed"] = spread_json(p.speed);
  prediction["heading"] = spread_json(p.heading);
  prediction["correlation"] = number(p.correlation);
  prediction["use_turn_rate"] = p.use_turn_rate;
  prediction["tolerance"] = number(p.tolerance);
  prediction["max_degree"] = p.max_degree;
  prediction["quadrature_nodes"] = p.quadrature_nodes;
  t["prediction"] = std::move(prediction);
  j["target"] = std::move(t);

  const auto& pl = s.planner;
  Json planner = Json::object();
  planner["degree"] = pl.formulation.degree;
  planner["pieces"] = pl.formulation.pieces;
  planner["end_grading"] = pl.formulation.end_grading;
  planner["clearance_pieces"] = pl.formulation.clearance_pieces;
  planner["backend"] = backend_name(pl.backend);
  planner["backup_backend"] = pl.backup_backend ? backend_name(*pl.backup_backend) : "none";
  planner["max_attempts"] = pl.max_attempts;
  planner["screening_margin"] = number(pl.formulation.screening_margin);
  planner["solver_tolerance"] = number(pl.solver.tolerance);
  j["planner"] = std::move(planner);

  j["metrics"] = Json::object();
  j["metrics"]["sample_period"] = number(s.metrics_sample_period);

  Json faults = Json::array();
  for (const auto& f : s.faults) {
    Json e = Json::object();
    e["kind"] = std::string(fault_kind_names()[static_cast<std::size_t>(f.kind)]);
    e["from"] = number(f.from);
    e["to"] = number(f.to);
    if (f.uav >= 0) e["uav"] = f.uav;
    if (f.sender >= 0) e["sender"] = f.sender;
    if (f.kind == mission::Fault::Kind::kMeasurementDelay) e["delay"] = number(f.delay);
    faults.push_back(std::move(e));
  }
  j["faults"] = std::move(faults);
  // Written only when the scenario declares variations (a concrete scenario has none).
  const auto& v = s.variations;
  if (!v.empty()) {
    Json var = Json::object();
    const auto range = [](const std::optional<mission::Range>& r, Json& into, const char* key) {
      if (r) into[key] = Json::array({number(r->lo), number(r->hi)});
    };
    if (v.uavs) var["uavs"] = Json::array({(*v.uavs)[0], (*v.uavs)[1]});
    var["start_jitter"] = number(v.start_jitter);
    var["heading_jitter"] = number(v.heading_jitter);
    Json limits = Json::object();
    range(v.speed_min, limits, "speed_min");
    range(v.speed_max, limits, "speed_max");
    range(v.turn_rate_max, limits, "turn_rate_max");
    range(v.separation_min, limits, "separation_min");
    var["limits"] = std::move(limits);
    Json mon = Json::object();
    range(v.window, mon, "window");
    var["monitoring"] = std::move(mon);
    Json tgt = Json::object();
    range(v.target_speed, tgt, "speed");
    range(v.target_heading, tgt, "heading");
    var["target"] = std::move(tgt);
    Json random_target = Json::object();
    random_target["probability"] = number(v.random_probability);
    range(v.random_mean_interval, random_target, "mean_interval");
    range(v.random_speed_max, random_target, "speed_max");
    range(v.random_turn_rate_max, random_target, "turn_rate_max");
    range(v.random_stop_probability, random_target, "stop_probability");
    var["random_target"] = std::move(random_target);
    Json mea = Json::object();
    range(v.position_noise, mea, "position_noise");
    range(v.heading_noise, mea, "heading_noise");
    range(v.speed_noise, mea, "speed_noise");
    range(v.turn_rate_noise, mea, "turn_rate_noise");
    range(v.latency, mea, "latency");
    var["measurement"] = std::move(mea);
    j["variations"] = std::move(var);
  }
  return j;
}

}  // namespace detail

mission::Scenario parse_scenario(const std::string& text, const std::string& origin) {
  return detail::parse_scenario(text, detail::Source{origin, "", true});
}

mission::Scenario load_scenario(const std::filesystem::path& path) {
  return parse_scenario(read_file(path), path.string());
}

std::string scenario_json(const mission::Scenario& scenario) {
  return detail::to_text(detail::scenario_to_json(scenario));
}

}  // namespace vigil::io
