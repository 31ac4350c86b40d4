#pragma once
/// \file
/// Campaigns: many missions of one scenario file, one per seed, each a pure function of (scenario,
/// seed). For each mission: the seed-derived variation of the scenario (`vary`), why coverage was
/// missed where it was (`coverage_gaps`), an independent dense re-check of every flown piece
/// (`dense_recheck`), and the whole record (`run_campaign_mission`) that `vigil campaign` writes
/// as one JSON line. Nothing here does I/O or keeps state: missions of a campaign may run in
/// parallel threads and give the same record whatever the thread.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "vigil/mission/mission.hpp"

namespace vigil::mission {

/// The scenario of one campaign mission: `base` with `seed` as its seed and its `variations`
/// drawn from `Rng(seed, streams::kVariations)` (docs/scenario.md lists the order of the draws),
/// and the variations cleared, so that the result is a concrete scenario that runs as written.
/// A pure function: the same (base, seed) always gives the same scenario. The result is not
/// validated (the caller reports a varied scenario that validate() refuses).
Scenario vary(const Scenario& base, std::uint64_t seed);

/// Why part of one monitoring window was not covered by a certified monitoring piece.
struct CoverageGap {
  int slot = 0, uav = 0;        ///< the window and the UAV it belongs to
  double from = 0.0, to = 0.0;  ///< s, the window (within [t_1, T])
  double missed = 0.0;          ///< s of it without a certified monitoring piece
  /// What was flown instead: "fallback_safe" (a certified safe piece without the monitoring
  /// objective), "no_safe_plan" (an uncertified least-bad candidate) or "none".
  std::string fallback;
  /// Which plan failed: "flight" (the UAV did not reach the outer circle in time, so the window
  /// started off the circle) or "monitoring" (the camera cone could not be certified).
  std::string stage;
  double planned_at = 0.0;  ///< s, when the failing plan was made
  /// The cause, one of: "target_outran" (the true target was at least as fast as the UAVs'
  /// speed_max), "target_turned_faster" (the target turned faster than turn_rate_max),
  /// "out_of_reach" (a flight's hand-off point was farther than speed_max allows in the time
  /// left), "tight_schedule" (a flight's hand-off needed more than 60 % of that: the budget the
  /// entry-angle draw deems comfortable), "no_certified_plan" (none of these: the planner found no
  /// certified piece), "unexplained" (no fallback was flown for the window).
  std::string cause;
  /// What blocked the failing plan, from the planner (Piece::blocked_by): "start state violates
  /// camera", "not certified: no_fly, separation", or "no candidate" (no solve returned a point).
  std::string blocked;
  double target_speed = 0.0;      ///< m/s, the true target's highest speed over the failing plan
  double target_turn_rate = 0.0;  ///< rad/s, its highest |turn rate| there
  /// One sentence with the above, for people.
  std::string reason;
};

/// What blocked a piece the planner did not certify as asked (see CoverageGap::blocked).
std::string blocked_text(const Piece& piece);
/// "<flight|monitoring> <fallback_safe|no_safe_plan>: <blocked_text>" of a fallback piece.
std::string fallback_cause(const Piece& piece);

/// Every window (slot) of the mission with less than full coverage, with its reason. Empty when
/// the coverage is 1.
std::vector<CoverageGap> coverage_gaps(const MissionResult& result,
                                       const target::TargetMotion& motion);

/// Dense re-check of every flown part of every piece, independent of the certificate's
/// algorithms: sampled every `step` s (and at both ends of each flown part), the speed, turn rate,
/// separation from the other UAVs, distance to the prediction the piece was planned with (no-fly
/// radius plus the prediction's error bound) and, for monitoring pieces, the camera cone.
struct DenseRecheck {
  long long samples = 0;
  /// Flown parts whose audit certificate holds but a sample violates it (must be 0).
  int violations = 0;
  /// Flown parts whose audit certificate does not hold (uncertified candidates that were flown).
  int uncertified = 0;
  /// Sampled extremes over the mission: m/s, m/s, rad/s, m, m (to the planned prediction minus
  /// the no-fly radius and its error bound: ≥ 0 when the no-fly zone was respected).
  double min_speed = 0.0, max_speed = 0.0, max_turn_rate = 0.0, min_separation = 0.0,
         min_no_fly_margin = 0.0;
  std::vector<std::string> failures;  ///< the first few violations, one line each
};
DenseRecheck dense_recheck(const MissionResult& result, const Audit& audit, double step = 1e-3);

/// Fallbacks flown, by what was planned and what was flown instead.
struct FallbackCounts {
  int flight_safe = 0, flight_no_safe_plan = 0;          ///< flights
  int monitoring_safe = 0, monitoring_no_safe_plan = 0;  ///< monitoring pieces
  int previous_kept = 0;  ///< replans that kept the certified piece being flown
  /// Fallbacks flown by cause (`fallback_cause`): "flight fallback_safe: not certified:
  /// separation", "monitoring no_safe_plan: start state violates no_fly", … → count.
  std::map<std::string, int> by_cause;
  int total() const {
    return flight_safe + flight_no_safe_plan + monitoring_safe + monitoring_no_safe_plan;
  }
};

/// Certified margins of a mission (the metrics' certified extremes against the limits; ≥ 0 when
/// the limits hold): speed_min, speed_max, turn rate, separation (m/s, m/s, rad/s, m) and the
/// distance to the true target minus the no-fly radius (m; the truth can differ from the
/// prediction the pieces were certified against, so this one may be negative with noise).
struct Margins {
  double speed_min = 0.0, speed_max = 0.0, turn_rate = 0.0, separation = 0.0, target_distance = 0.0;
};

/// Everything `vigil campaign` records about one mission.
struct CampaignRecord {
  std::uint64_t seed = 0;
  /// "flown": the mission ran; "rejected": the varied scenario failed validate() (message says
  /// why); "failed": the simulation threw (message says what).
  std::string outcome = "flown";
  std::string message;
  int uavs = 0;
  /// The varied values (whether or not they were drawn): limits, window, target.
  double speed_min = 0.0, speed_max = 0.0, turn_rate_max = 0.0, separation_min = 0.0, window = 0.0;
  bool random_target = false;
  double random_turn_rate_max = 0.0, random_speed_max = 0.0, position_noise = 0.0;
  Metrics metrics;  ///< when flown
  Margins margins;
  FallbackCounts fallbacks;
  std::vector<CoverageGap> gaps;
  DenseRecheck dense;
};

/// Varies `base` for `seed`, validates it, runs the mission, audits it, re-checks it densely
/// every `dense_step` s and explains every coverage gap. Never throws for a bad varied scenario
/// or a failing simulation: they are the record's outcome. `cancel` (optional) is polled after
/// each simulated event; when it returns true the mission is abandoned and nullopt returned.
std::optional<CampaignRecord> run_campaign_mission(const Scenario& base, std::uint64_t seed,
                                                   double dense_step = 1e-3,
                                                   const std::function<bool()>& cancel = {});

}  // namespace vigil::mission

namespace vigil::mission {

/// What a campaign's records add up to (`vigil campaign` prints it and writes FILE.summary.json).
struct CampaignSummary {
  long long missions = 0, flown = 0, rejected = 0, failed = 0;
  long long full_coverage = 0;  ///< flown missions with coverage 1
  long long with_gaps = 0;      ///< flown missions with coverage < 1 (each gap has a reason)
  long long unexplained = 0;    ///< coverage < 1 without a gap, or a gap of cause "unexplained"
  std::vector<std::pair<std::string, long long>> gaps_by_cause;  ///< cause → windows
  FallbackCounts fallbacks;                                      ///< summed
  long long dense_samples = 0, dense_violations = 0, uncertified_pieces = 0;
  /// One entry per margin (speed_min, speed_max, turn_rate, separation, target_distance) and
  /// "coverage": the `worst` smallest values with their seeds.
  struct Worst {
    std::string what;
    std::vector<std::pair<double, std::uint64_t>> cases;
  };
  std::vector<Worst> worst;
  std::vector<std::pair<std::uint64_t, std::string>> rejections, failures;  ///< first few
};

/// Adds up `records` (any order; the result is the same for any order of the same records).
CampaignSummary summarize(std::vector<CampaignRecord> records, int worst = 5);

}  // namespace vigil::mission
