#pragma once
/// \file
/// vigil's file formats (an edge layer: nothing below src/io includes this header).
///  - Scenario files (YAML): docs/scenario.md lists every key; the names of the portable
///    keys are fixed. Unknown keys, missing required keys, wrong types, non-finite numbers and
///    out-of-range values are errors that name the key path, the value and what is allowed.
///  - mission.json (schema "vigil.mission/1", docs/mission-schema.md): the resolved scenario,
///    every planned piece with its flown interval, control points, status and certificate, the
///    target truth and measurements, every solve and the metrics.
///  - CSV samples of the flown mission.
/// Every file is written atomically: to a temporary file in the same directory, then renamed.

#include <filesystem>
#include <stdexcept>
#include <string>

#include "vigil/mission/campaign.hpp"
#include "vigil/mission/mission.hpp"

namespace vigil::io {

/// A bad input file; what() names the file, the key path, the value and what is allowed.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parses a scenario from YAML text (JSON is YAML, so a mission.json "scenario" object parses
/// too). `origin` names the source in messages. Throws InputError; the result passed validate().
mission::Scenario parse_scenario(const std::string& text, const std::string& origin = "scenario");
/// Reads and parses a scenario file (InputError also when it cannot be read).
mission::Scenario load_scenario(const std::filesystem::path& path);

/// The resolved scenario as JSON text with exactly the scenario file's keys (every default
/// filled in), so that parse_scenario(scenario_json(s)) == s.
std::string scenario_json(const mission::Scenario& scenario);

/// mission.json text. `truth_period`: step of the sampled target truth, s.
std::string mission_json(const mission::MissionResult& result, double truth_period = 0.1);
/// Reads mission.json text back (scenario, pieces, measurements, solves and the metrics as
/// written; the target truth is not read: rebuild it from the scenario). Throws InputError.
mission::MissionResult parse_mission(const std::string& text,
                                     const std::string& origin = "mission.json");

/// CSV of the flown mission sampled every `period` s: t, then per UAV x, y, speed, heading,
/// turn rate, kind; then the true target x, y.
std::string samples_csv(const mission::MissionResult& result, double period = 0.1);

/// A 64-bit fingerprint (FNV-1a) of the resolved scenario (scenario_json): a campaign's JSON lines
/// carry it, so that resuming refuses a file written for another scenario.
std::uint64_t scenario_fingerprint(const mission::Scenario& scenario);

/// One campaign mission as one line of JSON (no newline; schema "vigil.campaign/1",
/// docs/campaign.md): seed, outcome, the varied values, metrics, margins, fallbacks, coverage gaps
/// with their reasons and the dense re-check.
std::string campaign_line(const mission::CampaignRecord& record, std::uint64_t fingerprint);
/// Reads a line written by campaign_line back (every field it writes); `fingerprint` receives the
/// line's. Throws InputError naming `origin` (e.g. "runs.jsonl:12").
mission::CampaignRecord parse_campaign_line(const std::string& line, const std::string& origin,
                                            std::uint64_t* fingerprint = nullptr);

/// A campaign's summary as JSON text (FILE.summary.json): the counts, gaps by cause, fallbacks,
/// dense re-check totals and the worst cases with their seeds.
std::string campaign_summary_json(const mission::CampaignSummary& summary);

/// Writes `content` to `path` atomically (temporary file + rename). Throws std::runtime_error
/// naming the path on failure.
void write_atomically(const std::filesystem::path& path, const std::string& content);
/// Reads a whole file. Throws InputError naming the path on failure.
std::string read_file(const std::filesystem::path& path);

}  // namespace vigil::io
