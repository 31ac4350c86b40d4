// Options, the shared pieces of the figures, and writing them (the map: map.cpp; the time
// histories: histories.cpp).
#include "vigil/plot/figures.hpp"

#include <cairo.h>
#include <fontconfig/fontconfig.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <future>
#include <limits>
#include <stdexcept>

#include "scene.hpp"
#include "vigil/io/io.hpp"

namespace vigil::plot {

namespace {
constexpr auto num = &vigil::bernstein::detail::format_number;
constexpr int kMinSize = 320, kMaxSize = 6000;
}  // namespace

const char* to_string(Format f) {
  switch (f) {
    case Format::kPng:
      return "png";
    case Format::kSvg:
      return "svg";
    case Format::kPdf:
      return "pdf";
  }
  return "?";
}

std::optional<Format> parse_format(std::string_view name) {
  for (Format f : {Format::kPng, Format::kSvg, Format::kPdf})
    if (name == to_string(f)) return f;
  return std::nullopt;
}

std::optional<std::string> FigureOptions::validate(std::optional<double> duration) const {
  if (formats.empty()) return std::string("formats is empty; give at least one of png, svg, pdf");
  for (std::size_t i = 0; i < formats.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (formats[i] == formats[j])
        return "formats[" + std::to_string(i) + "] = " + to_string(formats[i]) +
               " repeats formats[" + std::to_string(j) + "]";
  const auto size_ok = [](const char* name, int v) -> std::optional<std::string> {
    if (v < kMinSize || v > kMaxSize)
      return std::string(name) + " = " + std::to_string(v) + " must lie in [" +
             std::to_string(kMinSize) + ", " + std::to_string(kMaxSize) + "]";
    return std::nullopt;
  };
  if (auto why = size_ok("map_width", map_width)) return why;
  if (auto why = size_ok("map_height", map_height)) return why;
  if (auto why = size_ok("histories_width", histories_width)) return why;
  if (auto why = size_ok("histories_height", histories_height)) return why;
  if (!(sample_period > 0.0 && sample_period <= 1.0))
    return "sample_period = " + num(sample_period) + " s must lie in (0, 1]";
  if (!(planned_lighten >= 0.0 && planned_lighten < 1.0))
    return "planned_lighten = " + num(planned_lighten) + " must lie in [0, 1)";
  if (!(replaced_lighten >= 0.0 && replaced_lighten < 1.0))
    return "replaced_lighten = " + num(replaced_lighten) + " must lie in [0, 1)";
  if (max_circles < 1) return "max_circles = " + std::to_string(max_circles) + " must be >= 1";
  for (std::size_t i = 0; i < at_times.size(); ++i) {
    const double t = at_times[i];
    const std::string name = "at_times[" + std::to_string(i) + "] = " + num(t) + " s";
    if (!std::isfinite(t)) return name + " must be finite";
    if (duration && (t < 0.0 || t > *duration))
      return name + " lies outside the mission's time range [0, " + num(*duration) + "] s";
    if (!duration && t < 0.0) return name + " must be >= 0";
    for (std::size_t j = 0; j < i; ++j)
      if (snapshot_stem(at_times[j]) == snapshot_stem(t))
        return name + " repeats at_times[" + std::to_string(j) + "] (both would be " +
               snapshot_stem(t) + ")";
  }
  return std::nullopt;
}

std::string snapshot_stem(double t) {
  // Milliseconds are enough to tell snapshots apart; trailing zeros are dropped.
  const long long ms = std::llround(std::max(0.0, t) * 1000.0);
  char buf[48];
  std::snprintf(buf, sizeof buf, "map_t%03lld", ms / 1000);
  std::string s(buf);
  long long frac = ms % 1000;
  if (frac != 0) {
    std::snprintf(buf, sizeof buf, "%03lld", frac);
    std::string f(buf);
    while (!f.empty() && f.back() == '0') f.pop_back();
    s += 'p';
    s += f;
  }
  return s;
}

Eigen::Vector3d uav_colour(int i) {
  const detail::Colour c = detail::uav_colour(i);
  return {c.r, c.g, c.b};
}

MapTransform map_transform(const mission::MissionResult& result, const target::TargetMotion& motion,
                           const FigureOptions& options, std::optional<double> at) {
  if (auto why = options.validate(result.scenario.duration))
    throw std::invalid_argument("FigureOptions: " + *why);
  if (at && !(*at >= 0.0 && *at <= result.scenario.duration))
    throw std::invalid_argument("map_transform: at = " + num(*at) +
                                " s lies outside the mission's time range [0, " +
                                num(result.scenario.duration) + "] s");
  const detail::TextMeasure tm;
  MapTransform t;
  detail::build_map(result, motion, options, at, tm, &t);
  return t;
}

std::vector<std::filesystem::path> render_figures(const mission::MissionResult& result,
                                                  const target::TargetMotion& motion,
                                                  const FigureOptions& options,
                                                  const std::filesystem::path& dir) {
  if (auto why = options.validate(result.scenario.duration))
    throw std::invalid_argument("FigureOptions: " + *why);
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw std::runtime_error(dir.string() + ": not a directory");

  const detail::TextMeasure tm;
  std::vector<std::pair<std::string, detail::Scene>> scenes;
  if (options.map) scenes.emplace_back("map", detail::build_map(result, motion, options, {}, tm));
  for (double t : options.at_times)
    scenes.emplace_back(snapshot_stem(t), detail::build_map(result, motion, options, t, tm));
  if (options.histories)
    scenes.emplace_back("histories", detail::build_histories(result, motion, options, tm));

  std::vector<std::filesystem::path> written;
  std::vector<std::string> contents;
  for (const auto& [stem, scene] : scenes) {
    for (Format f : options.formats) {
      detail::Canvas canvas(f, scene.width, scene.height, scene.title);
      scene.draw(canvas);
      contents.push_back(canvas.finish());
      written.push_back(dir / (stem + "." + to_string(f)));
    }
  }
  // The files are written concurrently: each atomic write waits for its fsync, and the waits
  // overlap (on a journalling file system they share commits) instead of adding up.
  std::vector<std::future<void>> writes;
  for (std::size_t k = 0; k < written.size(); ++k)
    writes.push_back(std::async(std::launch::async, [&written, &contents, k] {
      io::write_atomically(written[k], contents[k]);
    }));
  std::exception_ptr failure;
  for (auto& w : writes) {
    try {
      w.get();
    } catch (...) {
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
  return written;
}

void release_caches() {
  cairo_debug_reset_static_data();
  FcFini();
}

namespace detail {

std::vector<double> sample_times(double a, double b, double step) {
  std::vector<double> t{a};
  if (!(b > a)) return t;
  const auto first = static_cast<long long>(std::floor(a / step)) + 1;
  for (long long k = first;; ++k) {
    const double s = static_cast<double>(k) * step;
    if (s >= b - 1e-9 * step) break;
    if (s > a + 1e-9 * step) t.push_back(s);
  }
  t.push_back(b);
  return t;
}

const mission::Piece* flown_at(const std::vector<mission::Piece>& pieces, double t) {
  const mission::Piece* last = nullptr;
  for (const auto& p : pieces) {
    if (!(p.flown_to > p.flown_from)) continue;
    if (p.flown_from <= t && t < p.flown_to) return &p;
    if (p.flown_to <= t) last = &p;
  }
  return last;
}

double heading_at(const bernstein::Curve2d& c, double t) {
  const Eigen::Vector2d v = c.derivative_at(t, 1);
  return std::atan2(v.y(), v.x());
}

double turn_rate_at(const bernstein::Curve2d& c, double t) {
  const Eigen::Vector2d v = c.derivative_at(t, 1), a = c.derivative_at(t, 2);
  const double v2 = v.squaredNorm();
  return v2 > 0.0 ? (v.x() * a.y() - v.y() * a.x()) / v2 : 0.0;
}

namespace {
constexpr double kLegendPad = 8.0, kLegendRow = 19.0, kLegendGap = 8.0;
}

LegendSize legend_size(const std::vector<LegendEntry>& entries, const TextMeasure& tm) {
  double w = 0.0;
  for (const auto& e : entries) w = std::max(w, tm.measure(e.text, kLegendSize).width);
  return {2.0 * kLegendPad + kSwatchWidth + kLegendGap + w,
          2.0 * kLegendPad + kLegendRow * static_cast<double>(entries.size()) - 4.0};
}

void draw_swatch(Canvas& c, const LegendEntry& e, double x, double y) {
  const double mid = x + 0.5 * kSwatchWidth;
  switch (e.swatch) {
    case LegendEntry::Swatch::kLine:
      c.line(x, y, x + kSwatchWidth, y, e.stroke);
      break;
    case LegendEntry::Swatch::kStar:
      c.star(mid, y, 7.5, e.fill, false);
      break;
    case LegendEntry::Swatch::kHollowStar:
      c.star(mid, y, 6.5, e.fill, true);
      break;
    case LegendEntry::Swatch::kDisc:
      c.circle(mid, y, 6.0, &e.fill, e.fill_alpha, e.stroke.width > 0.0 ? &e.stroke : nullptr);
      break;
    case LegendEntry::Swatch::kArrow:
      c.arrowhead(mid, y, 9.0, 0.0, e.fill);
      break;
    case LegendEntry::Swatch::kArea: {
      const Rect r{x + 3.0, y - 6.0, kSwatchWidth - 6.0, 12.0};
      c.rectangle(r, e.fill, e.fill_alpha);
      if (e.stroke.width > 0.0) c.rectangle_outline(r, e.stroke);
      break;
    }
  }
}

void add_legend(Scene& scene, const std::vector<LegendEntry>& entries, const Rect& box) {
  scene.add([entries, box](Canvas& c) {
    c.rectangle(box, kWhite, 0.92);
    c.rectangle_outline(box, {Colour{0.7, 0.7, 0.7}, 0.8, Dash::kSolid, 1.0});
    double y = box.y + kLegendPad + 0.5 * kLegendRow - 2.0;
    for (const auto& e : entries) {
      draw_swatch(c, e, box.x + kLegendPad, y);
      c.text(box.x + kLegendPad + kSwatchWidth + kLegendGap, y, e.text, kLegendSize, kAxis,
             HAlign::kLeft, VAlign::kMiddle);
      y += kLegendRow;
    }
  });
}

}  // namespace detail

}  // namespace vigil::plot
