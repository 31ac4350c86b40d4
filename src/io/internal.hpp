#pragma once
/// \file
/// Pieces shared by the readers and writers of src/io (not installed, not included outside it).

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vigil/io/io.hpp"

namespace vigil::io::detail {

using Json = nlohmann::ordered_json;

/// Shortest round-trip text of v, for messages.
inline std::string num(double v) {
  return vigil::bernstein::detail::format_number(v);
}

// ---- names of enumerations in the file formats -------------------------------------------------
// The files spell enumerations with these names (never with a C++ to_string, so that the formats
// do not change when a log message does). Parsing accepts exactly these spellings (plus, for the
// back ends, planner::to_string's).

const char* kind_name(mission::PieceKind k);
std::optional<mission::PieceKind> parse_kind(std::string_view s);
const char* spread_name(target::Spread::Kind k);
std::optional<target::Spread::Kind> parse_spread(std::string_view s);
const char* backend_name(planner::Backend b);
std::optional<planner::Backend> parse_backend(std::string_view s);
/// planner::to_string's names.
std::optional<planner::PlanStatus> parse_plan_status(std::string_view s);
/// solver::to_string's names.
std::optional<solver::Status> parse_solver_status(std::string_view s);
/// problems::to_string's names.
std::optional<problems::ConstraintKind> parse_constraint(std::string_view s);
/// bernstein::to_string's names.
std::optional<bernstein::Verdict> parse_verdict(std::string_view s);

/// The allowed names of an enumeration, for messages: "a, b or c".
std::string one_of(const std::vector<std::string_view>& names);

// ---- numbers in JSON ---------------------------------------------------------------------------

/// A double as JSON: the number itself (nlohmann writes the shortest text that reads back
/// exactly), or the string "inf", "-inf" or "nan" when it is not finite (JSON has no such numbers).
Json number(double v);

/// JSON text, indented by 2, with every array of plain values (a point, a sample row) on one
/// line; keys in insertion order, doubles as nlohmann writes them (shortest round-trip text).
std::string to_text(const Json& j);

/// Times t_k = k·period, k = 0, 1, …, up to `duration` (included, appended if the steps miss it).
/// When 1/period is an integer r, t_k = k/r: the times print as 0.1, 0.2, 0.3, not
/// 0.30000000000000004.
std::vector<double> sample_times(double duration, double period);

// ---- the scenario ------------------------------------------------------------------------------

/// Where a scenario's text came from, for messages.
struct Source {
  std::string origin;        ///< file path or a name, starts every message
  std::string prefix;        ///< prepended to every key path ("scenario." inside mission.json)
  bool line_numbers = true;  ///< false when the text was re-serialised (its lines mean nothing)
};

mission::Scenario parse_scenario(const std::string& text, const Source& source);

/// The resolved scenario as ordered JSON with the scenario file's keys.
Json scenario_to_json(const mission::Scenario& scenario);

}  // namespace vigil::io::detail
