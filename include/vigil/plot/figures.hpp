#pragma once
/// \file
/// Static figures of a mission (an edge layer: nothing below src/plot includes this header),
/// after the paper's Figs. 2–5 (docs/figures.md):
///  - the *mission map*: an equal-aspect x–y plot of the target (star), its past positions at the
///    window starts (hollow stars), the no-fly disc, the outer monitoring circle at those times
///    (dotted), every UAV's flight pieces (solid) and monitoring pieces (dashed) in its colour,
///    replaced pieces faint, the UAVs' positions; either the whole mission or a snapshot at t
///    (what had been flown and what was still planned at t);
///  - the *time histories*: speed and turn rate of every UAV with their bounds, the separation of
///    every pair with D_s, each UAV's distance to the true target with R_T, and the line-of-sight
///    error during monitoring with ±β; monitoring windows shaded.
/// Each figure is drawn once through cairo and written as PNG, SVG and/or PDF. Output is
/// deterministic: the same mission and options give byte-identical files (the PDF carries no
/// creation date; SVG ids are numbered per file).

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vigil/mission/mission.hpp"
#include "vigil/plot/layout.hpp"
#include "vigil/target/target.hpp"

namespace vigil::plot {

enum class Format { kPng, kSvg, kPdf };
/// "png", "svg", "pdf" (also the file extension).
const char* to_string(Format f);
/// The format of that name (lower case), or nullopt.
std::optional<Format> parse_format(std::string_view name);

struct FigureOptions {
  /// Formats written for every figure; non-empty, no repeats. Default PNG, SVG and PDF.
  std::vector<Format> formats{Format::kPng, Format::kSvg, Format::kPdf};
  bool map = true;        ///< the whole-mission map (map.*)
  bool histories = true;  ///< the time histories (histories.*)
  /// Map snapshots, s: one map per time (map_tNNN.*), each in [0, T], finite, no repeats.
  std::vector<double> at_times;
  /// Sizes: pixels in PNG, points (1/72 in) in SVG and PDF; each in [320, 6000].
  int map_width = 1000, map_height = 900;
  int histories_width = 1000, histories_height = 1300;
  /// Step of the sampled curves, s, in (0, 1]: pieces are drawn and the histories computed at
  /// multiples of it plus every piece boundary. Default 0.05 s.
  double sample_period = 0.05;
  /// At most this many outer circles on a map (the latest window starts before the map's time;
  /// ≥ 1). Default 4.
  int max_circles = 4;
  /// The map's styles: how much white is mixed into a UAV's colour (0: none, 1: white) for the
  /// part of a piece still planned at the map's time, and for the part that a replan replaced;
  /// each in [0, 1). Defaults 0.55 and 0.72 (replaced pieces are also drawn thinner).
  double planned_lighten = 0.55, replaced_lighten = 0.72;

  /// Empty when valid; otherwise a message naming the field, its value and what is allowed.
  /// `duration` (s), when given, is the mission's T that at_times must lie in.
  std::optional<std::string> validate(std::optional<double> duration = std::nullopt) const;
};

/// The file stem of a figure: "map", "histories", or "map_t" + the time (s) with at least three
/// integer digits and its fractional part after a 'p' ("map_t050", "map_t002p5").
std::string snapshot_stem(double t);

/// How a map places metres on the page: device = origin + scale ⊙ metres (x right, y down, so
/// scale_y < 0). Equal aspect: scale_x == −scale_y.
struct MapTransform {
  double scale_x = 1.0, scale_y = -1.0;   ///< device units per metre
  double origin_x = 0.0, origin_y = 0.0;  ///< device position of (0, 0) m
  Rect plot;                              ///< the axes' rectangle, device units
  Range x, y;                             ///< metres shown
  Eigen::Vector2d to_device(const Eigen::Vector2d& metres) const {
    return {origin_x + scale_x * metres.x(), origin_y + scale_y * metres.y()};
  }
};

/// The transform of the map at time `at` (nullopt: the whole mission) as render_figures draws it,
/// for tests and for overlays. Throws std::invalid_argument for invalid options or `at`.
MapTransform map_transform(const mission::MissionResult& result, const target::TargetMotion& motion,
                           const FigureOptions& options, std::optional<double> at = std::nullopt);

/// The colour of UAV i on every figure (r, g, b in [0, 1]).
Eigen::Vector3d uav_colour(int i);

/// Draws every figure of `options` and writes each in every format to `dir` (which must exist),
/// atomically (a temporary file in `dir`, then a rename). Returns the paths written, in order:
/// map, snapshots (in the order given), histories; per figure in the order of `formats`.
/// Throws std::invalid_argument (options.validate(T)'s message) before writing anything, and
/// std::runtime_error naming the file when one cannot be written.
std::vector<std::filesystem::path> render_figures(const mission::MissionResult& result,
                                                  const target::TargetMotion& motion,
                                                  const FigureOptions& options,
                                                  const std::filesystem::path& dir);

/// Frees the process-wide caches that cairo and fontconfig keep once text has been drawn (font
/// faces, font patterns, the font configuration), which leak checkers otherwise report at exit.
/// Call it after the last figure, when no other thread of the process uses cairo or fontconfig
/// (vigil's command line calls it before exiting; the tests at their end).
void release_caches();

}  // namespace vigil::plot
