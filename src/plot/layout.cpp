#include "vigil/plot/layout.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <stdexcept>

#include "vigil/bernstein/curve.hpp"

namespace vigil::plot {

namespace {
constexpr auto num = &vigil::bernstein::detail::format_number;
/// Relative slack for "is a multiple of the step" at the ends of a range.
constexpr double kTickSlack = 1e-9;
}  // namespace

double nice_step(double span, int max_intervals) {
  if (!std::isfinite(span) || !(span > 0.0))
    throw std::invalid_argument("nice_step: span " + num(span) + " must be finite and > 0");
  if (max_intervals < 1)
    throw std::invalid_argument("nice_step: max_intervals " + std::to_string(max_intervals) +
                                " must be >= 1");
  const double raw = span / max_intervals;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * decade >= raw * (1.0 - kTickSlack)) return m * decade;
  }
  return 10.0 * decade;
}

int decimals_for(double step) {
  for (int d = 0; d < 9; ++d) {
    const double scaled = step * std::pow(10.0, d);
    if (std::abs(scaled - std::round(scaled)) <= 1e-6 * std::max(1.0, scaled)) return d;
  }
  return 9;
}

Ticks ticks_within(double lo, double hi, double step) {
  if (!(step > 0.0) || !std::isfinite(step) || !(lo <= hi))
    throw std::invalid_argument("ticks_within: need lo <= hi and step > 0 (got [" + num(lo) + ", " +
                                num(hi) + "], step " + num(step) + ")");
  Ticks t;
  t.step = step;
  t.decimals = decimals_for(step);
  const double slack = kTickSlack * std::max({1.0, std::abs(lo / step), std::abs(hi / step)});
  const auto first = static_cast<long long>(std::ceil(lo / step - slack));
  const auto last = static_cast<long long>(std::floor(hi / step + slack));
  for (long long k = first; k <= last; ++k) {
    // k·step, not an accumulated sum: no drift; exact zero where k = 0.
    t.values.push_back(static_cast<double>(k) * step);
  }
  return t;
}

std::string tick_label(double value, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", std::clamp(decimals, 0, 9), value);
  std::string s(buf);
  if (s.front() != '-') return s;
  if (s.find_first_not_of("-0.") == std::string::npos) return s.substr(1);  // "-0.0" → "0.0"
  return "\u2212" + s.substr(1);
}

Ticks choose_ticks(double lo, double hi, double length, const LabelExtent& extent, double min_gap,
                   bool cover, Range* range_out) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi) || !(length > 0.0))
    throw std::invalid_argument("choose_ticks: need finite lo < hi and length > 0 (got [" +
                                num(lo) + ", " + num(hi) + "], length " + num(length) + ")");
  constexpr int kMaxIntervals = 10;
  Ticks fallback;
  Range fallback_range{lo, hi};
  bool have_fallback = false;
  for (int n = kMaxIntervals; n >= 1; --n) {
    const double step = nice_step(hi - lo, n);
    Range r{lo, hi};
    if (cover) {
      r.lo = std::floor(lo / step + kTickSlack) * step;
      r.hi = std::ceil(hi / step - kTickSlack) * step;
    }
    Ticks t = ticks_within(r.lo, r.hi, step);
    std::vector<double> ext;
    ext.reserve(t.values.size());
    for (double v : t.values) ext.push_back(extent(tick_label(v, t.decimals)));
    bool fits = true;
    for (std::size_t i = 1; i < t.values.size() && fits; ++i) {
      const double gap_px = (t.values[i] - t.values[i - 1]) / r.span() * length;
      fits = gap_px >= 0.5 * (ext[i] + ext[i - 1]) + min_gap;
    }
    if (!fits || t.values.empty()) continue;
    if (t.values.size() >= 2 || !have_fallback) {
      fallback = t;
      fallback_range = r;
      have_fallback = true;
    }
    if (t.values.size() >= 2) break;
  }
  if (!have_fallback) {
    // Not even two labels fit: one tick, at a multiple of the coarsest step that has one inside.
    for (int n = 1; n <= kMaxIntervals && !have_fallback; ++n) {
      const double step = nice_step(hi - lo, n);
      Range r{lo, hi};
      if (cover) {
        r.lo = std::floor(lo / step + kTickSlack) * step;
        r.hi = std::ceil(hi / step - kTickSlack) * step;
      }
      Ticks t = ticks_within(r.lo, r.hi, step);
      if (t.values.empty()) continue;
      t.values = {t.values[t.values.size() / 2]};
      fallback = t;
      fallback_range = r;
      have_fallback = true;
    }
  }
  if (range_out) *range_out = fallback_range;
  return fallback;
}

void equal_aspect(Range& x, Range& y, double width, double height) {
  const auto fix = [](Range& r) {
    if (!(r.span() > 0.0)) {
      const double c = 0.5 * (r.lo + r.hi);
      r = {c - 0.5, c + 0.5};
    }
  };
  fix(x);
  fix(y);
  const double scale = std::min(width / x.span(), height / y.span());  // device units per unit
  const auto widen = [](Range& r, double span) {
    const double c = 0.5 * (r.lo + r.hi);
    r = {c - 0.5 * span, c + 0.5 * span};
  };
  widen(x, width / scale);
  widen(y, height / scale);
}

Rect place_box(const Rect& area, double w, double h, const std::vector<double>& points, double pad,
               int* covered) {
  const Rect inner{area.x + pad, area.y + pad, area.w - 2.0 * pad, area.h - 2.0 * pad};
  const Rect candidates[] = {
      {inner.right() - w, inner.y, w, h},             // top right
      {inner.x, inner.y, w, h},                       // top left
      {inner.right() - w, inner.bottom() - h, w, h},  // bottom right
      {inner.x, inner.bottom() - h, w, h},            // bottom left
  };
  Rect best = candidates[0];
  int best_count = -1;
  for (const Rect& c : candidates) {
    // A small margin around the box: a line grazing its border also counts.
    const Rect grown{c.x - 3.0, c.y - 3.0, c.w + 6.0, c.h + 6.0};
    int count = 0;
    for (std::size_t i = 0; i + 1 < points.size(); i += 2)
      count += grown.contains(points[i], points[i + 1]) ? 1 : 0;
    if (best_count < 0 || count < best_count) {
      best = c;
      best_count = count;
    }
  }
  if (covered) *covered = best_count;
  return best;
}

std::vector<double> spread_labels(const std::vector<double>& wanted,
                                  const std::vector<double>& extents, double gap, double lo,
                                  double hi) {
  const std::size_t n = wanted.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return wanted[a] < wanted[b]; });

  // Clusters of labels packed edge to edge (plus gap); each cluster sits where the mean squared
  // displacement of its labels is least, clamped to [lo, hi]; overlapping clusters merge.
  struct Cluster {
    std::size_t first, count;  // into `order`
    double start;              // centre of its first label
    double sum;                // Σ (wanted − offset)
  };
  std::vector<double> offset(n, 0.0);  // centre of each (sorted) label from its cluster's first
  std::vector<Cluster> clusters;
  const auto length = [&](const Cluster& c) {  // first centre → last centre
    return offset[c.first + c.count - 1] - offset[c.first];
  };
  const auto place = [&](Cluster& c) {
    const double first_half = 0.5 * extents[order[c.first]];
    const double last_half = 0.5 * extents[order[c.first + c.count - 1]];
    double s = c.sum / static_cast<double>(c.count);
    s = std::min(s, hi - last_half - length(c));
    s = std::max(s, lo + first_half);
    c.start = s;
  };
  for (std::size_t k = 0; k < n; ++k) {
    Cluster c{k, 1, 0.0, wanted[order[k]]};
    offset[k] = 0.0;
    place(c);
    while (!clusters.empty()) {
      Cluster& prev = clusters.back();
      const std::size_t last_prev = prev.first + prev.count - 1;
      const double need = 0.5 * (extents[order[last_prev]] + extents[order[c.first]]) + gap;
      const double prev_end = prev.start + length(prev);
      if (c.start - prev_end >= need) break;
      // Merge c into prev: c's labels follow prev's last one at the minimum distance.
      const double base = offset[last_prev] + need;
      const double shift = base - offset[c.first];
      for (std::size_t i = c.first; i < c.first + c.count; ++i) offset[i] += shift;
      double sum = prev.sum;
      for (std::size_t i = c.first; i < c.first + c.count; ++i)
        sum += wanted[order[i]] - (offset[i] - offset[prev.first]);
      prev.count += c.count;
      prev.sum = sum;
      place(prev);
      c = prev;
      clusters.pop_back();
    }
    clusters.push_back(c);
  }
  std::vector<double> out(n, 0.0);
  for (const Cluster& c : clusters)
    for (std::size_t i = c.first; i < c.first + c.count; ++i)
      out[order[i]] = c.start + offset[i] - offset[c.first];
  return out;
}

std::vector<double> simplify_polyline(const std::vector<double>& xy, double tolerance) {
  constexpr std::size_t kMaxRun = 64;
  const std::size_t n = xy.size() / 2;
  const auto finite = [&](std::size_t i) {
    return std::isfinite(xy[2 * i]) && std::isfinite(xy[2 * i + 1]);
  };
  // Squared distance of point i from the segment a–b.
  const auto off2 = [&](std::size_t a, std::size_t b, std::size_t i) {
    const double ax = xy[2 * a], ay = xy[2 * a + 1], bx = xy[2 * b], by = xy[2 * b + 1];
    const double px = xy[2 * i] - ax, py = xy[2 * i + 1] - ay, dx = bx - ax, dy = by - ay;
    const double len2 = dx * dx + dy * dy;
    if (len2 == 0.0) return px * px + py * py;
    const double u = std::clamp((px * dx + py * dy) / len2, 0.0, 1.0);
    const double ex = px - u * dx, ey = py - u * dy;
    return ex * ex + ey * ey;
  };
  const double tol2 = tolerance * tolerance;
  std::vector<double> out;
  out.reserve(xy.size());
  const auto keep = [&](std::size_t i) {
    out.push_back(xy[2 * i]);
    out.push_back(xy[2 * i + 1]);
  };
  std::size_t i = 0;
  while (i < n) {
    if (!finite(i)) {  // keep one break
      if (!out.empty() && std::isfinite(out.back())) keep(i);
      ++i;
      continue;
    }
    std::size_t end = i;  // the run of finite points [i, end]
    while (end + 1 < n && finite(end + 1)) ++end;
    std::size_t a = i;
    keep(a);
    while (a < end) {
      // The farthest b such that every point strictly between a and b is within tolerance.
      std::size_t b = a + 1;
      while (b + 1 <= end && b + 1 - a <= kMaxRun) {
        bool ok = true;
        for (std::size_t k = a + 1; k <= b && ok; ++k) ok = off2(a, b + 1, k) <= tol2;
        if (!ok) break;
        ++b;
      }
      keep(b);
      a = b;
    }
    i = end + 1;
  }
  return out;
}

}  // namespace vigil::plot
