// The figures' geometry (plot/layout.hpp): nice ticks cover their range with labels that do not
// overlap, equal aspect gives one scale on both axes, a legend goes where it covers no data,
// margin labels are spread apart, and simplified polylines stay within their tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "vigil/plot/layout.hpp"

namespace vp = vigil::plot;

namespace {

/// A label extent of 7 device units per character (a fixed-width stand-in for text widths);
/// U+2212 (3 bytes in UTF-8) counts as one character.
double fake_width(const std::string& s) {
  double n = 0.0;
  for (unsigned char c : s) n += (c & 0xC0) != 0x80 ? 1.0 : 0.0;
  return 7.0 * n;
}

bool is_nice(double step) {
  const double mant = step / std::pow(10.0, std::floor(std::log10(step) + 1e-12));
  for (double m : {1.0, 2.0, 2.5, 5.0})
    if (std::abs(mant - m) < 1e-9 * m) return true;
  return false;
}

}  // namespace

TEST(PlotLayout, NiceStepIsTheSmallestNiceNumberThatFits) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> exponent(-4.0, 5.0);
  std::uniform_int_distribution<int> intervals(1, 12);
  for (int k = 0; k < 5000; ++k) {
    const double span = std::pow(10.0, exponent(rng));
    const int n = intervals(rng);
    const double step = vp::nice_step(span, n);
    ASSERT_TRUE(is_nice(step)) << span << " " << n << " -> " << step;
    EXPECT_LE(span / step, n * (1.0 + 1e-9)) << span << " " << n;
    // The next smaller nice number would need more than n intervals.
    const double decade = std::pow(10.0, std::floor(std::log10(step) + 1e-12));
    const double mant = step / decade;
    double next_smaller = 0.5 * decade;  // the nice number before 1·10^k
    if (std::abs(mant - 2.0) < 1e-9) next_smaller = decade;
    if (std::abs(mant - 2.5) < 1e-9) next_smaller = 2.0 * decade;
    if (std::abs(mant - 5.0) < 1e-9) next_smaller = 2.5 * decade;
    EXPECT_GT(span / next_smaller, n * (1.0 - 1e-9)) << span << " " << n << " " << step;
  }
  EXPECT_THROW(vp::nice_step(0.0, 5), std::invalid_argument);
  EXPECT_THROW(vp::nice_step(1.0, 0), std::invalid_argument);
}

TEST(PlotLayout, TicksWithinAreExactMultiplesInsideTheRange) {
  const vp::Ticks t = vp::ticks_within(-0.3, 1.01, 0.1);
  ASSERT_EQ(t.values.size(), 14u);
  EXPECT_EQ(t.values.front(), -3 * 0.1);
  EXPECT_EQ(t.values[3], 0.0);  // exactly zero, not 5.5e-17
  EXPECT_EQ(t.decimals, 1);
  EXPECT_EQ(vp::decimals_for(0.25), 2);
  EXPECT_EQ(vp::decimals_for(50.0), 0);
  // An end that is a multiple up to rounding is included.
  EXPECT_EQ(vp::ticks_within(0.0, 0.1 * 3, 0.1).values.size(), 4u);
}

TEST(PlotLayout, TickLabelsUseATrueMinusAndNeverNegativeZero) {
  EXPECT_EQ(vp::tick_label(-50.0, 0), "\u221250");
  EXPECT_EQ(vp::tick_label(-1e-17, 1), "0.0");
  EXPECT_EQ(vp::tick_label(2.5, 1), "2.5");
  EXPECT_EQ(vp::tick_label(100.0, 0), "100");
}

TEST(PlotLayout, ChosenTicksCoverTheRangeAndTheirLabelsDoNotOverlap) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> centre(-500.0, 500.0), logspan(-2.0, 3.5),
      length(60.0, 1400.0);
  for (int k = 0; k < 3000; ++k) {
    const double span = std::pow(10.0, logspan(rng));
    const double lo = centre(rng), hi = lo + span, len = length(rng);
    for (bool cover : {false, true}) {
      vp::Range r;
      const vp::Ticks t = vp::choose_ticks(lo, hi, len, fake_width, 12.0, cover, &r);
      // Steps of a quarter of the span or more leave room for two labels (of at most 8
      // characters here) once the axis is 4 × (56 + 12) long.
      const bool room = len >= 4.0 * (8 * 7.0 + 12.0);
      if (room) {
        ASSERT_GE(t.values.size(), 2u) << lo << " " << hi << " " << len;
      }
      ASSERT_GE(t.values.size(), 1u);
      EXPECT_TRUE(is_nice(t.step)) << t.step;
      if (cover) {
        EXPECT_LE(r.lo, lo);
        EXPECT_GE(r.hi, hi);
      }
      if (cover && room) {
        EXPECT_NEAR(t.values.front(), r.lo, 1e-9 * std::max(1.0, std::abs(r.lo)));
        EXPECT_NEAR(t.values.back(), r.hi, 1e-9 * std::max(1.0, std::abs(r.hi)));
      } else if (!cover) {
        EXPECT_EQ(r.lo, lo);
        EXPECT_EQ(r.hi, hi);
        EXPECT_GE(t.values.front(), lo - 1e-9 * span);
        EXPECT_LE(t.values.back(), hi + 1e-9 * span);
      }
      for (std::size_t i = 1; i < t.values.size(); ++i) {
        const double gap = (t.values[i] - t.values[i - 1]) / r.span() * len;
        const double need = 0.5 * (fake_width(vp::tick_label(t.values[i], t.decimals)) +
                                   fake_width(vp::tick_label(t.values[i - 1], t.decimals))) +
                            12.0;
        EXPECT_GE(gap, need - 1e-9) << lo << " " << hi << " " << len;
      }
      // Labels are distinct (enough decimals for the step).
      for (std::size_t i = 1; i < t.values.size(); ++i)
        EXPECT_NE(vp::tick_label(t.values[i], t.decimals),
                  vp::tick_label(t.values[i - 1], t.decimals));
    }
  }
}

TEST(PlotLayout, EqualAspectHasOneScaleAndKeepsTheData) {
  vp::Range x{0.0, 460.0}, y{-50.0, 105.0};
  vp::equal_aspect(x, y, 900.0, 780.0);
  EXPECT_NEAR(900.0 / x.span(), 780.0 / y.span(), 1e-12);
  EXPECT_LE(x.lo, 0.0);
  EXPECT_GE(x.hi, 460.0);
  EXPECT_LE(y.lo, -50.0);
  EXPECT_GE(y.hi, 105.0);
  EXPECT_NEAR(0.5 * (y.lo + y.hi), 27.5, 1e-12);  // widened about the centre
  vp::Range px{3.0, 3.0}, py{1.0, 2.0};           // a zero span is treated as 1
  vp::equal_aspect(px, py, 100.0, 100.0);
  EXPECT_NEAR(px.span(), 1.0, 1e-12);
}

TEST(PlotLayout, LegendBoxGoesToTheCornerWithoutData) {
  const vp::Rect area{0.0, 0.0, 400.0, 300.0};
  std::vector<double> pts;
  // Data in the top half and the bottom-right quarter: only bottom left is free.
  for (int i = 0; i <= 400; i += 5) {
    pts.push_back(i);
    pts.push_back(20.0 + 0.2 * i);
  }
  for (int i = 220; i <= 400; i += 5) {
    pts.push_back(i);
    pts.push_back(250.0);
  }
  int covered = -1;
  const vp::Rect box = vp::place_box(area, 120.0, 80.0, pts, 10.0, &covered);
  EXPECT_EQ(covered, 0);
  EXPECT_DOUBLE_EQ(box.x, 10.0);
  EXPECT_DOUBLE_EQ(box.bottom(), 290.0);
}

TEST(PlotLayout, SpreadLabelsDoNotOverlapAndStayInside) {
  const std::vector<double> wanted{100.0, 101.0, 102.0, 150.0, 5.0};
  const std::vector<double> ext(wanted.size(), 10.0);
  const auto y = vp::spread_labels(wanted, ext, 2.0, 0.0, 200.0);
  ASSERT_EQ(y.size(), wanted.size());
  for (std::size_t i = 0; i < y.size(); ++i) {
    EXPECT_GE(y[i] - 5.0, 0.0 - 1e-9);
    EXPECT_LE(y[i] + 5.0, 200.0 + 1e-9);
    for (std::size_t j = 0; j < i; ++j) EXPECT_GE(std::abs(y[i] - y[j]), 12.0 - 1e-9) << i << j;
  }
  EXPECT_NEAR(y[1], 101.0, 1e-9);  // the middle of a symmetric cluster stays
  EXPECT_NEAR(y[3], 150.0, 1e-9);  // far labels do not move
  EXPECT_NEAR(y[4], 5.0, 1e-9);    // at the edge: touching is allowed
}

TEST(PlotLayout, SimplifiedPolylineStaysWithinItsTolerance) {
  std::vector<double> xy;
  for (int i = 0; i <= 3000; ++i) {
    const double t = i * 0.01;
    if (i == 1500) {  // a break
      xy.push_back(std::numeric_limits<double>::quiet_NaN());
      xy.push_back(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    xy.push_back(40.0 * t);
    xy.push_back(300.0 + 120.0 * std::sin(0.7 * t) + 3.0 * std::sin(9.0 * t));
  }
  const double tol = 0.1;
  const auto s = vp::simplify_polyline(xy, tol);
  EXPECT_LT(s.size(), xy.size() / 3);
  int breaks = 0;
  for (std::size_t j = 0; j < s.size(); j += 2) breaks += std::isfinite(s[j]) ? 0 : 1;
  EXPECT_EQ(breaks, 1);
  // Every original point lies within tol of the simplified segment of its run.
  const auto dist = [](double px, double py, double ax, double ay, double bx, double by) {
    const double dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy;
    const double u = l2 > 0 ? std::clamp(((px - ax) * dx + (py - ay) * dy) / l2, 0.0, 1.0) : 0.0;
    return std::hypot(px - ax - u * dx, py - ay - u * dy);
  };
  for (std::size_t j = 0; j < xy.size(); j += 2) {
    if (!std::isfinite(xy[j])) continue;
    double best = 1e300;
    for (std::size_t k = 0; k + 3 < s.size(); k += 2) {
      if (!std::isfinite(s[k]) || !std::isfinite(s[k + 2])) continue;
      best = std::min(best, dist(xy[j], xy[j + 1], s[k], s[k + 1], s[k + 2], s[k + 3]));
    }
    ASSERT_LE(best, tol + 1e-9) << j;
  }
  EXPECT_EQ(s.front(), xy.front());
  EXPECT_EQ(s.back(), xy.back());
}
