#pragma once
/// \file
/// Internal to src/plot: a figure as a list of drawing steps, laid out once (text measured with
/// TextMeasure) and then drawn onto a canvas per output format; and the shared pieces of the map
/// and the histories (sampling times, the piece flown at an instant, axes).

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "canvas.hpp"
#include "vigil/mission/mission.hpp"
#include "vigil/plot/figures.hpp"

namespace vigil::plot::detail {

/// A laid-out figure: its page size, title and drawing steps.
struct Scene {
  int width = 0, height = 0;
  std::string title;
  std::vector<std::function<void(Canvas&)>> steps;
  void add(std::function<void(Canvas&)> step) { steps.push_back(std::move(step)); }
  void draw(Canvas& c) const {
    for (const auto& s : steps) s(c);
  }
};

/// Font sizes, device units.
inline constexpr double kTitleSize = 17.0, kLabelSize = 14.0, kTickSize = 12.5, kLegendSize = 12.5,
                        kNoteSize = 11.5;

/// a, the multiples of `step` strictly inside (a, b), and b (a single time when a == b).
std::vector<double> sample_times(double a, double b, double step);

/// The piece of `pieces` flown at t: flown_from ≤ t < flown_to, or the last flown one ending at t.
const mission::Piece* flown_at(const std::vector<mission::Piece>& pieces, double t);

/// Heading of the velocity (rad, world frame), and the turn rate (rad/s) of a curve at t.
double heading_at(const bernstein::Curve2d& c, double t);
double turn_rate_at(const bernstein::Curve2d& c, double t);

/// A legend entry: a swatch (line, dashed line, marker, filled area) and its text.
struct LegendEntry {
  enum class Swatch { kLine, kStar, kHollowStar, kDisc, kArea, kArrow } swatch = Swatch::kLine;
  std::string text;
  Stroke stroke;  ///< kLine; kDisc/kArea: the outline (width 0: none)
  Colour fill{};  ///< kStar, kHollowStar, kDisc, kArea
  double fill_alpha = 1.0;
};
/// The size of a one-column legend box.
struct LegendSize {
  double w = 0.0, h = 0.0;
};
LegendSize legend_size(const std::vector<LegendEntry>& entries, const TextMeasure& tm);
/// Adds a one-column legend at `box` (from legend_size) to the scene.
void add_legend(Scene& scene, const std::vector<LegendEntry>& entries, const Rect& box);
/// Draws a legend swatch centred vertically at y, from x to x + kSwatchWidth.
inline constexpr double kSwatchWidth = 30.0;
void draw_swatch(Canvas& c, const LegendEntry& e, double x, double y);

Scene build_map(const mission::MissionResult& result, const target::TargetMotion& motion,
                const FigureOptions& options, std::optional<double> at, const TextMeasure& tm,
                MapTransform* transform_out = nullptr);
Scene build_histories(const mission::MissionResult& result, const target::TargetMotion& motion,
                      const FigureOptions& options, const TextMeasure& tm);

}  // namespace vigil::plot::detail
