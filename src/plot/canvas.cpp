#include "canvas.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <png.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <csetjmp>
#include <cstdint>
#include <cstring>
#include <map>
#include <numbers>
#include <stdexcept>

namespace vigil::plot::detail {

namespace {

constexpr const char* kFont = "DejaVu Sans";
/// Cap height and descender of DejaVu Sans as fractions of the font size: fixed metrics for
/// vertical alignment (ink extents would move a label with its letters).
constexpr double kAscent = 0.73, kDescent = 0.22;
constexpr double kSubscriptScale = 0.72, kSubscriptDrop = 0.22;

/// Okabe & Ito's colour-blind-safe palette without its red-like vermillion (the target's colour)
/// and yellow (too light on white); then Paul Tol's muted scheme for larger fleets.
constexpr Colour kUavPalette[] = {
    {0.000, 0.447, 0.698},  // blue
    {0.902, 0.624, 0.000},  // orange
    {0.000, 0.620, 0.451},  // bluish green
    {0.800, 0.475, 0.655},  // reddish purple
    {0.337, 0.706, 0.914},  // sky blue
    {0.200, 0.133, 0.533},  // indigo
    {0.533, 0.133, 0.333},  // wine
    {0.600, 0.600, 0.200},  // olive
};
constexpr Colour kPairPalette[] = {
    {0.20, 0.20, 0.20}, {0.55, 0.35, 0.10}, {0.35, 0.50, 0.25}, {0.40, 0.30, 0.60},
    {0.15, 0.45, 0.55}, {0.60, 0.25, 0.35}, {0.45, 0.45, 0.45}, {0.25, 0.25, 0.60},
};

void set_font_options(cairo_t* cr) {
  cairo_font_options_t* fo = cairo_font_options_create();
  cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
  cairo_set_font_options(cr, fo);
  cairo_font_options_destroy(fo);
}

void select_font(cairo_t* cr, double size, bool bold) {
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

/// A label split into runs: normal text and "_{…}" subscripts.
struct Run {
  std::string text;
  bool subscript = false;
};
std::vector<Run> runs_of(const std::string& s) {
  std::vector<Run> out;
  std::string cur;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '_' && i + 1 < s.size() && s[i + 1] == '{') {
      const std::size_t close = s.find('}', i + 2);
      if (close != std::string::npos) {
        if (!cur.empty()) out.push_back({cur, false});
        cur.clear();
        out.push_back({s.substr(i + 2, close - i - 2), true});
        i = close;
        continue;
      }
    }
    cur += s[i];
  }
  if (!cur.empty()) out.push_back({cur, false});
  return out;
}

double advance(cairo_t* cr, const std::string& text) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  return e.x_advance;
}

TextSize measure_with(cairo_t* cr, const std::string& text, double size, bool bold) {
  TextSize t;
  bool sub = false;
  for (const Run& r : runs_of(text)) {
    select_font(cr, r.subscript ? size * kSubscriptScale : size, bold);
    t.width += advance(cr, r.text);
    sub = sub || r.subscript;
  }
  t.ascent = kAscent * size;
  t.descent = kDescent * size + (sub ? kSubscriptDrop * size * 0.5 : 0.0);
  return t;
}

cairo_status_t append(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

/// cairo numbers the groups of an SVG file with a process-wide counter ("surface17"): renumber
/// them by first appearance, so that a file's bytes do not depend on what was drawn before it.
std::string renumber_svg_ids(const std::string& svg) {
  static const std::string kWord = "surface";
  std::map<std::string, int> ids;
  std::string out;
  out.reserve(svg.size());
  std::size_t i = 0;
  while (i < svg.size()) {
    const std::size_t at = svg.find(kWord, i);
    if (at == std::string::npos) break;
    std::size_t end = at + kWord.size();
    while (end < svg.size() && std::isdigit(static_cast<unsigned char>(svg[end]))) ++end;
    const bool numbered = end > at + kWord.size();
    const bool is_ref = at >= 1 && (svg[at - 1] == '#' || svg[at - 1] == '"');
    out.append(svg, i, at - i);
    if (numbered && is_ref) {
      const std::string n = svg.substr(at + kWord.size(), end - at - kWord.size());
      const auto [it, inserted] = ids.emplace(n, static_cast<int>(ids.size()) + 1);
      out += kWord;
      out += std::to_string(it->second);
    } else {
      out.append(svg, at, end - at);
    }
    i = end;
  }
  out.append(svg, i, std::string::npos);
  return out;
}

void png_append(png_structp png, png_bytep data, png_size_t length) {
  static_cast<std::string*>(png_get_io_ptr(png))
      ->append(reinterpret_cast<const char*>(data), length);
}
void png_flush(png_structp) {}

/// The RGB24 image surface as an 8-bit RGB PNG (libpng at zlib's fastest level with the "Sub"
/// filter: several times faster than cairo's own writer for line art on white, files about as
/// large). False when libpng fails.
bool encode_png(cairo_surface_t* surface, std::string& out, std::vector<png_byte>& row) {
  const int w = cairo_image_surface_get_width(surface), h = cairo_image_surface_get_height(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  const unsigned char* data = cairo_image_surface_get_data(surface);
  row.assign(static_cast<std::size_t>(w) * 3, 0);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    return false;
  }
  // No object with a destructor lives between here and the calls that may longjmp back.
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, &out, png_append, png_flush);
  png_set_IHDR(png, info, static_cast<png_uint_32>(w), static_cast<png_uint_32>(h), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 1);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_write_info(png, info);
  for (int y = 0; y < h; ++y) {
    // RGB24 pixels are native-endian 32-bit words 0x00RRGGBB.
    const auto* px =
        reinterpret_cast<const std::uint32_t*>(data + static_cast<std::size_t>(y) * stride);
    for (int x = 0; x < w; ++x) {
      const std::uint32_t v = px[x];
      row[3 * x] = static_cast<png_byte>((v >> 16) & 0xff);
      row[3 * x + 1] = static_cast<png_byte>((v >> 8) & 0xff);
      row[3 * x + 2] = static_cast<png_byte>(v & 0xff);
    }
    png_write_row(png, row.data());
  }
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

void check(cairo_status_t status, const char* what) {
  if (status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(std::string("cairo: ") + what + ": " + cairo_status_to_string(status));
}

}  // namespace

Colour uav_colour(int i) {
  constexpr int n = static_cast<int>(std::size(kUavPalette));
  return kUavPalette[((i % n) + n) % n];
}
Colour pair_colour(int k) {
  constexpr int n = static_cast<int>(std::size(kPairPalette));
  return kPairPalette[((k % n) + n) % n];
}
Colour lighten(Colour c, double amount) {
  return {c.r + (1.0 - c.r) * amount, c.g + (1.0 - c.g) * amount, c.b + (1.0 - c.b) * amount};
}

// ---- TextMeasure -------------------------------------------------------------------------------

TextMeasure::TextMeasure()
    : surface_(cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1)), cr_(cairo_create(surface_)) {
  set_font_options(cr_);
}
TextMeasure::~TextMeasure() {
  cairo_destroy(cr_);
  cairo_surface_destroy(surface_);
}
TextSize TextMeasure::measure(const std::string& text, double size, bool bold) const {
  return measure_with(cr_, text, size, bold);
}

// ---- Canvas ------------------------------------------------------------------------------------

Canvas::Canvas(Format format, int width, int height, const std::string& title) : format_(format) {
  bytes_.reserve(std::size_t{1} << 20);  // most figures are smaller: no regrowth while writing
  switch (format) {
    case Format::kPng:
      surface_ = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
      break;
    case Format::kSvg:
      surface_ = cairo_svg_surface_create_for_stream(append, &bytes_, width, height);
      cairo_svg_surface_restrict_to_version(surface_, CAIRO_SVG_VERSION_1_1);
      break;
    case Format::kPdf:
      surface_ = cairo_pdf_surface_create_for_stream(append, &bytes_, width, height);
      // No creation date (cairo writes the current time otherwise): deterministic bytes.
      cairo_pdf_surface_set_metadata(surface_, CAIRO_PDF_METADATA_CREATE_DATE, "");
      cairo_pdf_surface_set_metadata(surface_, CAIRO_PDF_METADATA_TITLE, title.c_str());
      cairo_pdf_surface_set_metadata(surface_, CAIRO_PDF_METADATA_CREATOR, "vigil");
      break;
  }
  cr_ = cairo_create(surface_);
  set_font_options(cr_);
  cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
  cairo_set_source_rgb(cr_, 1.0, 1.0, 1.0);
  cairo_paint(cr_);
}

Canvas::~Canvas() {
  if (cr_) cairo_destroy(cr_);
  if (surface_) cairo_surface_destroy(surface_);
}

std::string Canvas::finish() {
  check(cairo_status(cr_), "drawing");
  cairo_destroy(cr_);
  cr_ = nullptr;
  if (format_ == Format::kPng) {
    cairo_surface_flush(surface_);
    std::vector<png_byte> row;
    if (!encode_png(surface_, bytes_, row))
      throw std::runtime_error("libpng: cannot encode the PNG");
  } else {
    cairo_surface_finish(surface_);
    check(cairo_surface_status(surface_), "writing");
  }
  cairo_surface_destroy(surface_);
  surface_ = nullptr;
  return format_ == Format::kSvg ? renumber_svg_ids(bytes_) : std::move(bytes_);
}

TextSize Canvas::measure(const std::string& text, double size, bool bold) const {
  return measure_with(cr_, text, size, bold);
}

void Canvas::text(double x, double y, const std::string& text, double size, Colour colour, HAlign h,
                  VAlign v, bool bold, double angle) {
  const TextSize t = measure(text, size, bold);
  double dx = 0.0, dy = 0.0;
  if (h == HAlign::kCentre) dx = -0.5 * t.width;
  if (h == HAlign::kRight) dx = -t.width;
  if (v == VAlign::kTop) dy = t.ascent;
  if (v == VAlign::kMiddle) dy = 0.5 * t.ascent;
  if (v == VAlign::kBottom) dy = -t.descent;
  cairo_save(cr_);
  cairo_translate(cr_, x, y);
  if (angle != 0.0) cairo_rotate(cr_, angle);
  cairo_set_source_rgb(cr_, colour.r, colour.g, colour.b);
  double pen = dx;
  for (const Run& r : runs_of(text)) {
    const double s = r.subscript ? size * kSubscriptScale : size;
    select_font(cr_, s, bold);
    cairo_move_to(cr_, pen, dy + (r.subscript ? kSubscriptDrop * size : 0.0));
    cairo_show_text(cr_, r.text.c_str());
    pen += advance(cr_, r.text);
  }
  cairo_restore(cr_);
}

void Canvas::apply(const Stroke& s) {
  cairo_set_source_rgba(cr_, s.colour.r, s.colour.g, s.colour.b, s.alpha);
  cairo_set_line_width(cr_, s.width);
  switch (s.dash) {
    case Dash::kSolid:
      cairo_set_dash(cr_, nullptr, 0, 0.0);
      cairo_set_line_cap(cr_, CAIRO_LINE_CAP_BUTT);
      break;
    case Dash::kDashed: {
      const double d[] = {3.5 * s.width + 2.0, 2.2 * s.width + 1.5};
      cairo_set_dash(cr_, d, 2, 0.0);
      cairo_set_line_cap(cr_, CAIRO_LINE_CAP_BUTT);
      break;
    }
    case Dash::kDotted: {
      const double d[] = {0.0, 2.5 * s.width + 1.5};
      cairo_set_dash(cr_, d, 2, 0.0);
      cairo_set_line_cap(cr_, CAIRO_LINE_CAP_ROUND);
      break;
    }
  }
}

void Canvas::polyline(const std::vector<double>& xy, const Stroke& s) {
  bool open = false, any = false;
  for (std::size_t i = 0; i + 1 < xy.size(); i += 2) {
    const double x = xy[i], y = xy[i + 1];
    if (!std::isfinite(x) || !std::isfinite(y)) {
      open = false;
      continue;
    }
    if (open) {
      cairo_line_to(cr_, x, y);
    } else {
      cairo_move_to(cr_, x, y);
      open = true;
    }
    any = true;
  }
  if (!any) return;
  apply(s);
  cairo_stroke(cr_);
}

void Canvas::line(double x0, double y0, double x1, double y1, const Stroke& s) {
  cairo_move_to(cr_, x0, y0);
  cairo_line_to(cr_, x1, y1);
  apply(s);
  cairo_stroke(cr_);
}

void Canvas::rectangle(const Rect& r, const Colour& fill, double alpha) {
  cairo_rectangle(cr_, r.x, r.y, r.w, r.h);
  cairo_set_source_rgba(cr_, fill.r, fill.g, fill.b, alpha);
  cairo_fill(cr_);
}

void Canvas::rectangle_outline(const Rect& r, const Stroke& s) {
  cairo_rectangle(cr_, r.x, r.y, r.w, r.h);
  apply(s);
  cairo_stroke(cr_);
}

void Canvas::circle(double cx, double cy, double radius, const Colour* fill, double fill_alpha,
                    const Stroke* outline) {
  cairo_new_sub_path(cr_);
  cairo_arc(cr_, cx, cy, radius, 0.0, 2.0 * std::numbers::pi);
  if (fill) {
    cairo_set_source_rgba(cr_, fill->r, fill->g, fill->b, fill_alpha);
    if (outline) {
      cairo_fill_preserve(cr_);
    } else {
      cairo_fill(cr_);
    }
  }
  if (outline) {
    apply(*outline);
    cairo_stroke(cr_);
  }
  cairo_new_path(cr_);
}

void Canvas::star(double cx, double cy, double radius, Colour colour, bool hollow) {
  constexpr double kInner = 0.45;
  for (int k = 0; k < 10; ++k) {
    const double a = -0.5 * std::numbers::pi + k * std::numbers::pi / 5.0;
    const double r = (k % 2 == 0) ? radius : kInner * radius;
    if (k == 0) {
      cairo_move_to(cr_, cx + r * std::cos(a), cy + r * std::sin(a));
    } else {
      cairo_line_to(cr_, cx + r * std::cos(a), cy + r * std::sin(a));
    }
  }
  cairo_close_path(cr_);
  const Colour fill = hollow ? kWhite : colour;
  cairo_set_source_rgb(cr_, fill.r, fill.g, fill.b);
  cairo_fill_preserve(cr_);
  const Colour edge = hollow ? colour : Colour{0.35 * colour.r, 0.35 * colour.g, 0.35 * colour.b};
  apply({edge, hollow ? 1.6 : 1.0, Dash::kSolid, 1.0});
  cairo_stroke(cr_);
}

void Canvas::arrowhead(double cx, double cy, double size, double heading, Colour fill) {
  const double ux = std::cos(heading), uy = std::sin(heading);
  const double vx = -uy, vy = ux;
  cairo_move_to(cr_, cx + size * ux, cy + size * uy);
  cairo_line_to(cr_, cx - 0.6 * size * ux + 0.55 * size * vx,
                cy - 0.6 * size * uy + 0.55 * size * vy);
  cairo_line_to(cr_, cx - 0.35 * size * ux, cy - 0.35 * size * uy);
  cairo_line_to(cr_, cx - 0.6 * size * ux - 0.55 * size * vx,
                cy - 0.6 * size * uy - 0.55 * size * vy);
  cairo_close_path(cr_);
  cairo_set_source_rgb(cr_, fill.r, fill.g, fill.b);
  cairo_fill_preserve(cr_);
  apply({kBlack, 1.0, Dash::kSolid, 1.0});
  cairo_stroke(cr_);
}

void Canvas::clip(const Rect& r) {
  cairo_save(cr_);
  cairo_rectangle(cr_, r.x, r.y, r.w, r.h);
  cairo_clip(cr_);
}

void Canvas::unclip() {
  cairo_restore(cr_);
}

}  // namespace vigil::plot::detail
