// The time histories (paper Figs. 2c, 2d, and more): speed, turn rate, pairwise separation,
// distance to the true target and line-of-sight error, from the flown parts of every piece.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "scene.hpp"

namespace vigil::plot::detail {

namespace {

using mission::Piece;
using mission::PieceKind;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDeg = 180.0 / std::numbers::pi;

/// The flown piece at each of an increasing sequence of times (a forward-only cursor).
class Cursor {
 public:
  explicit Cursor(const std::vector<Piece>& pieces) {
    for (const auto& p : pieces)
      if (p.flown_to > p.flown_from) flown_.push_back(&p);
  }
  const Piece* at(double t) {
    if (flown_.empty()) return nullptr;
    while (k_ + 1 < flown_.size() && t >= flown_[k_]->flown_to) ++k_;
    return flown_[k_];
  }

 private:
  std::vector<const Piece*> flown_;
  std::size_t k_ = 0;
};

double wrap(double a) {
  return std::remainder(a, 2.0 * std::numbers::pi);
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

struct Series {
  std::vector<double> xy;  ///< data units (t, value), NaN breaks
  Stroke stroke;
};
struct Bound {
  double value;
  std::string label;
  Dash dash = Dash::kDashed;
};
struct Note {  ///< a marked extreme: (t, value) and its text
  double t, value;
  std::string text;
};
struct Panel {
  std::string ylabel;
  std::vector<Series> series;
  std::vector<Bound> bounds;
  std::vector<Note> notes;
  double lo = 0.0, hi = 1.0;  ///< data range to show (before rounding to ticks)
};

}  // namespace

Scene build_histories(const mission::MissionResult& result, const target::TargetMotion& motion,
                      const FigureOptions& options, const TextMeasure& tm) {
  const auto& sc = result.scenario;
  const double T = sc.duration;
  const int m = static_cast<int>(result.uavs.size());
  const auto& lim = sc.limits;

  // ---- samples: a common grid (multiples of the step and every flown boundary) ----------------
  std::vector<double> times = sample_times(0.0, T, options.sample_period);
  for (const auto& pieces : result.uavs)
    for (const auto& p : pieces)
      if (p.flown_to > p.flown_from) {
        times.push_back(p.flown_from);
        times.push_back(p.flown_to);
      }
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end(),
                          [](double a, double b) { return std::abs(a - b) < 1e-9; }),
              times.end());
  const std::size_t n = times.size();
  std::vector<Eigen::Vector2d> target(n);
  for (std::size_t k = 0; k < n; ++k) target[k] = motion.at(times[k]).position;
  std::vector<std::vector<Eigen::Vector2d>> pos(m, std::vector<Eigen::Vector2d>(n));
  std::vector<std::vector<double>> speed(m, std::vector<double>(n, kNaN)),
      turn(m, std::vector<double>(n, kNaN));
  for (int i = 0; i < m; ++i) {
    Cursor cursor(result.uavs[i]);
    for (std::size_t k = 0; k < n; ++k) {
      const Piece* p = cursor.at(times[k]);
      if (!p) {
        pos[i][k] = Eigen::Vector2d::Constant(kNaN);
        continue;
      }
      pos[i][k] = p->trajectory(times[k]);
      speed[i][k] = p->trajectory.derivative_at(times[k], 1).norm();
      turn[i][k] = turn_rate_at(p->trajectory, times[k]);
    }
  }

  // ---- panels ----------------------------------------------------------------------------------
  const auto line = [](const std::vector<double>& t, const std::vector<double>& v, Stroke s) {
    Series out{{}, s};
    out.xy.reserve(2 * t.size());
    for (std::size_t k = 0; k < t.size(); ++k) {
      out.xy.push_back(t[k]);
      out.xy.push_back(v[k]);
    }
    return out;
  };
  const auto max_of = [](const std::vector<double>& v, double init) {
    for (double x : v)
      if (std::isfinite(x)) init = std::max(init, x);
    return init;
  };
  const auto uav_stroke = [](int i) { return Stroke{uav_colour(i), 1.5, Dash::kSolid, 1.0}; };

  std::vector<Panel> panels(5);
  Panel& ps = panels[0];
  ps.ylabel = "speed [m/s]";
  ps.lo = 0.0;
  ps.hi = lim.speed_max;
  for (int i = 0; i < m; ++i) {
    ps.series.push_back(line(times, speed[i], uav_stroke(i)));
    ps.hi = max_of(speed[i], ps.hi);
  }
  ps.hi *= 1.05;
  ps.bounds = {{lim.speed_max, "v_{max}"}, {lim.speed_min, "v_{min}"}};

  Panel& pw = panels[1];
  pw.ylabel = "turn rate [rad/s]";
  double wmax = lim.turn_rate_max;
  for (int i = 0; i < m; ++i) {
    pw.series.push_back(line(times, turn[i], uav_stroke(i)));
    for (double w : turn[i])
      if (std::isfinite(w)) wmax = std::max(wmax, std::abs(w));
  }
  pw.lo = -1.1 * wmax;
  pw.hi = 1.1 * wmax;
  pw.bounds = {{lim.turn_rate_max, "+\u03c9_{max}"}, {-lim.turn_rate_max, "\u2212\u03c9_{max}"}};

  Panel& pd = panels[2];
  pd.ylabel = "separation [m]";
  pd.lo = 0.0;
  pd.hi = lim.separation_min;
  Note sep_min{0.0, std::numeric_limits<double>::infinity(), ""};
  int pair = 0;
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < m; ++i)
    for (int j = i + 1; j < m; ++j, ++pair) {
      std::vector<double> d(n);
      for (std::size_t k = 0; k < n; ++k) {
        d[k] = (pos[i][k] - pos[j][k]).norm();
        if (std::isfinite(d[k]) && d[k] < sep_min.value) sep_min = {times[k], d[k], ""};
      }
      pd.series.push_back(line(times, d, {pair_colour(pair), 1.4, Dash::kSolid, 1.0}));
      pd.hi = max_of(d, pd.hi);
      pairs.emplace_back(i, j);
    }
  pd.hi *= 1.04;
  pd.bounds = {{lim.separation_min, "D_{s}"}};
  if (std::isfinite(sep_min.value)) {
    sep_min.text = "min " + fmt("%.2f", sep_min.value) + " m";
    pd.notes.push_back(sep_min);
  }

  Panel& pt = panels[3];
  pt.ylabel = "distance to target [m]";
  pt.lo = 0.0;
  pt.hi = sc.monitoring.outer_radius;
  Note dist_min{0.0, std::numeric_limits<double>::infinity(), ""};
  for (int i = 0; i < m; ++i) {
    std::vector<double> d(n);
    for (std::size_t k = 0; k < n; ++k) {
      d[k] = (pos[i][k] - target[k]).norm();
      if (std::isfinite(d[k]) && d[k] < dist_min.value) dist_min = {times[k], d[k], ""};
    }
    pt.series.push_back(line(times, d, uav_stroke(i)));
    pt.hi = max_of(d, pt.hi);
  }
  pt.hi *= 1.04;
  pt.bounds = {{sc.monitoring.no_fly_radius, "R_{T}"},
               {sc.monitoring.outer_radius, "R_{O}", Dash::kDotted}};
  if (std::isfinite(dist_min.value)) {
    dist_min.text = "min " + fmt("%.2f", dist_min.value) + " m";
    pt.notes.push_back(dist_min);
  }

  Panel& pl = panels[4];
  pl.ylabel = "line-of-sight error [\u00b0]";
  const double beta = sc.camera_half_angle * kDeg;
  double emax = beta;
  for (int i = 0; i < m; ++i) {
    Series s{{}, uav_stroke(i)};
    for (const Piece& p : result.uavs[i]) {
      if (p.kind != PieceKind::kMonitoring || !(p.flown_to > p.flown_from)) continue;
      for (double u : sample_times(p.flown_from, p.flown_to, options.sample_period)) {
        const Eigen::Vector2d los = motion.at(u).position - p.trajectory(u);
        const double e = wrap(std::atan2(los.y(), los.x()) - heading_at(p.trajectory, u)) * kDeg;
        s.xy.push_back(u);
        s.xy.push_back(e);
        emax = std::max(emax, std::abs(e));
      }
      s.xy.push_back(kNaN);
      s.xy.push_back(kNaN);
    }
    pl.series.push_back(std::move(s));
  }
  pl.lo = -1.15 * emax;
  pl.hi = 1.15 * emax;
  pl.bounds = {{beta, "+\u03b2"}, {-beta, "\u2212\u03b2"}};

  // ---- legend (one or more rows under the title) ------------------------------------------------
  std::vector<LegendEntry> legend;
  for (int i = 0; i < m; ++i)
    legend.push_back({LegendEntry::Swatch::kLine, "UAV " + std::to_string(i + 1), uav_stroke(i)});
  for (std::size_t k = 0; k < pairs.size(); ++k)
    legend.push_back({LegendEntry::Swatch::kLine,
                      "UAVs " + std::to_string(pairs[k].first + 1) + "\u2013" +
                          std::to_string(pairs[k].second + 1),
                      {pair_colour(static_cast<int>(k)), 1.4, Dash::kSolid, 1.0}});
  const Colour bound_colour{0.25, 0.25, 0.25};
  legend.push_back({LegendEntry::Swatch::kLine, "bound", {bound_colour, 1.2, Dash::kDashed, 1.0}});
  legend.push_back({LegendEntry::Swatch::kArea,
                    "monitoring window (its UAV's colour)",
                    {Colour{}, 0.0, Dash::kSolid, 1.0},
                    lighten(uav_colour(0), 0.82)});

  Scene scene;
  scene.width = options.histories_width;
  scene.height = options.histories_height;
  scene.title = sc.name + ": time histories (flown trajectories)";
  const TextSize title_size = tm.measure(scene.title, kTitleSize, true);
  const TextSize label_size = tm.measure("speed", kLabelSize);
  const TextSize tick_size = tm.measure("0", kTickSize);
  const auto width_of = [&tm](const std::string& s) { return tm.measure(s, kTickSize).width; };
  const auto height_of = [&tick_size](const std::string&) { return tick_size.height(); };

  // Legend rows.
  struct Placed {
    LegendEntry e;
    double x, y;
  };
  std::vector<Placed> placed;
  const double legend_top = 16.0 + title_size.height() + 14.0;
  constexpr double kRow = 21.0, kItemGap = 20.0;
  {
    double x = 0.0, y = legend_top + 0.5 * kRow;
    const double max_w = scene.width - 90.0;
    std::vector<std::vector<Placed>> rows(1);
    for (const auto& e : legend) {
      const double w = kSwatchWidth + 6.0 + tm.measure(e.text, kLegendSize).width;
      if (x > 0.0 && x + w > max_w) {
        x = 0.0;
        y += kRow;
        rows.emplace_back();
      }
      rows.back().push_back({e, x, y});
      x += w + kItemGap;
    }
    placed.clear();
    for (auto& row : rows)
      for (auto& p : row) placed.push_back(p);
  }
  const double legend_bottom = placed.empty() ? legend_top : placed.back().y + 0.5 * kRow;

  // Margins: left from the widest y tick label (computed per panel below, then the max).
  const double top = legend_bottom + 14.0;
  const double bottom = 12.0 + label_size.height() + 10.0 + tick_size.height() + 10.0;
  double bound_w = 0.0;
  for (const auto& p : panels)
    for (const auto& b : p.bounds)
      bound_w = std::max(bound_w, tm.measure(b.label, kTickSize).width);
  const double right = bound_w + 22.0;
  constexpr double kGap = 16.0;
  const int np = static_cast<int>(panels.size());
  const double panel_h = (scene.height - top - bottom - kGap * (np - 1)) / np;

  std::vector<Ticks> yticks(np);
  std::vector<Range> yranges(np);
  double ytick_w = 0.0;
  for (int k = 0; k < np; ++k) {
    yticks[k] =
        choose_ticks(panels[k].lo, panels[k].hi, panel_h, height_of, 12.0, true, &yranges[k]);
    for (double v : yticks[k].values)
      ytick_w = std::max(ytick_w, width_of(tick_label(v, yticks[k].decimals)));
  }
  const double left = 14.0 + label_size.height() + 12.0 + ytick_w + 9.0;
  const double plot_w = scene.width - left - right;
  const Ticks xt = choose_ticks(0.0, T, plot_w, width_of, 18.0, false);
  const auto xdev = [left, plot_w, T](double t) { return left + t / T * plot_w; };

  // Monitoring windows.
  const mission::Schedule schedule(m, sc.monitoring.first_start, sc.monitoring.window, T);
  struct Window {
    double a, b;
    Colour c;
  };
  std::vector<Window> windows;
  for (int k = 0; k < schedule.slots(); ++k)
    windows.push_back({xdev(schedule.slot_start(k)), xdev(std::min(schedule.slot_end(k), T)),
                       lighten(uav_colour(schedule.owner(k)), 0.82)});

  for (int k = 0; k < np; ++k) {
    const Panel& p = panels[k];
    const Rect rect{left, top + k * (panel_h + kGap), plot_w, panel_h};
    const Range yr = yranges[k];
    const auto ydev = [rect, yr](double v) {
      return rect.bottom() - (v - yr.lo) / yr.span() * rect.h;
    };
    // Series to device units.
    std::vector<Series> dev;
    for (const auto& s : p.series) {
      Series d{std::vector<double>(s.xy.size()), s.stroke};
      for (std::size_t j = 0; j + 1 < s.xy.size(); j += 2) {
        d.xy[j] = std::isfinite(s.xy[j]) ? xdev(s.xy[j]) : kNaN;
        d.xy[j + 1] = std::isfinite(s.xy[j + 1]) ? ydev(s.xy[j + 1]) : kNaN;
      }
      d.xy = simplify_polyline(d.xy, 0.1);
      dev.push_back(std::move(d));
    }
    std::vector<std::pair<double, Bound>> bounds;
    for (const auto& b : p.bounds) bounds.push_back({ydev(b.value), b});
    // Bound labels in the right margin, spread so that they do not overlap.
    std::vector<double> wanted, ext;
    for (const auto& [y, b] : bounds) {
      wanted.push_back(y);
      ext.push_back(tick_size.height());
    }
    const std::vector<double> label_y =
        spread_labels(wanted, ext, 3.0, rect.y - 4.0, rect.bottom() + 4.0);
    std::vector<double> ytick_dev;
    for (double v : yticks[k].values) ytick_dev.push_back(ydev(v));
    std::vector<std::pair<double, double>> notes;  // device position of each note's point
    for (const auto& nt : p.notes) notes.push_back({xdev(nt.t), ydev(nt.value)});

    const bool last = k == np - 1;
    scene.add([=, ticks = yticks[k]](Canvas& c) {
      c.clip(rect);
      for (const auto& w : windows) c.rectangle({w.a, rect.y, w.b - w.a, rect.h}, w.c, 1.0);
      const Stroke grid{kGrid, 0.8, Dash::kSolid, 1.0};
      for (double v : xt.values) c.line(xdev(v), rect.y, xdev(v), rect.bottom(), grid);
      for (double y : ytick_dev) c.line(rect.x, y, rect.right(), y, grid);
      for (const auto& [y, b] : bounds)
        c.line(rect.x, y, rect.right(), y, {bound_colour, 1.2, b.dash, 1.0});
      for (const auto& s : dev) c.polyline(s.xy, s.stroke);
      for (std::size_t j = 0; j < notes.size(); ++j) {
        const auto [nx, ny] = notes[j];
        const Stroke ring{kBlack, 1.2, Dash::kSolid, 1.0};
        c.circle(nx, ny, 4.0, nullptr, 0.0, &ring);
        const bool right_half = nx > rect.x + 0.6 * rect.w;
        const double ty = std::max(ny - 7.0, rect.y + kNoteSize + 2.0);
        const double tx = right_half ? nx - 7.0 : nx + 7.0;
        const TextSize ts = c.measure(p.notes[j].text, kNoteSize);
        // A light backing keeps the note readable over the curves.
        c.rectangle({right_half ? tx - ts.width - 2.0 : tx - 2.0, ty - ts.height() - 1.0,
                     ts.width + 4.0, ts.height() + 2.0},
                    kWhite, 0.8);
        c.text(tx, ty, p.notes[j].text, kNoteSize, kBlack,
               right_half ? HAlign::kRight : HAlign::kLeft, VAlign::kBottom);
      }
      c.unclip();
      const Stroke frame{kAxis, 1.0, Dash::kSolid, 1.0};
      c.rectangle_outline(rect, frame);
      for (std::size_t j = 0; j < ticks.values.size(); ++j) {
        const double y = ytick_dev[j];
        c.line(rect.x - 5.0, y, rect.x, y, frame);
        c.text(rect.x - 8.0, y, tick_label(ticks.values[j], ticks.decimals), kTickSize, kAxis,
               HAlign::kRight, VAlign::kMiddle);
      }
      for (double v : xt.values)
        c.line(xdev(v), rect.bottom(), xdev(v), rect.bottom() + 4.0, frame);
      for (std::size_t j = 0; j < bounds.size(); ++j)
        c.text(rect.right() + 7.0, label_y[j], bounds[j].second.label, kTickSize, bound_colour,
               HAlign::kLeft, VAlign::kMiddle);
      c.text(14.0 + label_size.ascent, rect.y + 0.5 * rect.h, p.ylabel, kLabelSize, kAxis,
             HAlign::kCentre, VAlign::kBaseline, false, -0.5 * std::numbers::pi);
      if (last) {
        for (double v : xt.values)
          c.text(xdev(v), rect.bottom() + 8.0, tick_label(v, xt.decimals), kTickSize, kAxis,
                 HAlign::kCentre, VAlign::kTop);
        c.text(rect.x + 0.5 * rect.w, rect.bottom() + 8.0 + kTickSize * 0.95 + 10.0, "time t [s]",
               kLabelSize, kAxis, HAlign::kCentre, VAlign::kTop);
      }
    });
  }
  scene.add([placed, left, title = scene.title](Canvas& c) {
    c.text(left, 16.0, title, kTitleSize, kBlack, HAlign::kLeft, VAlign::kTop, true);
    for (const auto& p : placed) {
      draw_swatch(c, p.e, left + p.x, p.y);
      c.text(left + p.x + kSwatchWidth + 6.0, p.y, p.e.text, kLegendSize, kAxis, HAlign::kLeft,
             VAlign::kMiddle);
    }
  });
  return scene;
}

}  // namespace vigil::plot::detail
