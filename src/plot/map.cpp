// The mission map (paper Figs. 2a, 2b, 3, 4, 5): the whole mission, or a snapshot at time t.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <tuple>

#include "scene.hpp"

namespace vigil::plot::detail {

namespace {

using mission::Piece;
using mission::PieceKind;

constexpr double kEps = 1e-9;                              // s
constexpr double kFlownWidth = 2.2, kReplacedWidth = 1.4;  // device units
constexpr double kSimplifyTolerance = 0.1;                 // device units

enum class State { kFlown, kPlanned, kReplaced };

/// One stretch of one piece as it is drawn.
struct Segment {
  int uav = 0;
  const Piece* piece = nullptr;
  double a = 0.0, b = 0.0;  ///< s
  State state = State::kFlown;
};

/// What was flown and planned by time t (the snapshot semantics of docs/figures.md).
std::vector<Segment> segments_at(const mission::MissionResult& r, double t) {
  const double T = r.scenario.duration;
  std::vector<Segment> out;
  for (int i = 0; i < static_cast<int>(r.uavs.size()); ++i) {
    for (const Piece& p : r.uavs[i]) {
      if (p.planned_at > t + kEps) continue;
      const double flown_end = std::min(p.flown_to, t);
      if (flown_end > p.flown_from) out.push_back({i, &p, p.flown_from, flown_end, State::kFlown});
      const bool alive = p.flown_to > t + kEps || p.flown_to >= T - kEps;  // not replaced by t
      if (alive) {
        const double a = std::max(t, p.flown_from);
        if (p.tf > a + kEps) out.push_back({i, &p, a, p.tf, State::kPlanned});
      } else if (p.tf > p.flown_to + kEps) {
        out.push_back({i, &p, p.flown_to, p.tf, State::kReplaced});
      }
    }
  }
  return out;
}

bool dashed(const Piece& p) {
  return p.kind == PieceKind::kMonitoring;
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

/// "50", "2.5": a time or length for a label, at most 2 decimals, no trailing zeros.
std::string short_number(double v) {
  std::string s = fmt("%.2f", v);
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

struct Circle {
  Eigen::Vector2d centre;
  double time = 0.0;  ///< s
  bool current = false;
};

}  // namespace

Scene build_map(const mission::MissionResult& result, const target::TargetMotion& motion,
                const FigureOptions& options, std::optional<double> at, const TextMeasure& tm,
                MapTransform* transform_out) {
  const auto& sc = result.scenario;
  const double T = sc.duration;
  const double t = at.value_or(T);
  const double step = options.sample_period;
  const double r_outer = sc.monitoring.outer_radius, r_nofly = sc.monitoring.no_fly_radius;
  const int m = static_cast<int>(result.uavs.size());
  const double planned_lighten = options.planned_lighten;
  const double replaced_lighten = options.replaced_lighten;

  // ---- what is drawn, in metres ----------------------------------------------------------------
  const std::vector<Segment> segments = segments_at(result, t);
  std::vector<std::vector<double>> seg_xy(segments.size());  // metres
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const auto& s = segments[k];
    for (double u : sample_times(s.a, s.b, step)) {
      const Eigen::Vector2d p = s.piece->trajectory(u);
      seg_xy[k].push_back(p.x());
      seg_xy[k].push_back(p.y());
    }
  }
  std::vector<double> target_path;
  for (double u : sample_times(0.0, t, step)) {
    const Eigen::Vector2d p = motion.at(u).position;
    target_path.push_back(p.x());
    target_path.push_back(p.y());
  }
  const Eigen::Vector2d target_now = motion.at(t).position;
  const bool target_moved =
      (motion.at(0.0).position - target_now).norm() > 0.5 ||
      std::any_of(motion.segments().begin(), motion.segments().end(),
                  [t](const auto& g) { return g.start.time < t && g.start.speed > 0.0; });

  const mission::Schedule schedule(m, sc.monitoring.first_start, sc.monitoring.window, T);
  std::vector<double> starts;  // window starts before t
  for (int k = 0; k < schedule.slots(); ++k)
    if (schedule.slot_start(k) < t - kEps) starts.push_back(schedule.slot_start(k));

  // Outer circles: around the target now; around the predicted target at the hand-off each UAV
  // is flying to (a snapshot); around the true target at past window starts, thinned evenly.
  std::vector<Circle> circles{{target_now, t, true}};
  const auto add_circle = [&circles](const Circle& c) {
    for (const auto& o : circles)
      if ((o.centre - c.centre).norm() < 1.0) return;
    circles.push_back(c);
  };
  if (at) {
    for (int i = 0; i < m; ++i) {
      const Piece* p = flown_at(result.uavs[i], t);
      if (p && p->intended == PieceKind::kFlight && p->tf > t + kEps && p->tf <= T + kEps)
        add_circle({p->prediction(p->tf), p->tf, false});
    }
  }
  {
    std::vector<double> past = starts;
    const int room = std::max(0, options.max_circles - static_cast<int>(circles.size()));
    std::vector<double> chosen;
    if (static_cast<int>(past.size()) <= room) {
      chosen = past;
    } else if (room == 1) {
      chosen = {past.back()};
    } else if (room > 1) {
      for (int k = 0; k < room; ++k) {
        const double f = static_cast<double>(k) / (room - 1);
        chosen.push_back(past[static_cast<std::size_t>(std::lround(f * (past.size() - 1)))]);
      }
    }
    for (double s : chosen) add_circle({motion.at(s).position, s, false});
  }

  struct Marker {
    int uav;
    Eigen::Vector2d p;
    double heading;
  };
  std::vector<Marker> markers;
  for (int i = 0; i < m; ++i) {
    if (const Piece* p = flown_at(result.uavs[i], t))
      markers.push_back({i, p->trajectory(t), heading_at(p->trajectory, t)});
  }

  // ---- data extent -----------------------------------------------------------------------------
  Range xr{target_now.x(), target_now.x()}, yr{target_now.y(), target_now.y()};
  const auto grow = [&](double x, double y) {
    xr.lo = std::min(xr.lo, x);
    xr.hi = std::max(xr.hi, x);
    yr.lo = std::min(yr.lo, y);
    yr.hi = std::max(yr.hi, y);
  };
  for (const auto& xy : seg_xy)
    for (std::size_t j = 0; j + 1 < xy.size(); j += 2) grow(xy[j], xy[j + 1]);
  for (std::size_t j = 0; j + 1 < target_path.size(); j += 2)
    grow(target_path[j], target_path[j + 1]);
  for (const auto& c : circles) {
    grow(c.centre.x() - r_outer, c.centre.y() - r_outer);
    grow(c.centre.x() + r_outer, c.centre.y() + r_outer);
  }
  const double pad = 0.04 * std::max(xr.span(), yr.span()) + 3.0;  // m
  xr = {xr.lo - pad, xr.hi + pad};
  yr = {yr.lo - pad, yr.hi + pad};

  // ---- legend entries --------------------------------------------------------------------------
  std::vector<LegendEntry> legend;
  for (int i = 0; i < m; ++i)
    legend.push_back({LegendEntry::Swatch::kLine,
                      "UAV " + std::to_string(i + 1),
                      {uav_colour(i), kFlownWidth, Dash::kSolid, 1.0}});
  const Stroke neutral{Colour{0.3, 0.3, 0.3}, kFlownWidth, Dash::kSolid, 1.0};
  legend.push_back({LegendEntry::Swatch::kLine, "flight (flown)", neutral});
  {
    Stroke s = neutral;
    s.dash = Dash::kDashed;
    legend.push_back({LegendEntry::Swatch::kLine, "monitoring (flown)", s});
  }
  const bool any_planned = std::any_of(segments.begin(), segments.end(),
                                       [](const Segment& s) { return s.state == State::kPlanned; });
  const bool any_replaced = std::any_of(segments.begin(), segments.end(), [](const Segment& s) {
    return s.state == State::kReplaced;
  });
  if (any_planned)
    legend.push_back({LegendEntry::Swatch::kLine,
                      at ? "planned, not yet flown" : "planned beyond T",
                      {lighten(neutral.colour, planned_lighten), kFlownWidth, Dash::kSolid, 1.0}});
  if (any_replaced)
    legend.push_back(
        {LegendEntry::Swatch::kLine,
         "replaced by a replan",
         {lighten(neutral.colour, replaced_lighten), kReplacedWidth, Dash::kSolid, 1.0}});
  legend.push_back(
      {LegendEntry::Swatch::kStar, "target at t = " + short_number(t) + " s", {}, kTargetRed});
  // Past positions that coincide with the target now (a standing target) are not drawn.
  std::vector<Eigen::Vector2d> past_targets;
  for (double s0 : starts) {
    const Eigen::Vector2d p = motion.at(s0).position;
    if ((p - target_now).norm() > 1.0) past_targets.push_back(p);
  }
  if (!past_targets.empty())
    legend.push_back({LegendEntry::Swatch::kHollowStar, "target at window starts", {}, kTargetRed});
  if (target_moved)
    legend.push_back(
        {LegendEntry::Swatch::kLine, "target path", {kTargetRed, 1.2, Dash::kSolid, 0.55}});
  legend.push_back({LegendEntry::Swatch::kDisc,
                    "no-fly zone, R_{T} = " + short_number(r_nofly) + " m",
                    {Colour{0.35, 0.35, 0.35}, 1.0, Dash::kSolid, 1.0},
                    kNoFlyGrey,
                    0.45});
  legend.push_back({LegendEntry::Swatch::kLine,
                    "outer circle, R_{O} = " + short_number(r_outer) + " m",
                    {kTargetRed, 1.5, Dash::kDotted, 1.0}});
  legend.push_back({LegendEntry::Swatch::kArrow, "UAV at t, heading", {}, Colour{0.6, 0.6, 0.6}});
  const LegendSize lsize = legend_size(legend, tm);

  // ---- layout ----------------------------------------------------------------------------------
  Scene scene;
  scene.width = options.map_width;
  scene.height = options.map_height;
  const std::string title = sc.name + ": mission map, " +
                            (at ? "snapshot at t = " + short_number(t) + " s"
                                : "whole mission (t = 0–" + short_number(T) + " s)");
  scene.title = title;
  const TextSize title_size = tm.measure(title, kTitleSize, true);
  const TextSize label_size = tm.measure("x [m]", kLabelSize);
  const TextSize tick_size = tm.measure("0", kTickSize);
  const auto width_of = [&tm](const std::string& s) { return tm.measure(s, kTickSize).width; };
  const auto height_of = [&tick_size](const std::string&) { return tick_size.height(); };

  // The data fill the axes at equal aspect; where one axis has room to spare, the data may sit
  // to one side of it so that the legend fits in a corner without covering them. Failing that,
  // the legend goes to the right of the axes.
  Rect plot;
  Range xs, ys;
  Ticks xt, yt;
  Rect legend_box;
  const auto ticks_for = [&](const Range& x, const Range& y, Ticks& tx, Ticks& ty) {
    tx = choose_ticks(x.lo, x.hi, plot.w, width_of, 18.0, false);
    ty = choose_ticks(y.lo, y.hi, plot.h, height_of, 22.0, false);
    // The same step on both axes: a square grid shows the equal aspect.
    const double common = std::max(tx.step, ty.step);
    tx = ticks_within(x.lo, x.hi, common);
    ty = ticks_within(y.lo, y.hi, common);
  };
  // Candidate ranges: centred, then the data pushed away from each legend corner (top right,
  // top left, bottom right, bottom left).
  const auto candidates = [&]() {
    Range cx = xr, cy = yr;
    equal_aspect(cx, cy, plot.w, plot.h);
    std::vector<std::pair<Range, Range>> out{{cx, cy}};
    for (int corner = 0; corner < 4; ++corner) {
      const bool right = corner % 2 == 0, upper = corner < 2;
      const Range x = right ? Range{xr.lo, xr.lo + cx.span()} : Range{xr.hi - cx.span(), xr.hi};
      const Range y = upper ? Range{yr.lo, yr.lo + cy.span()} : Range{yr.hi - cy.span(), yr.hi};
      out.push_back({x, y});
    }
    return out;
  };
  for (const bool legend_outside : {false, true}) {
    double ytick_w = width_of("\u2212000");
    std::vector<std::pair<Range, Range>> cands;
    for (int iter = 0; iter < 2; ++iter) {
      const double left = 14.0 + label_size.height() + 12.0 + ytick_w + 9.0;
      const double top = 16.0 + title_size.height() + 16.0;
      const double bottom = 12.0 + label_size.height() + 10.0 + tick_size.height() + 10.0;
      const double right = legend_outside ? lsize.w + 36.0 : 24.0;
      plot = {left, top, scene.width - left - right, scene.height - top - bottom};
      cands = candidates();
      ytick_w = 0.0;
      for (const auto& [x, y] : cands) {
        ticks_for(x, y, xt, yt);
        for (double v : yt.values)
          ytick_w = std::max(ytick_w, width_of(tick_label(v, yt.decimals)));
      }
    }
    if (legend_outside) {
      std::tie(xs, ys) = cands.front();
      legend_box = {plot.right() + 14.0, plot.y, lsize.w, lsize.h};
      break;
    }
    bool found = false;
    for (const auto& [x, y] : cands) {
      // Points the legend should not cover, in device units.
      // (Plain copies of the bounds: clang 14, which builds the fuzz targets, cannot capture a
      // structured binding in a lambda.)
      const double sx = plot.w / x.span(), sy = plot.h / y.span(), x_lo = x.lo, y_hi = y.hi;
      std::vector<double> pts;
      const auto dev = [&](double px, double py) {
        pts.push_back(plot.x + (px - x_lo) * sx);
        pts.push_back(plot.y + (y_hi - py) * sy);
      };
      for (const auto& xy : seg_xy)
        for (std::size_t j = 0; j + 1 < xy.size(); j += 2) dev(xy[j], xy[j + 1]);
      for (std::size_t j = 0; j + 1 < target_path.size(); j += 2)
        dev(target_path[j], target_path[j + 1]);
      for (const auto& c : circles)
        for (int k = 0; k < 360; k += 2) {
          const double a = k * std::numbers::pi / 180.0;
          dev(c.centre.x() + r_outer * std::cos(a), c.centre.y() + r_outer * std::sin(a));
        }
      int covered = 0;
      legend_box = place_box(plot, lsize.w, lsize.h, pts, 10.0, &covered);
      if (covered == 0) {
        xs = x;
        ys = y;
        found = true;
        break;
      }
    }
    if (found) break;
    if (lsize.w + 36.0 > 0.35 * scene.width) {  // no room beside the axes: cover some data
      std::tie(xs, ys) = cands.front();
      legend_box = {plot.right() - 10.0 - lsize.w, plot.y + 10.0, lsize.w, lsize.h};
      break;
    }
  }
  ticks_for(xs, ys, xt, yt);

  const double sx = plot.w / xs.span(), sy = plot.h / ys.span();
  MapTransform tr;
  tr.scale_x = sx;
  tr.scale_y = -sy;
  tr.origin_x = plot.x - xs.lo * sx;
  tr.origin_y = plot.y + ys.hi * sy;
  tr.plot = plot;
  tr.x = xs;
  tr.y = ys;
  if (transform_out) *transform_out = tr;
  const auto to_dev = [tr](const std::vector<double>& xy) {
    std::vector<double> out(xy.size());
    for (std::size_t j = 0; j + 1 < xy.size(); j += 2) {
      out[j] = tr.origin_x + tr.scale_x * xy[j];
      out[j + 1] = tr.origin_y + tr.scale_y * xy[j + 1];
    }
    return simplify_polyline(out, kSimplifyTolerance);
  };
  const auto dev_pt = [tr](const Eigen::Vector2d& p) { return tr.to_device(p); };

  // ---- drawing ---------------------------------------------------------------------------------
  scene.add([plot, xt, yt, tr](Canvas& c) {
    c.clip(plot);
    const Stroke grid{kGrid, 0.8, Dash::kSolid, 1.0};
    for (double v : xt.values) {
      const double x = tr.origin_x + tr.scale_x * v;
      c.line(x, plot.y, x, plot.bottom(), grid);
    }
    for (double v : yt.values) {
      const double y = tr.origin_y + tr.scale_y * v;
      c.line(plot.x, y, plot.right(), y, grid);
    }
  });
  if (target_moved) {
    scene.add([xy = to_dev(target_path)](Canvas& c) {
      c.polyline(xy, {kTargetRed, 1.2, Dash::kSolid, 0.55});
    });
  }
  {
    std::vector<std::pair<Eigen::Vector2d, bool>> dc;
    for (const auto& ci : circles) dc.push_back({dev_pt(ci.centre), ci.current});
    const Eigen::Vector2d now = dev_pt(target_now);
    const double ro = r_outer * sx, rt = r_nofly * sx;
    scene.add([dc, now, ro, rt](Canvas& c) {
      for (const auto& [p, current] : dc) {
        const Stroke s{kTargetRed, current ? 1.6 : 1.3, Dash::kDotted, current ? 1.0 : 0.75};
        c.circle(p.x(), p.y(), ro, nullptr, 0.0, &s);
      }
      const Stroke edge{Colour{0.35, 0.35, 0.35}, 1.0, Dash::kSolid, 1.0};
      c.circle(now.x(), now.y(), rt, &kNoFlyGrey, 0.45, &edge);
    });
  }
  for (State pass : {State::kReplaced, State::kPlanned, State::kFlown}) {
    for (std::size_t k = 0; k < segments.size(); ++k) {
      const Segment& s = segments[k];
      if (s.state != pass) continue;
      Stroke st{uav_colour(s.uav), kFlownWidth, dashed(*s.piece) ? Dash::kDashed : Dash::kSolid,
                1.0};
      if (pass == State::kPlanned) st.colour = lighten(st.colour, planned_lighten);
      if (pass == State::kReplaced) {
        st.colour = lighten(st.colour, replaced_lighten);
        st.width = kReplacedWidth;
      }
      scene.add([xy = to_dev(seg_xy[k]), st](Canvas& c) { c.polyline(xy, st); });
    }
  }
  {
    std::vector<Eigen::Vector2d> hollow;
    for (const auto& p : past_targets) hollow.push_back(dev_pt(p));
    const Eigen::Vector2d now = dev_pt(target_now);
    scene.add([hollow, now](Canvas& c) {
      for (const auto& p : hollow) c.star(p.x(), p.y(), 7.0, kTargetRed, true);
      c.star(now.x(), now.y(), 9.0, kTargetRed, false);
    });
  }
  for (const auto& mk : markers) {
    const Eigen::Vector2d p = dev_pt(mk.p);
    const double heading = std::atan2(-std::sin(mk.heading), std::cos(mk.heading));  // y down
    const Colour col = uav_colour(mk.uav);
    scene.add([p, heading, col](Canvas& c) { c.arrowhead(p.x(), p.y(), 11.0, heading, col); });
  }
  scene.add([](Canvas& c) { c.unclip(); });

  // Circle labels (only when there are several circles): above each circle, skipped where they
  // would overlap each other or the legend, or leave the axes.
  if (circles.size() > 1) {
    std::vector<Rect> taken{legend_box};
    for (const auto& ci : circles) {
      const Eigen::Vector2d top = dev_pt(ci.centre + Eigen::Vector2d(0.0, r_outer));
      const std::string text = "t = " + short_number(ci.time) + " s";
      const TextSize ts = tm.measure(text, kNoteSize);
      const Rect box{top.x() - 0.5 * ts.width - 2.0, top.y() - 4.0 - ts.height() - 2.0,
                     ts.width + 4.0, ts.height() + 4.0};
      if (!(plot.contains(box.x, box.y) && plot.contains(box.right(), box.bottom()))) continue;
      if (std::any_of(taken.begin(), taken.end(), [&](const Rect& o) { return o.overlaps(box); }))
        continue;
      taken.push_back(box);
      scene.add([top, text, alpha = ci.current](Canvas& c) {
        c.text(top.x(), top.y() - 5.0, text, kNoteSize,
               alpha ? kTargetRed : lighten(kTargetRed, 0.2), HAlign::kCentre, VAlign::kBottom);
      });
    }
  }

  // Frame, ticks, labels, title.
  scene.add([plot, xt, yt, tr, title, label_size](Canvas& c) {
    const Stroke frame{kAxis, 1.0, Dash::kSolid, 1.0};
    c.rectangle_outline(plot, frame);
    for (double v : xt.values) {
      const double x = tr.origin_x + tr.scale_x * v;
      c.line(x, plot.bottom(), x, plot.bottom() + 5.0, frame);
      c.text(x, plot.bottom() + 8.0, tick_label(v, xt.decimals), kTickSize, kAxis, HAlign::kCentre,
             VAlign::kTop);
    }
    for (double v : yt.values) {
      const double y = tr.origin_y + tr.scale_y * v;
      c.line(plot.x - 5.0, y, plot.x, y, frame);
      c.text(plot.x - 8.0, y, tick_label(v, yt.decimals), kTickSize, kAxis, HAlign::kRight,
             VAlign::kMiddle);
    }
    const double xlabel_y = plot.bottom() + 8.0 + kTickSize * 0.95 + 10.0;
    c.text(plot.x + 0.5 * plot.w, xlabel_y, "x [m]", kLabelSize, kAxis, HAlign::kCentre,
           VAlign::kTop);
    c.text(14.0 + label_size.ascent, plot.y + 0.5 * plot.h, "y [m]", kLabelSize, kAxis,
           HAlign::kCentre, VAlign::kBaseline, false, -0.5 * std::numbers::pi);
    c.text(plot.x, 16.0, title, kTitleSize, kBlack, HAlign::kLeft, VAlign::kTop, true);
  });
  add_legend(scene, legend, legend_box);
  return scene;
}

}  // namespace vigil::plot::detail
