#pragma once
/// \file
/// The geometry of a figure, without drawing (an edge layer, like the rest of vigil/plot): "nice"
/// axis ticks and their labels, the equal-aspect mapping of a map, the placement of a legend box
/// where it covers the fewest data points, and the spreading of labels along a margin so that
/// they do not overlap. Everything here is pure arithmetic on doubles, in device units (pixels
/// for PNG, points for SVG and PDF; x to the right, y down) and data units (m, s, …).

#include <functional>
#include <string>
#include <vector>

namespace vigil::plot {

/// A closed interval of data values (lo ≤ hi).
struct Range {
  double lo = 0.0, hi = 1.0;
  double span() const { return hi - lo; }
};

/// An axis-aligned rectangle in device units: top-left corner (x, y), width, height.
struct Rect {
  double x = 0.0, y = 0.0, w = 0.0, h = 0.0;
  double right() const { return x + w; }
  double bottom() const { return y + h; }
  bool contains(double px, double py) const {
    return px >= x && px <= right() && py >= y && py <= bottom();
  }
  bool overlaps(const Rect& o) const {
    return x < o.right() && o.x < right() && y < o.bottom() && o.y < bottom();
  }
};

/// Tick positions of one axis: multiples of `step`, and the decimals their labels need.
struct Ticks {
  std::vector<double> values;
  double step = 1.0;
  int decimals = 0;
};

/// The smallest step of the form {1, 2, 2.5, 5} · 10^k such that `span` is divided into at most
/// `max_intervals` intervals (span > 0 finite, max_intervals ≥ 1). Throws std::invalid_argument.
double nice_step(double span, int max_intervals);

/// Digits after the decimal point that the multiples of `step` need to print exactly (0 for
/// 1, 5, 10; 1 for 0.5, 2 for 0.25 …; at most 9).
int decimals_for(double step);

/// The multiples of `step` in [lo, hi] (rounding-tolerant at the ends); lo ≤ hi, step > 0.
Ticks ticks_within(double lo, double hi, double step);

/// A label for a tick value: fixed `decimals`, a true minus sign (U+2212) for negative values,
/// and never "−0".
std::string tick_label(double value, int decimals);

/// Measures the extent of a label along its axis in device units (text width for an x axis,
/// text height for a y axis).
using LabelExtent = std::function<double(const std::string&)>;

/// The densest nice ticks of [lo, hi] whose labels, centred on their ticks along an axis of
/// `length` device units, leave at least `min_gap` between neighbours and fit inside the axis
/// ends (half a label may stick out). With `cover` the range is first widened to multiples of
/// the step (the axis then runs from the first to the last tick); `range_out` receives the axis
/// range (the widened one, or [lo, hi]). Two or more ticks once the axis is four times as long
/// as the widest label plus `min_gap` (a step of a quarter of the span then fits); at least one
/// tick always. lo < hi finite, length > 0. Throws std::invalid_argument.
Ticks choose_ticks(double lo, double hi, double length, const LabelExtent& extent, double min_gap,
                   bool cover, Range* range_out = nullptr);

/// Equal aspect: the data ranges widened (each about its centre) so that one data unit is the
/// same number of device units in x and in y in a `width` × `height` plot area, and the ranges
/// fill it. Spans ≤ 0 are treated as 1 data unit.
void equal_aspect(Range& x, Range& y, double width, double height);

/// Where a box of w × h goes inside `area` (inset by `pad`): the corner (top-right, top-left,
/// bottom-right, bottom-left, in that order of preference) that covers the fewest of `points`
/// (device units, as pairs x0, y0, x1, y1, …). `covered` receives that count.
Rect place_box(const Rect& area, double w, double h, const std::vector<double>& points, double pad,
               int* covered = nullptr);

/// Spreads labels along one axis: given wanted centre positions and extents, returns centres as
/// close as possible to the wanted ones (in the same order) such that neighbouring labels are at
/// least their half-extents + `gap` apart and every label stays inside [lo, hi] when that is
/// possible.
std::vector<double> spread_labels(const std::vector<double>& wanted,
                                  const std::vector<double>& extents, double gap, double lo,
                                  double hi);

/// Drops the points of a polyline (x0, y0, x1, y1, …; a non-finite coordinate breaks it) that lie
/// within `tolerance` (device units) of the straight line joining their kept neighbours, so that
/// a densely sampled curve is drawn (and stored in SVG and PDF) with far fewer points and no
/// visible difference. End points of every run are kept; runs between kept points are at most
/// 64 points long (linear time).
std::vector<double> simplify_polyline(const std::vector<double>& xy, double tolerance);

}  // namespace vigil::plot
