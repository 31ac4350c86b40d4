// Campaigns (mission/campaign.hpp, io campaign lines): the scenario file's variations, vary()'s
// purity, the independence of a record from the thread that made it, and a randomised campaign
// (examples/scenarios/campaign.yaml: 2-8 UAVs, random limits, random target motion with turns
// faster than the UAVs can follow, measurement noise) in which no certified flown piece fails the
// dense re-check, nothing escapes as an exception, and every coverage miss has its reason.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <thread>

#include "vigil/io/io.hpp"
#include "vigil/mission/campaign.hpp"

namespace vm = vigil::mission;
namespace io = vigil::io;

namespace {

const std::filesystem::path kCampaign =
    std::filesystem::path(VIGIL_SOURCE_DIR) / "examples/scenarios/campaign.yaml";

#ifdef VIGIL_POISON_WORKSPACES  // the sanitizer build: a few missions only
constexpr std::uint64_t kMissions = 3;
#else
constexpr std::uint64_t kMissions = 30;
#endif

std::string line_of(vm::CampaignRecord r) {
  r.metrics.wall_time = 0.0;
  return io::campaign_line(r, 0);
}

}  // namespace

TEST(CampaignVariations, ParseRoundTripAndDefaults) {
  const vm::Scenario s = io::load_scenario(kCampaign);
  const auto& v = s.variations;
  ASSERT_TRUE(v.uavs);
  EXPECT_EQ((*v.uavs)[0], 2);
  EXPECT_EQ((*v.uavs)[1], 8);
  EXPECT_EQ(v.start_jitter, 20.0);
  ASSERT_TRUE(v.random_turn_rate_max);
  EXPECT_EQ(v.random_turn_rate_max->hi, 1.5);
  EXPECT_FALSE(v.target_speed == std::nullopt);
  EXPECT_FALSE(v.latency == std::nullopt);
  const std::string json = io::scenario_json(s);
  EXPECT_NE(json.find("\"variations\""), std::string::npos);
  const vm::Scenario back = io::parse_scenario(json, "back.json");
  EXPECT_TRUE(back.variations == s.variations);
  EXPECT_EQ(io::scenario_json(back), json);
  // Without variations the resolved scenario has no such section.
  EXPECT_EQ(io::scenario_json(vm::paper_scenario(2)).find("variations"), std::string::npos);
}

TEST(CampaignVariations, ErrorsNameTheKeyAndTheAllowedRange) {
  const std::string base = io::read_file(kCampaign);
  const auto message = [&](const std::string& from, const std::string& to) {
    std::string text = base;
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    try {
      io::parse_scenario(text, "c.yaml");
    } catch (const io::InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const auto has = [](const std::string& m, const std::string& what) {
    return m.find(what) != std::string::npos;
  };
  std::string m = message("uavs: [2, 8]", "uavs: [2, 80]");
  EXPECT_TRUE(has(m, "variations.uavs[1]") && has(m, "[2, 64]")) << m;
  m = message("uavs: [2, 8]", "uavs: [8, 2]");
  EXPECT_TRUE(has(m, "variations.uavs = [8, 2]") && has(m, "lo <= hi")) << m;
  m = message("speed_max: [8, 12]", "speed_max: [12, 8]");
  EXPECT_TRUE(has(m, "c.yaml:") && has(m, "variations.limits.speed_max = [12, 8]")) << m;
  m = message("stop_probability: [0, 0.3]", "stop_probability: [0, 3]");
  EXPECT_TRUE(has(m, "variations.random_target.stop_probability") && has(m, "[0, 1]")) << m;
  m = message("probability: 0.8", "probability: 2");
  EXPECT_TRUE(has(m, "variations.random_target.probability = 2")) << m;
  m = message("start_jitter: 20", "start_jiter: 20");
  EXPECT_TRUE(has(m, "did you mean 'start_jitter'")) << m;
  m = message("window: [10, 20]", "window: [10, 20, 30]");
  EXPECT_TRUE(has(m, "variations.monitoring.window") && has(m, "[lo, hi]")) << m;
  m = message("heading_jitter: 3.14159", "heading_jitter: 4");
  EXPECT_TRUE(has(m, "variations.heading_jitter = 4 rad") && has(m, "[0, pi]")) << m;
}

TEST(CampaignVariations, VaryIsAPureFunctionOfScenarioAndSeed) {
  const vm::Scenario base = io::load_scenario(kCampaign);
  const vm::Scenario a = vm::vary(base, 17), b = vm::vary(base, 17), c = vm::vary(base, 18);
  EXPECT_EQ(io::scenario_json(a), io::scenario_json(b));
  EXPECT_NE(io::scenario_json(a), io::scenario_json(c));
  EXPECT_EQ(a.seed, 17u);
  EXPECT_TRUE(a.variations.empty());  // concrete: runs as written
  // Across seeds every declared key varies within its range.
  std::map<size_t, int> counts;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    const vm::Scenario s = vm::vary(base, seed);
    ++counts[s.uavs.size()];
    EXPECT_GE(s.limits.speed_max, 8.0);
    EXPECT_LE(s.limits.speed_max, 12.0);
    EXPECT_GE(s.monitoring.window, 10.0);
    EXPECT_LE(s.monitoring.window, 20.0);
    EXPECT_LE(s.measurement.latency, 0.5);
    if (s.target.random.enabled) {
      EXPECT_LE(s.target.random.turn_rate_max, 1.5);
    }
  }
  EXPECT_EQ(counts.begin()->first, 2u);
  EXPECT_EQ(counts.rbegin()->first, 8u);
  EXPECT_EQ(counts.size(), 7u);
  // No variations: only the seed changes.
  vm::Scenario plain = vm::paper_scenario(2);
  vm::Scenario varied = vm::vary(plain, 5);
  plain.seed = 5;
  EXPECT_EQ(io::scenario_json(varied), io::scenario_json(plain));
}

TEST(Campaign, ARecordDoesNotDependOnTheThreadThatMadeIt) {
  const vm::Scenario base = io::load_scenario(kCampaign);
  constexpr std::uint64_t kSeeds = 4;
  std::vector<std::string> sequential, parallel(kSeeds);
  for (std::uint64_t s = 1; s <= kSeeds; ++s)
    sequential.push_back(line_of(*vm::run_campaign_mission(base, s)));
  {
    // Two threads, seeds interleaved in the other order (each thread's caches warm differently).
    std::vector<std::jthread> threads;
    for (int w = 0; w < 2; ++w)
      threads.emplace_back([&, w] {
        for (std::uint64_t s = kSeeds - w; s >= 1 && s <= kSeeds; s -= 2)
          parallel[s - 1] = line_of(*vm::run_campaign_mission(base, s));
      });
  }
  for (std::uint64_t s = 0; s < kSeeds; ++s) EXPECT_EQ(sequential[s], parallel[s]) << s + 1;
}

TEST(Campaign, LinesReadBack) {
  const vm::Scenario base = io::load_scenario(kCampaign);
  for (std::uint64_t seed : {1u, 17u, 33u}) {
    const vm::CampaignRecord r = *vm::run_campaign_mission(base, seed);
    const std::string line = io::campaign_line(r, 0x0123456789abcdefull);
    EXPECT_EQ(line.find('\n'), std::string::npos);
    std::uint64_t fp = 0;
    const vm::CampaignRecord back = io::parse_campaign_line(line, "c.jsonl:1", &fp);
    EXPECT_EQ(fp, 0x0123456789abcdefull);
    EXPECT_EQ(io::campaign_line(back, fp), line);
  }
  try {
    io::parse_campaign_line("{\"schema\":\"vigil.campaign/1\",\"seed\":1", "c.jsonl:7");
    FAIL() << "a partial line was accepted";
  } catch (const io::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("c.jsonl:7: ", 0), 0u) << e.what();
  }
}

TEST(Campaign, CancelAbandonsTheMission) {
  const vm::Scenario base = io::load_scenario(kCampaign);
  EXPECT_FALSE(vm::run_campaign_mission(base, 1, 1e-3, [] { return true; }));
}

TEST(Campaign, RandomisedCampaignIsSafeAndExplainsEveryMiss) {
  const vm::Scenario base = io::load_scenario(kCampaign);
  std::vector<vm::CampaignRecord> records(kMissions);
  {
    // `next` before `threads`: the threads join when `threads` is destroyed, and must still find
    // `next` then (destroyed first, it was a stack-use-after-scope that clang's ASan reports).
    std::atomic<std::uint64_t> next{0};
    std::vector<std::jthread> threads;
    for (int w = 0; w < 2; ++w)
      threads.emplace_back([&] {
        for (std::uint64_t k = next++; k < kMissions; k = next++)
          records[k] = *vm::run_campaign_mission(base, 1000 + k);
      });
  }
  int flown = 0, failed = 0, gaps = 0;
  for (const auto& r : records) {
    SCOPED_TRACE("seed " + std::to_string(r.seed));
    EXPECT_TRUE(r.outcome == "flown" || r.outcome == "rejected" || r.outcome == "failed");
    if (r.outcome != "flown") {
      EXPECT_FALSE(r.message.empty());  // rejected or failed: always with its reason
      failed += r.outcome == "failed";
      // A mission that stops does so on the documented path (docs/mission.md, Fallbacks): a state
      // from which nothing can be planned, named with the UAV, the time and the state.
      if (r.outcome == "failed") {
        EXPECT_NE(r.message.find("the planner returned no"), std::string::npos) << r.message;
      }
      continue;
    }
    ++flown;
    // No certified flown piece violates anything at 1 ms sampling.
    EXPECT_EQ(r.dense.violations, 0) << (r.dense.failures.empty() ? "" : r.dense.failures[0]);
    EXPECT_GT(r.dense.samples, 0);
    // Uncertified pieces flown are exactly the least-bad candidates the metrics count.
    EXPECT_EQ(r.dense.uncertified, r.metrics.violations);
    if (r.metrics.coverage < 1.0 - 1e-12) {
      EXPECT_FALSE(r.gaps.empty());
    } else {
      EXPECT_TRUE(r.gaps.empty());
    }
    double missed = 0.0;
    for (const auto& g : r.gaps) {
      ++gaps;
      missed += g.missed;
      EXPECT_NE(g.cause, "unexplained") << g.reason;
      EXPECT_NE(g.fallback, "none") << g.reason;
      EXPECT_TRUE(g.stage == "flight" || g.stage == "monitoring") << g.reason;
      EXPECT_FALSE(g.reason.empty());
      EXPECT_FALSE(g.blocked.empty()) << g.reason;  // what the planner could not certify
    }
    // Every fallback flown has its cause.
    int by_cause = 0;
    for (const auto& [cause, n] : r.fallbacks.by_cause) {
      EXPECT_NE(cause.find(": "), std::string::npos) << cause;
      by_cause += n;
    }
    EXPECT_EQ(by_cause, r.fallbacks.total());
    // The gaps add up to what the coverage misses.
    const double t1 = base.monitoring.first_start, T = base.duration;
    EXPECT_NEAR(missed, (1.0 - r.metrics.coverage) * (T - t1), 1e-6);
  }
  EXPECT_GT(flown, 0);
  // Every piece ends in a state the next piece can start from (FormulationOptions::
  // end_speed_horizon, the flights' steady hand-off), so no mission stops.
  EXPECT_EQ(failed, 0);
  RecordProperty("flown", flown);
  RecordProperty("failed", failed);
  RecordProperty("gaps", gaps);
  const vm::CampaignSummary s = vm::summarize(records);
  EXPECT_EQ(s.missions, static_cast<long long>(kMissions));
  EXPECT_EQ(s.dense_violations, 0);
  EXPECT_EQ(s.unexplained, 0);
}

// Found by the first campaign: with a window like 11.068 s, slot_start(k) + T_Δ differed from
// slot_start(k + 1) by an ulp, and the one-ulp overlap of consecutive windows on the fleet board
// made the clearance split throw (Curve::restrict: empty interval).
TEST(CampaignRegressions, ConsecutiveWindowsShareTheirEndPointsExactly) {
  const vm::Schedule schedule(5, 30.0, 11.068074967473168, 120.0);
  for (int k = 0; k + 1 < schedule.slots(); ++k)
    EXPECT_EQ(schedule.slot_end(k), schedule.slot_start(k + 1)) << k;
  vm::Scenario s = vm::paper_scenario(2);
  s.monitoring.window = 11.068074967473168;
  const vm::MissionResult r = vm::run_mission(s);
  EXPECT_TRUE(r.metrics.all_certified);
}

// Found by the first campaign: a target turning at 1.2 rad/s over a 40 s flight; no polynomial of
// max_degree fits E[p], the fit's certified bound reached hundreds of metres and the no-fly
// radius exceeded the outer circle (12 of 40 missions aborted). E[p] is a circle of radius v/|ω|:
// the prediction is its centre, certified within the radius.
TEST(CampaignRegressions, FastTurningTargetPredictionStaysWithinItsCircle) {
  vigil::target::Measurement m;
  m.state.position = {25.0, 25.0};
  m.state.heading = 0.3;
  m.state.speed = 3.0;
  m.state.turn_rate = 1.2;
  const vigil::target::PredictionOptions o;
  const auto pred = vigil::target::predict(m, 2.0, 42.0, o);
  const double radius = 3.0 / 1.2;
  EXPECT_LE(pred.error_bound, radius * (1 + 1e-9));
  for (int k = 0; k <= 4000; ++k) {
    const double t = 2.0 + 40.0 * k / 4000;
    const Eigen::Vector2d truth = vigil::target::expected_position(m, t, o);
    EXPECT_LE((pred.curve(t) - truth).norm(), pred.error_bound) << t;
  }
}

// Found by the 10 000-mission campaign: four missions stopped with "start state violates
// speed_min / speed_max". Three followed a certified but unconverged monitoring piece that ended
// braking or speeding up hard near a speed bound (the end-speed horizon is a constraint of the
// formulation, not of the certificate), one a least-bad fallback that did the same. The planner
// now accepts only pieces whose end the next piece can start from.
TEST(CampaignRegressions, NoMissionStopsAfterAPieceThatEndsTowardsASpeedBound) {
  const vm::Scenario base = io::load_scenario(kCampaign);
  for (std::uint64_t seed : {4596u, 4939u, 7035u, 8484u}) {
    const vm::CampaignRecord r = *vm::run_campaign_mission(base, seed);
    EXPECT_EQ(r.outcome, "flown") << seed << ": " << r.message;
    EXPECT_EQ(r.dense.violations, 0) << seed;
  }
}

// Found when the planner's solver tolerance changed (tests/cli/campaign.yaml, seed 105): UAV 2's
// flight, planned at t = 1 s against UAV 1's flight ending at 40 s, passed 0.8 s later through
// where UAV 1 starts its window, and no monitoring piece from UAV 1's hand-off state could keep
// D_s from it (a window lost, a piece flown uncertified). Planners now also keep clear of each
// other UAV's predicted continuation (monitoring.continuation_horizon) and, at a hand-off instant,
// the UAV starting its window plans before the one leaving it.
TEST(CampaignRegressions, AFlightKeepsClearOfWhereAnotherUavStartsItsWindow) {
  const vm::Scenario base =
      io::load_scenario(std::filesystem::path(VIGIL_SOURCE_DIR) / "tests/cli/campaign.yaml");
  const vm::CampaignRecord r = *vm::run_campaign_mission(base, 105);
  ASSERT_EQ(r.outcome, "flown") << r.message;
  EXPECT_EQ(r.metrics.coverage, 1.0);
  EXPECT_EQ(r.dense.uncertified, 0);
  EXPECT_EQ(r.dense.violations, 0);
  EXPECT_GE(r.metrics.min_separation, base.limits.separation_min);
}
