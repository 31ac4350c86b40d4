#pragma once
/// \file
/// The interactive replay of a mission (an edge layer, like io: nothing below src/replay includes
/// this header): one self-contained HTML file, `DIR/replay.html` of `vigil run`, that needs no
/// network to open. docs/replay.md describes the page, its URL parameters and the state it
/// reports for tests.
///
/// The page embeds its data as JSON (schema "vigil.replay/1") in a
/// `<script type="application/json" id="vigil-data">` element:
///  - every planned piece of every UAV with its Bernstein control points at full precision
///    (shortest round-trip text), its interval, planning time, flown part, kind and replan flag:
///    the page evaluates the pieces itself (de Casteljau), so positions, speeds, headings and
///    turn rates are exact at every frame, not interpolated between samples;
///  - the true target state sampled every `ReplayOptions::target_period` (rounded to
///    `position_resolution`), interpolated linearly by the page;
///  - the scenario's geometry and limits (R_T, R_O, D_s, β, speed and turn-rate limits, the
///    monitoring windows) and the mission's deterministic metrics (no wall-clock field).
/// uPlot (MIT licence, embedded at build time from web/node_modules) draws the time histories.

#include <optional>
#include <string>

#include "vigil/mission/mission.hpp"
#include "vigil/target/target.hpp"

namespace vigil::replay {

struct ReplayOptions {
  /// Step of the embedded true-target samples, s (> 0, and at most 10⁶ samples over the
  /// mission). Default 0.1 s.
  double target_period = 0.1;
  /// Step at which the page samples its time histories (speed, turn rate, distances, line-of-
  /// sight error), s (> 0, at most 10⁶ samples). The map itself is evaluated exactly at every
  /// frame. Default 0.1 s.
  double history_period = 0.1;
  /// Rounding of the target samples' positions, m (> 0; headings are rounded to
  /// position_resolution / 10 rad). Default 0.01 m.
  double position_resolution = 0.01;
  /// The page's title; empty: "vigil replay — <scenario name>". Default empty.
  std::string title;

  /// Empty when the options can be used; otherwise a message naming the option, its value and
  /// what is allowed, e.g. "target_period: 0 s must be > 0".
  std::optional<std::string> validate(double duration) const;
};

/// The replay page of `result` (a finished mission) as HTML text. `motion` is the true target
/// motion of `result.scenario` (the one the mission was flown against). Deterministic: the same
/// mission, motion and options give the same bytes (no wall-clock field is embedded). Throws
/// std::invalid_argument with options.validate()'s message.
std::string html(const mission::MissionResult& result, const target::TargetMotion& motion,
                 const ReplayOptions& options = {});

/// Just the page's embedded data (the JSON described above), for tests and other viewers.
std::string data_json(const mission::MissionResult& result, const target::TargetMotion& motion,
                      const ReplayOptions& options = {});

}  // namespace vigil::replay
