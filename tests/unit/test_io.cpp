// The file formats (io/io.hpp): the paper's scenario files parse; the resolved scenario and
// mission.json read back exactly; every class of bad input is an InputError that starts with the
// origin and names the key path and the value; files are written atomically.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "vigil/io/io.hpp"

namespace io = vigil::io;
namespace vm = vigil::mission;
namespace vt = vigil::target;
namespace vp = vigil::problems;
using vigil::bernstein::Curve2d;

namespace {

const std::filesystem::path kScenarios =
    std::filesystem::path(VIGIL_SOURCE_DIR) / "examples" / "scenarios";

/// Every key of the scenario file, compared exactly.
void expect_same(const vm::Scenario& a, const vm::Scenario& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.duration, b.duration);
  ASSERT_EQ(a.uavs.size(), b.uavs.size());
  for (std::size_t i = 0; i < a.uavs.size(); ++i) {
    EXPECT_EQ(a.uavs[i].position, b.uavs[i].position) << i;
    EXPECT_EQ(a.uavs[i].heading, b.uavs[i].heading) << i;
    EXPECT_EQ(a.uavs[i].speed, b.uavs[i].speed) << i;
    EXPECT_EQ(a.uavs[i].turn_rate, b.uavs[i].turn_rate) << i;
  }
  EXPECT_EQ(a.limits.speed_min, b.limits.speed_min);
  EXPECT_EQ(a.limits.speed_max, b.limits.speed_max);
  EXPECT_EQ(a.limits.turn_rate_max, b.limits.turn_rate_max);
  EXPECT_EQ(a.limits.separation_min, b.limits.separation_min);
  EXPECT_EQ(a.camera_half_angle, b.camera_half_angle);
  const auto &ma = a.monitoring, &mb = b.monitoring;
  EXPECT_EQ(ma.first_start, mb.first_start);
  EXPECT_EQ(ma.window, mb.window);
  EXPECT_EQ(ma.outer_radius, mb.outer_radius);
  EXPECT_EQ(ma.no_fly_radius, mb.no_fly_radius);
  EXPECT_EQ(ma.monitoring_speed, mb.monitoring_speed);
  EXPECT_EQ(ma.replan_threshold, mb.replan_threshold);
  EXPECT_EQ(ma.min_replan_horizon, mb.min_replan_horizon);
  EXPECT_EQ(ma.continuation_horizon, mb.continuation_horizon);
  EXPECT_EQ(ma.end_clearance, mb.end_clearance);
  const auto &ta = a.target, &tb = b.target;
  EXPECT_EQ(ta.initial.time, tb.initial.time);
  EXPECT_EQ(ta.initial.position, tb.initial.position);
  EXPECT_EQ(ta.initial.heading, tb.initial.heading);
  EXPECT_EQ(ta.initial.speed, tb.initial.speed);
  EXPECT_EQ(ta.initial.turn_rate, tb.initial.turn_rate);
  ASSERT_EQ(ta.commands.size(), tb.commands.size());
  for (std::size_t k = 0; k < ta.commands.size(); ++k) {
    EXPECT_EQ(ta.commands[k].time, tb.commands[k].time) << k;
    EXPECT_EQ(ta.commands[k].speed, tb.commands[k].speed) << k;
    EXPECT_EQ(ta.commands[k].turn_rate, tb.commands[k].turn_rate) << k;
    EXPECT_EQ(ta.commands[k].heading, tb.commands[k].heading) << k;
    EXPECT_EQ(ta.commands[k].jump, tb.commands[k].jump) << k;
  }
  EXPECT_EQ(ta.random.enabled, tb.random.enabled);
  EXPECT_EQ(ta.random.mean_interval, tb.random.mean_interval);
  EXPECT_EQ(ta.random.speed_min, tb.random.speed_min);
  EXPECT_EQ(ta.random.speed_max, tb.random.speed_max);
  EXPECT_EQ(ta.random.turn_rate_max, tb.random.turn_rate_max);
  EXPECT_EQ(ta.random.stop_probability, tb.random.stop_probability);
  EXPECT_EQ(ta.random.start, tb.random.start);
  EXPECT_EQ(a.measurement.period, b.measurement.period);
  EXPECT_EQ(a.measurement.position_noise, b.measurement.position_noise);
  EXPECT_EQ(a.measurement.heading_noise, b.measurement.heading_noise);
  EXPECT_EQ(a.measurement.speed_noise, b.measurement.speed_noise);
  EXPECT_EQ(a.measurement.turn_rate_noise, b.measurement.turn_rate_noise);
  EXPECT_EQ(a.measurement.latency, b.measurement.latency);
  EXPECT_EQ(a.prediction.speed.kind, b.prediction.speed.kind);
  EXPECT_EQ(a.prediction.speed.width, b.prediction.speed.width);
  EXPECT_EQ(a.prediction.heading.kind, b.prediction.heading.kind);
  EXPECT_EQ(a.prediction.heading.width, b.prediction.heading.width);
  EXPECT_EQ(a.prediction.correlation, b.prediction.correlation);
  EXPECT_EQ(a.prediction.use_turn_rate, b.prediction.use_turn_rate);
  EXPECT_EQ(a.prediction.tolerance, b.prediction.tolerance);
  EXPECT_EQ(a.prediction.max_degree, b.prediction.max_degree);
  EXPECT_EQ(a.prediction.quadrature_nodes, b.prediction.quadrature_nodes);
  const auto &pa = a.planner, &pb = b.planner;
  EXPECT_EQ(pa.formulation.degree, pb.formulation.degree);
  EXPECT_EQ(pa.formulation.pieces, pb.formulation.pieces);
  EXPECT_EQ(pa.formulation.end_grading, pb.formulation.end_grading);
  EXPECT_EQ(pa.formulation.clearance_pieces, pb.formulation.clearance_pieces);
  EXPECT_EQ(pa.formulation.screening_margin, pb.formulation.screening_margin);
  EXPECT_EQ(pa.backend, pb.backend);
  EXPECT_EQ(pa.backup_backend, pb.backup_backend);
  EXPECT_EQ(pa.max_attempts, pb.max_attempts);
  EXPECT_EQ(pa.solver.tolerance, pb.solver.tolerance);
  EXPECT_EQ(a.metrics_sample_period, b.metrics_sample_period);
  ASSERT_EQ(a.faults.size(), b.faults.size());
  for (std::size_t k = 0; k < a.faults.size(); ++k) {
    EXPECT_EQ(a.faults[k].kind, b.faults[k].kind) << k;
    EXPECT_EQ(a.faults[k].from, b.faults[k].from) << k;
    EXPECT_EQ(a.faults[k].to, b.faults[k].to) << k;
    EXPECT_EQ(a.faults[k].uav, b.faults[k].uav) << k;
    EXPECT_EQ(a.faults[k].sender, b.faults[k].sender) << k;
    EXPECT_EQ(a.faults[k].delay, b.faults[k].delay) << k;
  }
}

/// A valid scenario file with every section, for the bad-input cases to edit.
constexpr const char* kBase = R"(name: base
seed: 7
duration: 120
uav:
  initial:
    - {position: [0, 0], heading: 0, speed: 3, turn_rate: 0}
    - {position: [0, 25]}
  limits: {speed_min: 1, speed_max: 10, turn_rate_max: 0.6, separation_min: 1}
  camera: {half_angle: 0.1745}
monitoring: {first_start: 30, window: 10, outer_radius: 75, no_fly_radius: 5,
             monitoring_speed: 3, replan_threshold: 5}
target:
  initial: {position: [25, 25], heading: 0, speed: 0, turn_rate: 0}
  commands: [{t: 1, speed: 3}]
  measurement: {period: 1, position_noise: 0}
  prediction: point
planner: {degree: 10, pieces: 4}
metrics: {sample_period: 0.01}
)";

/// kBase with the first occurrence of `from` replaced by `to`.
std::string edited(const std::string& from, const std::string& to) {
  std::string s = kBase;
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

/// The InputError message of parsing `text` (fails the test if it parses).
std::string error_of(const std::string& text) {
  try {
    io::parse_scenario(text, "bad.yaml");
  } catch (const io::InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError: " << e.what();
    return "";
  }
  ADD_FAILURE() << "parsed:\n" << text;
  return "";
}

void expect_mentions(const std::string& message, std::initializer_list<const char*> parts) {
  EXPECT_EQ(message.rfind("bad.yaml", 0), 0u) << "does not start with the origin: " << message;
  for (const char* p : parts)
    EXPECT_NE(message.find(p), std::string::npos) << "'" << p << "' not in: " << message;
}

Curve2d curve(std::initializer_list<std::pair<double, double>> points, double t0, double tf) {
  Curve2d::ControlPoints cp(2, static_cast<Eigen::Index>(points.size()));
  Eigen::Index k = 0;
  for (const auto& [x, y] : points) cp.col(k++) = Eigen::Vector2d(x, y);
  return Curve2d(cp, t0, tf);
}

}  // namespace

// ---- the scenario files ------------------------------------------------------------------------

TEST(IoScenario, ParsesThePaperScenarios) {
  for (int n = 1; n <= 3; ++n) {
    SCOPED_TRACE(n);
    const auto path = kScenarios / ("scenario" + std::to_string(n) + ".yaml");
    const vm::Scenario s = io::load_scenario(path);
    EXPECT_EQ(s.name, "scenario" + std::to_string(n));
    EXPECT_EQ(s.duration, 120.0);
    ASSERT_EQ(s.uavs.size(), 3u);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(s.uavs[i].position, Eigen::Vector2d(0.0, 25.0 * i));
      EXPECT_EQ(s.uavs[i].heading, 0.0);
      EXPECT_EQ(s.uavs[i].speed, 3.0);
      EXPECT_EQ(s.uavs[i].turn_rate, 0.0);
    }
    EXPECT_EQ(s.limits.speed_min, 1.0);
    EXPECT_EQ(s.limits.speed_max, 10.0);
    EXPECT_EQ(s.limits.turn_rate_max, 0.6);
    EXPECT_EQ(s.limits.separation_min, 1.0);
    EXPECT_NEAR(s.camera_half_angle, 0.1745, 1e-4);
    EXPECT_EQ(s.monitoring.first_start, 30.0);
    EXPECT_EQ(s.monitoring.window, 10.0);
    EXPECT_EQ(s.monitoring.outer_radius, 75.0);
    EXPECT_EQ(s.monitoring.no_fly_radius, 5.0);
    EXPECT_EQ(s.monitoring.replan_threshold, 5.0);
    EXPECT_EQ(s.measurement.period, 1.0);
    EXPECT_EQ(s.prediction.speed.kind, vt::Spread::Kind::kPoint);
    EXPECT_EQ(s.prediction.heading.kind, vt::Spread::Kind::kPoint);
    EXPECT_EQ(s.target.initial.position, Eigen::Vector2d(25.0, 25.0));
    EXPECT_EQ(s.target.initial.heading, 0.0);
    EXPECT_EQ(s.target.initial.speed, 0.0);
    if (n == 1) {
      EXPECT_TRUE(s.target.commands.empty());
    } else {
      ASSERT_EQ(s.target.commands.size(), 1u);
      const auto& c = s.target.commands[0];
      EXPECT_EQ(c.time, 1.0);
      EXPECT_EQ(c.speed, 3.0);
      EXPECT_FALSE(c.turn_rate);
      if (n == 2) {
        EXPECT_FALSE(c.heading);
      } else {
        EXPECT_EQ(c.heading, 0.7853981633974483);
      }
    }
    // The file and the C++ scenario of the paper are the same mission.
    vm::Scenario paper = vm::paper_scenario(n);
    paper.name = s.name;
    paper.seed = s.seed;
    expect_same(s, paper);
  }
}

TEST(IoScenario, DefaultsAreTheStructDefaults) {
  const vm::Scenario s = io::parse_scenario(R"(
name: minimal
seed: 0
duration: 120
uav: {initial: [{position: [0, 0]}, {position: [0, 25]}]}
target: {initial: {position: [25, 25]}}
)");
  vm::Scenario d;
  d.name = "minimal";
  d.seed = 0;
  d.duration = 120.0;
  d.uavs.resize(2);
  d.uavs[1].position = {0.0, 25.0};
  d.target.initial.position = {25.0, 25.0};
  expect_same(s, d);
}

TEST(IoScenario, JsonRoundTripIsExact) {
  vm::Scenario s = vm::paper_scenario(3);
  s.name = "round \"trip\" ü";
  s.seed = 18446744073709551615ull;
  s.duration = 123.456789012345678;
  s.uavs[0].heading = 0.1 + 0.2;  // 0.30000000000000004
  s.uavs[1].turn_rate = -1e-7;
  s.uavs[2].speed = 8.0 / 3.0;
  s.limits.separation_min = 1.0000000000000002;
  s.camera_half_angle = 0.2;
  s.monitoring.min_replan_horizon = 1.5;
  s.monitoring.continuation_horizon = 0.75;
  s.monitoring.end_clearance = 12.5;
  vt::Command c;  // a second command, with only a turn rate
  c.time = 50.0;
  c.turn_rate = 0.05;
  s.target.commands.push_back(c);
  vt::Command jump;  // and a jump
  jump.time = 60.0;
  jump.jump = Eigen::Vector2d(-3.5, 0.1);
  s.target.commands.push_back(jump);
  s.faults = {
      vm::Fault{.kind = vm::Fault::Kind::kSolverFailure, .from = 40, .to = 41, .uav = 1},
      vm::Fault{.kind = vm::Fault::Kind::kSolverTimeout, .from = 0, .to = 0, .uav = 2},
      vm::Fault{.kind = vm::Fault::Kind::kMeasurementLoss, .from = 60, .to = 70.5},
      vm::Fault{.kind = vm::Fault::Kind::kMeasurementDelay, .from = 80, .to = 90, .delay = 2.5},
      vm::Fault{
          .kind = vm::Fault::Kind::kBroadcastLoss, .from = 10, .to = 120, .uav = 0, .sender = 2}};
  s.target.random.enabled = true;
  s.target.random.mean_interval = 7.25;
  s.target.random.speed_max = 2.5;
  s.target.random.stop_probability = 0.125;
  s.target.random.start = 20.0;
  s.measurement.position_noise = 0.5;
  s.measurement.heading_noise = 0.01;
  s.measurement.latency = 0.25;
  s.prediction.speed = {vt::Spread::Kind::kGaussian, 0.3};
  s.prediction.heading = {vt::Spread::Kind::kUniform, 0.1};
  s.prediction.use_turn_rate = false;
  s.prediction.tolerance = 1e-4;
  s.prediction.max_degree = 9;
  s.prediction.quadrature_nodes = 24;
  s.planner.formulation.degree = 9;
  s.planner.formulation.clearance_pieces = 8;
  s.planner.formulation.end_grading = 2;
  s.planner.formulation.screening_margin = std::numeric_limits<double>::infinity();
  s.planner.backup_backend = std::nullopt;
  s.planner.max_attempts = 5;
  s.planner.solver.tolerance = 3e-6;
  s.metrics_sample_period = 0.02;
  ASSERT_FALSE(s.validate()) << *s.validate();

  const std::string json = io::scenario_json(s);
  const vm::Scenario back = io::parse_scenario(json, "round-trip.json");
  expect_same(s, back);
  EXPECT_EQ(io::scenario_json(back), json);
  // Every key is written, so the text names each one.
  for (const char* key : {"\"min_replan_horizon\"", "\"quadrature_nodes\"",
                          "\"backup_backend\": "
                          "\"none\"",
                          "\"screening_margin\": \"inf\"", "\"sample_period\"", "\"latency\""})
    EXPECT_NE(json.find(key), std::string::npos) << key << "\n" << json;
  // The paper's files round-trip too (with end_clearance "auto", the default).
  const vm::Scenario file = io::load_scenario(kScenarios / "scenario2.yaml");
  EXPECT_FALSE(file.monitoring.end_clearance);
  EXPECT_NE(io::scenario_json(file).find("\"end_clearance\": \"auto\""), std::string::npos);
  expect_same(file, io::parse_scenario(io::scenario_json(file)));
}

// ---- bad scenario input ------------------------------------------------------------------------

TEST(IoScenarioErrors, BaseIsValid) {
  EXPECT_NO_THROW(io::parse_scenario(kBase, "base.yaml"));
}

TEST(IoScenarioErrors, UnknownKeyNamesTheAllowedKeysAndTheNearestOne) {
  const std::string m = error_of(edited("speed_max: 10", "speed_mx: 10"));
  expect_mentions(m, {"uav.limits.speed_mx", "speed_min, speed_max, turn_rate_max",
                      "did you mean 'speed_max'", ":8:"});
  expect_mentions(error_of(edited("seed: 7", "sead: 7")), {"sead", "did you mean 'seed'"});
  // A key of another level says where it belongs.
  expect_mentions(error_of(edited("  camera:", "  outer_radius: 3\n  camera:")),
                  {"uav.outer_radius", "belongs under monitoring"});
}

TEST(IoScenarioErrors, NearestKeySuggestionsKeepTheirEditDistance) {
  // Transpositions, case, insertions and deletions count one edit each; a key is close when at
  // most max(2, length / 3) edits away.
  expect_mentions(error_of(edited("speed_max: 10", "spede_max: 10")), {"did you mean 'speed_max'"});
  expect_mentions(error_of(edited("speed_max: 10", "SPEED_MAX_: 10")),
                  {"did you mean 'speed_max'"});
  expect_mentions(error_of(edited("speed_max: 10", "sped_mx: 10")), {"did you mean 'speed_max'"});
  // Close to two keys: the first in the table's order wins.
  expect_mentions(error_of(edited("speed_max: 10", "speed_m: 10")), {"did you mean 'speed_min'"});
  const std::string far = error_of(edited("speed_max: 10", "velocity: 10"));
  expect_mentions(far, {"unknown key 'velocity'"});
  EXPECT_EQ(far.find("did you mean"), std::string::npos) << far;
}

TEST(IoScenarioErrors, LongUnknownKeyIsRejectedAndShownShortened) {
  // A key of 10^6 bytes (an explicit key: YAML limits implicit ones to 1024 characters), like a
  // fuzzer's run of garbage. The nearest-key search compares it with no allowed key (the edit
  // distance is at least the difference of the lengths): it costs no more than reading it (about
  // 0.1 s in the sanitizer build, where the full table, 10^6 rows allocated one by one for each
  // of the 10 allowed keys, took seconds; no test here times it). The message shows its first 37
  // bytes and its length, not the whole key twice.
  const std::string key(1000000, 'q');
  const std::string m = error_of(std::string(kBase) + "? " + key + "\n: 1\n");
  const std::string shown = "unknown key '" + std::string(37, 'q') + "...' (1000000 bytes)";
  expect_mentions(m, {"bad.yaml:", shown.c_str(), "allowed at the top level: name, seed"});
  EXPECT_EQ(m.find("did you mean"), std::string::npos) << m.substr(0, 300);
  EXPECT_LT(m.size(), 400u) << m.substr(0, 300);
  // Up to 40 bytes a key is shown whole.
  const std::string whole = "unknown key '" + std::string(40, 'q') + "';";
  expect_mentions(error_of(edited("speed_max: 10", std::string(40, 'q') + ": 10")),
                  {"uav.limits.qqqq", whole.c_str()});
}

TEST(IoScenarioErrors, MissingRequiredKey) {
  expect_mentions(error_of(edited("duration: 120\n", "")), {"duration", "missing"});
  expect_mentions(error_of(edited("name: base\n", "")), {"name", "missing"});
  expect_mentions(error_of(edited("{position: [0, 25]}", "{heading: 1}")),
                  {"uav.initial[1].position", "missing"});
  expect_mentions(error_of(edited("initial: {position: [25, 25], heading: 0, speed: 0, "
                                  "turn_rate: 0}",
                                  "initial: {heading: 0}")),
                  {"target.initial.position", "missing"});
  expect_mentions(error_of(edited("commands: [{t: 1, speed: 3}]", "commands: [{speed: 3}]")),
                  {"target.commands[0].t", "missing"});
}

TEST(IoScenarioErrors, WrongType) {
  expect_mentions(error_of(edited("speed_max: 10", "speed_max: fast")),
                  {"uav.limits.speed_max: expected a number, got 'fast'"});
  expect_mentions(error_of(edited("speed_max: 10", "speed_max: \"10\"")),
                  {"uav.limits.speed_max", "the string '10'"});
  expect_mentions(error_of(edited("degree: 10", "degree: 10.5")),
                  {"planner.degree", "integer", "'10.5'"});
  expect_mentions(error_of(edited("seed: 7", "seed: -1")), {"seed", "'-1'"});
  expect_mentions(error_of(edited("  camera: {half_angle: 0.1745}", "  camera: 0.1745")),
                  {"uav.camera", "mapping", "'0.1745'"});
  expect_mentions(error_of(edited("prediction: point", "prediction: gaussian")),
                  {"target.prediction", "'gaussian'"});
  expect_mentions(error_of(edited("prediction: point", "prediction: {speed: {kind: normal}}")),
                  {"target.prediction.speed.kind", "'normal'", "point, gaussian or uniform"});
  expect_mentions(error_of(edited("planner: {degree: 10, pieces: 4}", "planner: {backend: ipopt}")),
                  {"planner.backend", "'ipopt'", "interior-point or slsqp"});
  expect_mentions(error_of(edited("commands: [{t: 1, speed: 3}]", "commands: [{t: 1}]")),
                  {"target.commands[0]", "at least one of speed, turn_rate, heading or jump"});
  expect_mentions(error_of(edited("seed: 7", "seed: 7\nseed: 8")), {"seed", "twice"});
}

TEST(IoScenarioErrors, Faults) {
  const auto with = [](const std::string& faults) {
    return error_of(edited("seed: 7\n", "seed: 7\nfaults:\n" + faults));
  };
  EXPECT_NO_THROW(
      io::parse_scenario(edited("seed: 7\n",
                                "seed: 7\nfaults:\n  - {kind: broadcast_loss, uav: 1, sender: 0, "
                                "from: 0, to: 50}\n  - {kind: measurement_delay, from: 5, to: 9, "
                                "delay: 1}\n"),
                         "faults.yaml"));
  expect_mentions(with("  - {kind: solver_crash, uav: 0, from: 0, to: 1}\n"),
                  {"faults[0].kind", "'solver_crash'", "solver_failure", "broadcast_loss"});
  expect_mentions(with("  - {kind: solver_failure, uav: 2, from: 0, to: 1}\n"),
                  {"faults[0].uav = 2", "0 to 1"});
  expect_mentions(with("  - {kind: solver_failure, from: 0, to: 1}\n"),
                  {"faults[0].uav = -1", "0 to 1"});
  expect_mentions(with("  - {kind: broadcast_loss, uav: 1, sender: 1, from: 0, to: 1}\n"),
                  {"faults[0].sender = 1", "another UAV"});
  expect_mentions(with("  - {kind: measurement_delay, from: 0, to: 1}\n"),
                  {"faults[0].delay = 0", "> 0"});
  expect_mentions(with("  - {kind: measurement_loss, from: 5, to: 1}\n"),
                  {"faults[0].to = 1", ">= faults[0].from = 5"});
  expect_mentions(with("  - {kind: measurement_loss, to: 1}\n"), {"faults[0].from", "missing"});
  expect_mentions(with("  - {kind: measurement_loss, from: 0, to: 1, sendr: 0}\n"),
                  {"faults[0].sendr", "did you mean 'sender'"});
  expect_mentions(error_of(edited("seed: 7\n", "seed: 7\nfaults: {kind: x}\n")),
                  {"faults", "expected a list of faults"});
  expect_mentions(
      error_of(edited("commands: [{t: 1, speed: 3}]", "commands: [{t: 1, jump: [1, .nan]}]")),
      {"target.commands[0].jump", "finite"});
}

TEST(IoScenarioErrors, NonFiniteNumbers) {
  expect_mentions(error_of(edited("duration: 120", "duration: .nan")),
                  {"duration", "finite", "'.nan'"});
  expect_mentions(error_of(edited("speed_max: 10", "speed_max: .inf")),
                  {"uav.limits.speed_max", "finite", "'.inf'"});
  expect_mentions(error_of(edited("window: 10", "window: 1e999")),
                  {"monitoring.window", "finite", "'1e999'"});
}

TEST(IoScenarioErrors, ListOfWrongLength) {
  expect_mentions(error_of(edited("[0, 25]", "[0, 25, 3]")),
                  {"uav.initial[1].position", "[x, y]", "a list of 3 items"});
  expect_mentions(error_of(edited("    - {position: [0, 25]}\n", "")),
                  {"uav.initial", "at least 2 UAVs", "got 1"});
}

TEST(IoScenarioErrors, YamlSyntaxErrorHasLineAndColumn) {
  const std::string m =
      error_of(edited("planner: {degree: 10, pieces: 4}", "planner: {degree: 10"));
  expect_mentions(m, {"YAML syntax error"});
  EXPECT_NE(m.find("bad.yaml:"), std::string::npos) << m;
  const std::string n = error_of("name: x\n  bad indentation: [\n");
  expect_mentions(n, {"bad.yaml:", "YAML syntax error"});
  expect_mentions(error_of(""), {"empty"});
}

TEST(IoScenarioErrors, DeepNestingSaysSo) {
  // yaml-cpp stops at 500 levels with the message "bad file"; the reader says what is wrong.
  const std::string deep = std::string(600, '[') + std::string(600, ']');
  const std::string m = error_of(edited("  camera: {half_angle: 0.1745}", "  camera: " + deep));
  expect_mentions(m, {"bad.yaml:9:", "YAML syntax error: lists and mappings nested deeper",
                      "limit of 500 levels", "at most 5 deep"});
  EXPECT_EQ(m.find("bad file"), std::string::npos) << m;
  // 100 levels are read, then refused by the key's type.
  expect_mentions(error_of(edited("  camera: {half_angle: 0.1745}",
                                  "  camera: " + std::string(100, '[') + std::string(100, ']'))),
                  {"uav.camera", "expected a mapping"});
}

TEST(IoScenarioErrors, RangeAndConsistencyFromValidate) {
  expect_mentions(error_of(edited("speed_min: 1", "speed_min: 12")), {"uav.limits.speed_m", "12"});
  expect_mentions(error_of(edited("no_fly_radius: 5", "no_fly_radius: -5")),
                  {"monitoring.no_fly_radius", "-5"});
  // Unreachable schedule: the first window starts at 1 s, the UAVs are 300 m away.
  std::string far = edited("first_start: 30", "first_start: 1");
  far = far.replace(far.find("[0, 0]"), 6, "[-300, 0]");
  far = far.replace(far.find("[0, 25]"), 7, "[-300, 25]");
  expect_mentions(error_of(far), {"first_start"});
  // The solver's own field name (Options::tolerance) becomes the scenario key.
  expect_mentions(
      error_of(edited("planner: {degree: 10, pieces: 4}", "planner: {solver_tolerance: -1e-5}")),
      {"planner.solver_tolerance = -1e-05 is invalid", "finite and > 0"});
}

TEST(IoScenarioErrors, UnreadableFile) {
  try {
    io::load_scenario("/nonexistent/dir/scenario.yaml");
    FAIL() << "loaded";
  } catch (const io::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/dir/scenario.yaml", 0), 0u) << e.what();
  }
  EXPECT_THROW(io::read_file(std::filesystem::temp_directory_path()), io::InputError);
}

// ---- mission.json ------------------------------------------------------------------------------

namespace {

vm::MissionResult hand_built_mission() {
  vm::MissionResult r;
  r.scenario = vm::paper_scenario(2);
  r.scenario.name = "hand-built";
  r.scenario.duration = 40.0;
  r.scenario.monitoring.first_start = 30.0;
  r.uavs.resize(3);

  vm::Piece flight;
  flight.kind = flight.intended = vm::PieceKind::kFlight;
  flight.slot = 0;
  flight.t0 = flight.planned_at = flight.flown_from = 0.0;
  flight.tf = 30.0;
  flight.flown_to = 2.0;
  flight.trajectory =
      curve({{0.0, 0.0}, {1.0 / 3.0, 0.1}, {10.0, -2.5}, {20.0, 1e-300}}, 0.0, 30.0);
  flight.status = vigil::planner::PlanStatus::kSuccess;
  flight.certificate.holds = true;
  vp::Check speed;
  speed.kind = vp::ConstraintKind::kSpeedMin;
  speed.verdict = vigil::bernstein::Verdict::kSatisfied;
  speed.worst = 2.9999999999999996;
  speed.limit = 1.0;
  speed.margin = 1.9999999999999996;
  speed.time = 12.5;
  vp::Check sep;
  sep.kind = vp::ConstraintKind::kSeparation;
  sep.other = 1;
  sep.verdict = vigil::bernstein::Verdict::kUndecided;
  sep.worst = 0.0;
  sep.limit = 1.0;
  sep.margin = -std::numeric_limits<double>::infinity();
  sep.note = "no bound: \"degenerate\"";
  flight.certificate.checks = {speed, sep};
  flight.entry_angle = 2.0943951023931953;
  flight.prediction = curve({{25.0, 25.0}, {25.0, 25.0}}, 0.0, 30.0);
  flight.prediction_error = 1e-12;
  r.uavs[0].push_back(flight);

  vm::Piece replan = flight;
  replan.t0 = replan.planned_at = replan.flown_from = 2.0;
  replan.flown_to = 30.0;
  replan.replan = true;
  replan.status = vigil::planner::PlanStatus::kFallbackSafe;
  replan.kind = vm::PieceKind::kFallback;
  replan.message = "start state violates camera, no_fly; \"quoted\"";
  replan.blocked_by = {vp::ConstraintKind::kCamera, vp::ConstraintKind::kNoFly};
  replan.start_violated = true;
  replan.trajectory = curve({{6.0, 0.0}, {7.0, 0.5}, {8.0, 1.0}}, 2.0, 30.0);
  replan.prediction = curve({{28.0, 25.0}, {112.0, 25.0}}, 2.0, 30.0);
  r.uavs[0].push_back(replan);

  vm::Piece mon;
  mon.kind = vm::PieceKind::kFallback;
  mon.intended = vm::PieceKind::kMonitoring;
  mon.slot = 0;
  mon.t0 = mon.planned_at = mon.flown_from = 30.0;
  mon.tf = mon.flown_to = 40.0;
  mon.trajectory = curve({{8.0, 1.0}, {9.0, 2.0}}, 30.0, 40.0);
  mon.status = vigil::planner::PlanStatus::kFallbackSafe;
  mon.certificate.holds = false;
  vp::Check cam;
  cam.kind = vp::ConstraintKind::kCamera;
  cam.verdict = vigil::bernstein::Verdict::kViolated;
  cam.worst = 0.5;
  cam.limit = 0.17453292519943295;
  cam.margin = -0.32546707480056705;
  cam.time = 33.0;
  cam.note = "line of sight out of the cone";
  mon.certificate.checks = {cam};
  mon.prediction = curve({{115.0, 25.0}, {145.0, 25.0}}, 30.0, 40.0);
  r.uavs[0].push_back(mon);

  vm::Piece other;
  other.trajectory = curve({{0.0, 25.0}, {40.0, 25.0}}, 0.0, 40.0);
  other.t0 = other.flown_from = 0.0;
  other.tf = other.flown_to = 40.0;
  other.status = vigil::planner::PlanStatus::kNoSafePlan;
  other.prediction = curve({{1.0, 2.0}}, 0.0, 40.0);
  r.uavs[1].push_back(other);
  // UAV 2 has no piece.

  for (int k = 0; k <= 3; ++k) {
    vt::Measurement m;
    m.state.time = k;
    m.available = k + 0.25;
    m.state.position = {25.0 + 3.0 * std::max(0, k - 1), 25.0 + 0.1 * k};
    m.state.heading = 0.01 * k;
    m.state.speed = k > 0 ? 3.0 : 0.0;
    m.state.turn_rate = -0.001 * k;
    r.measurements.push_back(m);
  }
  vm::SolveEntry e;
  e.uav = 0;
  e.kind = vm::PieceKind::kMonitoring;
  e.time = 30.0;
  e.wall_time = 0.0123456789;
  e.iterations = 17;
  e.status = vigil::solver::Status::kMaxIterations;
  e.certified = false;
  e.backend = vigil::planner::Backend::kNloptSlsqp;
  e.fallback = true;
  r.solves = {e, e};
  r.solves[1].status = vigil::solver::Status::kConverged;
  r.solves[1].backend = vigil::planner::Backend::kDenseInteriorPoint;
  r.solves[1].certified = true;
  r.solves[1].fallback = false;

  auto& m = r.metrics;
  m.coverage = 0.75;
  m.view_fraction = 0.7;
  m.los_error_mean = 0.01;
  m.los_error_rms = 0.02;
  m.los_error_p95 = 0.03;
  m.los_error_max = 0.2;
  m.min_speed = 1.5;
  m.max_speed = 9.5;
  m.max_turn_rate = 0.55;
  m.min_separation = std::numeric_limits<double>::infinity();
  m.min_target_distance = 5.5;
  m.violations = 1;
  m.all_certified = false;
  m.plans = 4;
  m.replans = 1;
  m.fallbacks = 1;
  m.solves = 2;
  m.solve_time = {0.001, 0.002, 0.003, 0.004};
  m.planning_wall_time = 0.5;
  m.wall_time = 1.25;
  return r;
}

void expect_same_curve(const Curve2d& a, const Curve2d& b) {
  EXPECT_EQ(a.t0(), b.t0());
  EXPECT_EQ(a.tf(), b.tf());
  ASSERT_EQ(a.degree(), b.degree());
  EXPECT_TRUE(a.control_points() == b.control_points()) << a.control_points() << "\nvs\n"
                                                        << b.control_points();
}

}  // namespace

TEST(IoMission, JsonRoundTripIsExact) {
  const vm::MissionResult r = hand_built_mission();
  const std::string json = io::mission_json(r, 0.5);
  EXPECT_EQ(json.rfind("{\n  \"schema\": \"vigil.mission/1\",\n  \"scenario\": {", 0), 0u)
      << json.substr(0, 200);
  const vm::MissionResult back = io::parse_mission(json, "m.json");

  expect_same(r.scenario, back.scenario);
  ASSERT_EQ(back.uavs.size(), r.uavs.size());
  for (std::size_t i = 0; i < r.uavs.size(); ++i) {
    ASSERT_EQ(back.uavs[i].size(), r.uavs[i].size());
    for (std::size_t k = 0; k < r.uavs[i].size(); ++k) {
      SCOPED_TRACE(testing::Message() << "uav " << i << " piece " << k);
      const vm::Piece &a = r.uavs[i][k], &b = back.uavs[i][k];
      EXPECT_EQ(a.kind, b.kind);
      EXPECT_EQ(a.intended, b.intended);
      EXPECT_EQ(a.slot, b.slot);
      EXPECT_EQ(a.t0, b.t0);
      EXPECT_EQ(a.tf, b.tf);
      EXPECT_EQ(a.planned_at, b.planned_at);
      EXPECT_EQ(a.flown_from, b.flown_from);
      EXPECT_EQ(a.flown_to, b.flown_to);
      expect_same_curve(a.trajectory, b.trajectory);
      EXPECT_EQ(a.status, b.status);
      EXPECT_EQ(a.certificate.holds, b.certificate.holds);
      ASSERT_EQ(a.certificate.checks.size(), b.certificate.checks.size());
      for (std::size_t c = 0; c < a.certificate.checks.size(); ++c) {
        const vp::Check &x = a.certificate.checks[c], &y = b.certificate.checks[c];
        EXPECT_EQ(x.kind, y.kind);
        EXPECT_EQ(x.other, y.other);
        EXPECT_EQ(x.verdict, y.verdict);
        EXPECT_EQ(x.worst, y.worst);
        EXPECT_EQ(x.limit, y.limit);
        EXPECT_EQ(x.margin, y.margin);
        EXPECT_EQ(x.time, y.time);
        EXPECT_EQ(x.note, y.note);
      }
      EXPECT_EQ(a.entry_angle, b.entry_angle);
      expect_same_curve(a.prediction, b.prediction);
      EXPECT_EQ(a.prediction_error, b.prediction_error);
      EXPECT_EQ(a.replan, b.replan);
      EXPECT_EQ(a.message, b.message);
      EXPECT_EQ(a.blocked_by, b.blocked_by);
      EXPECT_EQ(a.start_violated, b.start_violated);
    }
  }
  ASSERT_EQ(back.measurements.size(), r.measurements.size());
  for (std::size_t k = 0; k < r.measurements.size(); ++k) {
    EXPECT_EQ(back.measurements[k].state.time, r.measurements[k].state.time);
    EXPECT_EQ(back.measurements[k].available, r.measurements[k].available);
    EXPECT_EQ(back.measurements[k].state.position, r.measurements[k].state.position);
    EXPECT_EQ(back.measurements[k].state.heading, r.measurements[k].state.heading);
    EXPECT_EQ(back.measurements[k].state.speed, r.measurements[k].state.speed);
    EXPECT_EQ(back.measurements[k].state.turn_rate, r.measurements[k].state.turn_rate);
  }
  ASSERT_EQ(back.solves.size(), r.solves.size());
  for (std::size_t k = 0; k < r.solves.size(); ++k) {
    const vm::SolveEntry &a = r.solves[k], &b = back.solves[k];
    EXPECT_EQ(a.uav, b.uav);
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_EQ(a.time, b.time);
    EXPECT_EQ(a.wall_time, b.wall_time);
    EXPECT_EQ(a.iterations, b.iterations);
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.certified, b.certified);
    EXPECT_EQ(a.backend, b.backend);
    EXPECT_EQ(a.fallback, b.fallback);
  }
  EXPECT_EQ(back.metrics.min_separation, std::numeric_limits<double>::infinity());
  EXPECT_EQ(back.metrics.solve_time.p90, r.metrics.solve_time.p90);
  EXPECT_EQ(back.metrics.violations, 1);
  EXPECT_FALSE(back.metrics.all_certified);
  // Writing what was read gives the same bytes.
  EXPECT_EQ(io::mission_json(back, 0.5), json);
}

TEST(IoMission, TruthIsSampledOnARoundGrid) {
  const vm::MissionResult r = hand_built_mission();
  const std::string json = io::mission_json(r, 0.1);
  EXPECT_NE(json.find("[0.3, "), std::string::npos);
  EXPECT_EQ(json.find("0.30000000000000004"), std::string::npos);
  EXPECT_NE(json.find("[40.0, "), std::string::npos);  // the last sample is at T
}

TEST(IoMission, BadMissionFiles) {
  const std::string good = io::mission_json(hand_built_mission());
  const auto error = [](const std::string& text) -> std::string {
    try {
      io::parse_mission(text, "m.json");
    } catch (const io::InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << "parsed";
    return "";
  };
  const auto replaced = [&good](const std::string& from, const std::string& to) {
    std::string s = good;
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) s.replace(at, from.size(), to);
    return s;
  };
  std::string m = error("{\"schema\": ");
  EXPECT_EQ(m.rfind("m.json: not valid JSON", 0), 0u) << m;
  EXPECT_NE(m.find("line"), std::string::npos) << m;
  m = error(replaced("vigil.mission/1", "vigil.mission/2"));
  EXPECT_NE(m.find("schema"), std::string::npos) << m;
  m = error(replaced("\"flown_to\": 2.0", "\"flown_to\": \"late\""));
  EXPECT_NE(m.find("uavs[0].pieces[0].flown_to"), std::string::npos) << m;
  EXPECT_NE(m.find("'late'"), std::string::npos) << m;
  m = error(replaced("\"status\": \"success\"", "\"status\": \"great\""));
  EXPECT_NE(m.find("uavs[0].pieces[0].status"), std::string::npos) << m;
  m = error(replaced("\"separation_min\": 1.0", "\"separation_min\": -1.0"));
  EXPECT_EQ(m.rfind("m.json: ", 0), 0u) << m;
  EXPECT_NE(m.find("scenario: "), std::string::npos) << m;
  EXPECT_NE(m.find("uav.limits.separation_min"), std::string::npos) << m;
  m = error(replaced("\"speed_max\": 10.0", "\"speed_mx\": 10.0"));
  EXPECT_NE(m.find("scenario.uav.limits.speed_mx"), std::string::npos) << m;
  m = error(replaced("\"control_points\": [", "\"control_points\": [[1, 2, 3], "));
  EXPECT_NE(m.find("uavs[0].pieces[0].control_points[0]"), std::string::npos) << m;
  {
    std::string bad = good;
    const auto list = bad.find("\"camera\"", bad.find("\"blocked_by\": [\""));
    ASSERT_NE(list, std::string::npos);
    bad.replace(list, 8, "\"lens\"");
    m = error(bad);
  }
  EXPECT_NE(m.find("uavs[0].pieces[1].blocked_by[0]"), std::string::npos) << m;
  EXPECT_NE(m.find("'lens'"), std::string::npos) << m;
  // Files written before the planner's account was recorded still read.
  std::string old = good;
  for (const char* key : {"message", "blocked_by", "start_violated"}) {
    const auto at = old.find(std::string("\"") + key + "\"");
    ASSERT_NE(at, std::string::npos) << key;
    const auto line = old.rfind('\n', at);
    old.erase(line, old.find('\n', at) - line);
  }
  EXPECT_NO_THROW(io::parse_mission(old, "old.json"));
}

// ---- CSV and files -----------------------------------------------------------------------------

TEST(IoSamples, OneRowPerSampleAndEmptyCellsWhereNothingFlies) {
  const vm::MissionResult r = hand_built_mission();
  const std::string csv = io::samples_csv(r, 0.5);
  std::istringstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(
      header.rfind("t,uav0_x,uav0_y,uav0_speed,uav0_heading,uav0_turn_rate,uav0_kind,uav1_x", 0),
      0u);
  EXPECT_TRUE(header.ends_with(",uav2_kind,target_x,target_y")) << header;
  int rows = 0;
  for (std::string line; std::getline(in, line);) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 3 * 6 + 2) << line;
    if (line.rfind("0.5,", 0) == 0) {
      EXPECT_NE(line.find(",flight,"), std::string::npos) << line;
      EXPECT_NE(line.find(",,,,,,"), std::string::npos) << line;  // UAV 2 flies nothing
    }
    if (line.rfind("35,", 0) == 0) {
      EXPECT_NE(line.find(",fallback,"), std::string::npos) << line;
    }
  }
  EXPECT_EQ(rows, 81);
}

TEST(IoFiles, WriteAtomicallyReplacesTheFileAndLeavesNothingElse) {
  const auto dir =
      std::filesystem::temp_directory_path() /
      ("vigil_io_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto file = dir / "out.json";
  io::write_atomically(file, "first");
  io::write_atomically(file, std::string(100000, 'x') + "second");
  EXPECT_EQ(io::read_file(file), std::string(100000, 'x') + "second");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);
  try {
    io::write_atomically(dir / "missing" / "out.json", "x");
    FAIL() << "wrote into a missing directory";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "missing" / "out.json").string()),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "missing"));
  std::filesystem::remove_all(dir);
}
