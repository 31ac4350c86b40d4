#pragma once
/// \file
/// A small drawing layer over cairo (internal to src/plot): one drawing code for PNG, SVG and PDF.
/// Device units: pixels (PNG) or points (SVG, PDF); origin top left, y down. Text is DejaVu Sans
/// through cairo's font selection, with metric hinting off so that text extents, and hence the
/// layout, are the same on every surface. Labels may contain "_{…}" for a subscript.

#include <cairo.h>

#include <memory>
#include <string>
#include <vector>

#include "vigil/plot/figures.hpp"
#include "vigil/plot/layout.hpp"

namespace vigil::plot::detail {

struct Colour {
  double r = 0.0, g = 0.0, b = 0.0;
};
constexpr Colour kBlack{0.0, 0.0, 0.0};
constexpr Colour kWhite{1.0, 1.0, 1.0};
constexpr Colour kAxis{0.15, 0.15, 0.15};
constexpr Colour kGrid{0.90, 0.90, 0.90};
constexpr Colour kTargetRed{0.80, 0.10, 0.12};
constexpr Colour kNoFlyGrey{0.55, 0.55, 0.55};
Colour uav_colour(int i);
Colour pair_colour(int k);
/// `c` mixed with white: 0 keeps it, 1 gives white.
Colour lighten(Colour c, double amount);

enum class Dash { kSolid, kDashed, kDotted };

struct Stroke {
  Colour colour = kBlack;
  double width = 1.0;  ///< device units
  Dash dash = Dash::kSolid;
  double alpha = 1.0;
};

enum class HAlign { kLeft, kCentre, kRight };
enum class VAlign { kTop, kMiddle, kBaseline, kBottom };

struct TextSize {
  double width = 0.0, ascent = 0.0, descent = 0.0;
  double height() const { return ascent + descent; }
};

/// Text extents without a drawing (a 1×1 image surface with the canvases' font options).
class TextMeasure {
 public:
  TextMeasure();
  ~TextMeasure();
  TextMeasure(const TextMeasure&) = delete;
  TextMeasure& operator=(const TextMeasure&) = delete;
  TextSize measure(const std::string& text, double size, bool bold = false) const;

 private:
  cairo_surface_t* surface_;
  cairo_t* cr_;
};

/// One figure being drawn onto one surface.
class Canvas {
 public:
  /// A `width` × `height` white page in `format`; `title` goes into the PDF's metadata.
  Canvas(Format format, int width, int height, const std::string& title);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  /// Finishes the drawing and returns the file's bytes (SVG surface ids renumbered per file).
  /// Throws std::runtime_error when cairo reports an error.
  std::string finish();

  TextSize measure(const std::string& text, double size, bool bold = false) const;
  /// Draws `text` anchored at (x, y); `angle` (rad) rotates it about the anchor (−π/2: upwards).
  void text(double x, double y, const std::string& text, double size, Colour colour,
            HAlign h = HAlign::kLeft, VAlign v = VAlign::kBaseline, bool bold = false,
            double angle = 0.0);

  /// Open polyline through points (x0, y0, x1, y1, …); non-finite coordinates break it.
  void polyline(const std::vector<double>& xy, const Stroke& s);
  void line(double x0, double y0, double x1, double y1, const Stroke& s);
  void rectangle(const Rect& r, const Colour& fill, double alpha);
  void rectangle_outline(const Rect& r, const Stroke& s);
  void circle(double cx, double cy, double radius, const Colour* fill, double fill_alpha,
              const Stroke* outline);
  /// A five-pointed star of outer radius `radius`, filled (or white-filled when hollow).
  void star(double cx, double cy, double radius, Colour colour, bool hollow);
  /// An isosceles triangle pointing along `heading` (rad, device angle measured with y down).
  void arrowhead(double cx, double cy, double size, double heading, Colour fill);

  void clip(const Rect& r);
  void unclip();

 private:
  void apply(const Stroke& s);
  Format format_;
  cairo_surface_t* surface_;
  cairo_t* cr_;
  std::string bytes_;
};

}  // namespace vigil::plot::detail
