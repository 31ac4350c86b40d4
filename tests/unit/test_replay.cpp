// The replay page (replay/replay.hpp): its embedded JSON parses back and holds exactly the
// mission's pieces (the page's evaluation of them equals the library's Curve), the target truth
// within its rounding, the scenario's geometry; the page is small, fetches nothing, is the same
// bytes every time; bad options are refused with a message naming the option.
// The page's JavaScript itself is tested in a real browser: tests/browser/replay_test.js.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "vigil/io/io.hpp"
#include "vigil/replay/replay.hpp"

namespace vm = vigil::mission;
namespace vt = vigil::target;
namespace vr = vigil::replay;
using vigil::bernstein::Curve2d;
using Json = nlohmann::json;

namespace {

/// Scenario 2 of the paper (examples/scenarios/scenario2.yaml), flown once for every test.
struct Flown {
  vm::MissionResult result;
  vt::TargetMotion motion;
};

const Flown& scenario2() {
  static const Flown flown = [] {
    const vm::Scenario s = vigil::io::load_scenario(std::filesystem::path(VIGIL_SOURCE_DIR) /
                                                    "examples" / "scenarios" / "scenario2.yaml");
    vm::MissionResult r = vm::run_mission(s);
    vt::TargetMotion motion(s.target, s.duration, s.seed);
    return Flown{std::move(r), std::move(motion)};
  }();
  return flown;
}

/// The JSON embedded in the page's <script id="vigil-data"> element.
Json embedded_data(const std::string& page) {
  const std::string open = "<script type=\"application/json\" id=\"vigil-data\">";
  const std::size_t from = page.find(open);
  EXPECT_NE(from, std::string::npos);
  const std::size_t begin = from + open.size();
  const std::size_t end = page.find("</script>", begin);
  EXPECT_NE(end, std::string::npos);
  return Json::parse(page.substr(begin, end - begin));
}

Curve2d curve_of(const Json& cps, double t0, double tf) {
  Eigen::Matrix<double, 2, Eigen::Dynamic> cp(2, cps.size());
  for (std::size_t k = 0; k < cps.size(); ++k) {
    cp(0, static_cast<Eigen::Index>(k)) = cps[k][0].get<double>();
    cp(1, static_cast<Eigen::Index>(k)) = cps[k][1].get<double>();
  }
  return Curve2d(cp, t0, tf);
}

}  // namespace

TEST(Replay, EmbeddedDataHoldsThePiecesExactly) {
  const Flown& f = scenario2();
  const Json d = embedded_data(vr::html(f.result, f.motion));
  EXPECT_EQ(d["schema"], "vigil.replay/1");
  EXPECT_EQ(d["duration"].get<double>(), 120.0);
  ASSERT_EQ(d["uavs"].size(), f.result.uavs.size());
  int replans = 0;
  for (std::size_t i = 0; i < f.result.uavs.size(); ++i) {
    const auto& pieces = f.result.uavs[i];
    const Json& jp = d["uavs"][i]["pieces"];
    ASSERT_EQ(jp.size(), pieces.size()) << "uav " << i;
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      const vm::Piece& p = pieces[k];
      const Json& j = jp[k];
      EXPECT_EQ(j["t0"].get<double>(), p.t0);
      EXPECT_EQ(j["tf"].get<double>(), p.tf);
      EXPECT_EQ(j["planned_at"].get<double>(), p.planned_at);
      EXPECT_EQ(j["flown_from"].get<double>(), p.flown_from);
      EXPECT_EQ(j["flown_to"].get<double>(), p.flown_to);
      EXPECT_EQ(j["replan"].get<bool>(), p.replan);
      EXPECT_EQ(j["kind"], vm::to_string(p.kind));
      replans += p.replan ? 1 : 0;
      // Control points at full precision: the page evaluates the very polynomial that was flown.
      const Curve2d c = curve_of(j["cp"], j["t0"].get<double>(), j["tf"].get<double>());
      ASSERT_EQ(c.degree(), p.trajectory.degree());
      EXPECT_EQ(c.control_points(), p.trajectory.control_points());
      for (int s = 0; s <= 50; ++s) {
        const double t = p.t0 + (p.tf - p.t0) * s / 50.0;
        EXPECT_EQ(c(t), p.trajectory(t)) << "uav " << i << " piece " << k << " t " << t;
        EXPECT_EQ(c.derivative_at(t), p.trajectory.derivative_at(t));
      }
    }
  }
  EXPECT_EQ(replans, f.result.metrics.replans);
  EXPECT_GT(replans, 0);  // scenario 2 replans at t = 1 s: the page has something to highlight
}

TEST(Replay, EmbeddedDataHoldsTheTargetAndTheScenario) {
  const Flown& f = scenario2();
  const vm::Scenario& s = f.result.scenario;
  const Json d = embedded_data(vr::html(f.result, f.motion));
  const Json& samples = d["target"]["samples"];
  ASSERT_EQ(samples.size(), 1201u);  // every 0.1 s on [0, 120]
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const double t = samples[k][0].get<double>();
    EXPECT_NEAR(t, 0.1 * static_cast<double>(k), 1e-9);
    const vt::TargetState truth = f.motion.at(t);
    EXPECT_NEAR(samples[k][1].get<double>(), truth.position.x(), 0.005 + 1e-12);
    EXPECT_NEAR(samples[k][2].get<double>(), truth.position.y(), 0.005 + 1e-12);
    EXPECT_NEAR(samples[k][3].get<double>(), truth.heading, 0.0005 + 1e-12);
  }
  EXPECT_EQ(d["camera_half_angle"].get<double>(), s.camera_half_angle);
  EXPECT_EQ(d["monitoring"]["no_fly_radius"].get<double>(), s.monitoring.no_fly_radius);
  EXPECT_EQ(d["monitoring"]["outer_radius"].get<double>(), s.monitoring.outer_radius);
  EXPECT_EQ(d["limits"]["separation_min"].get<double>(), s.limits.separation_min);
  EXPECT_EQ(d["limits"]["speed_max"].get<double>(), s.limits.speed_max);
  EXPECT_EQ(d["limits"]["turn_rate_max"].get<double>(), s.limits.turn_rate_max);
  // Windows tile [t_1, T]: 9 slots of 10 s from 30 s, owned by UAV k mod 3.
  const Json& w = d["windows"];
  ASSERT_EQ(w.size(), 9u);
  for (std::size_t k = 0; k < w.size(); ++k) {
    EXPECT_EQ(w[k][0].get<double>(), 30.0 + 10.0 * static_cast<double>(k));
    EXPECT_EQ(w[k][1].get<double>(), 40.0 + 10.0 * static_cast<double>(k));
    EXPECT_EQ(w[k][2].get<int>(), static_cast<int>(k % 3));
  }
  EXPECT_EQ(d["metrics"]["replans"].get<int>(), f.result.metrics.replans);
  EXPECT_FALSE(d["metrics"].contains("wall_time"));  // deterministic: no wall-clock field
}

TEST(Replay, PageIsSmallSelfContainedAndDeterministic) {
  const Flown& f = scenario2();
  const std::string page = vr::html(f.result, f.motion);
  EXPECT_LT(page.size(), 1000000u);  // the issue's bound for a 120 s mission
  EXPECT_EQ(page.find("http://"), std::string::npos);
  EXPECT_EQ(page.find("https://"), std::string::npos);
  for (const char* fetch : {"fetch(", "XMLHttpRequest", "import(", " src=\"", "<link rel=\"style"})
    EXPECT_EQ(page.find(fetch), std::string::npos) << fetch;
  // Every template marker was replaced, uPlot and the page's script are in.
  EXPECT_EQ(page.find("<!--@"), std::string::npos);
  EXPECT_NE(page.find("var uPlot="), std::string::npos);
  EXPECT_NE(page.find("window.vigilReplay"), std::string::npos);
  EXPECT_NE(page.find("Permission is hereby granted"), std::string::npos);  // uPlot's licence
  EXPECT_NE(page.find("<title>vigil replay — scenario2</title>"), std::string::npos);
  EXPECT_EQ(vr::html(f.result, f.motion), page);

  // The wall clock does not reach the page.
  vm::MissionResult other = f.result;
  other.metrics.wall_time += 1.0;
  other.metrics.planning_wall_time += 1.0;
  for (auto& s : other.solves) s.wall_time += 1.0;
  EXPECT_EQ(vr::html(other, f.motion), page);
}

TEST(Replay, TextFromTheScenarioCannotEndTheScriptElement) {
  const Flown& f = scenario2();
  vm::MissionResult r = f.result;
  r.scenario.name = "a</script><script>alert(1)</script> & <b>";
  const std::string page = vr::html(r, f.motion);
  const Json d = embedded_data(page);  // the element ends where it should
  EXPECT_EQ(d["name"], r.scenario.name);
  EXPECT_EQ(page.find("alert(1)</script>"), std::string::npos);
  EXPECT_NE(page.find("<title>vigil replay — a&lt;/script&gt;"), std::string::npos);
}

TEST(Replay, OptionsAreValidated) {
  const Flown& f = scenario2();
  vr::ReplayOptions o;
  EXPECT_FALSE(o.validate(120.0).has_value());

  o.target_period = 0.0;
  ASSERT_TRUE(o.validate(120.0).has_value());
  EXPECT_EQ(*o.validate(120.0), "target_period: 0 s must be > 0");
  EXPECT_THROW(vr::html(f.result, f.motion, o), std::invalid_argument);

  o = {};
  o.history_period = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(o.validate(120.0).value_or(""), "history_period: nan s must be > 0");
  o = {};
  o.history_period = 1e-5;
  EXPECT_NE(o.validate(120.0).value_or("").find("history_period: 1e-05 s gives more than 10^6"),
            std::string::npos);
  o = {};
  o.position_resolution = -0.01;
  EXPECT_EQ(o.validate(120.0).value_or(""), "position_resolution: -0.01 m must be > 0");

  // A coarser target sampling gives a smaller page with the same pieces.
  o = {};
  o.target_period = 1.0;
  const Json d = Json::parse(vr::data_json(f.result, f.motion, o));
  EXPECT_EQ(d["target"]["samples"].size(), 121u);
  EXPECT_LT(vr::html(f.result, f.motion, o).size(), vr::html(f.result, f.motion).size());
}
