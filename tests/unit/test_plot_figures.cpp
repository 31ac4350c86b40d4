// The static figures (plot/figures.hpp), checked on what they contain: decoded PNGs have the
// requested size, each UAV's colour at the pixel where its trajectory puts it, and a round no-fly
// disc (equal aspect); SVGs are well-formed with one path per drawn piece in the right style;
// files are byte-identical between renders; bad options are refused before anything is written.
#include <cairo.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "vigil/io/io.hpp"
#include "vigil/mission/mission.hpp"
#include "vigil/plot/figures.hpp"

namespace fs = std::filesystem;
namespace vp = vigil::plot;
namespace vm = vigil::mission;

namespace {

/// Frees cairo's and fontconfig's caches after the last test, so that the leak checker of the
/// sanitizer build reports only real leaks.
class ReleaseFontCaches : public ::testing::Environment {
 public:
  void TearDown() override { vp::release_caches(); }
};
const auto* const kReleaseFontCaches = ::testing::AddGlobalTestEnvironment(new ReleaseFontCaches);

/// The paper's Scenario 2 (the target starts moving at t = 1 s; every UAV's first flight is
/// replanned), flown once for all tests.
class PlotFigures : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    result_ = new vm::MissionResult(vm::run_mission(vm::paper_scenario(2)));
    const auto& s = result_->scenario;
    motion_ = new vigil::target::TargetMotion(s.target, s.duration, s.seed);
  }
  static void TearDownTestSuite() {
    delete result_;
    delete motion_;
  }
  /// An empty scratch directory for this test.
  fs::path scratch(const std::string& name) const {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const fs::path d = fs::temp_directory_path() / ("vigil_plot_" + std::to_string(::getpid()) +
                                                    "_" + info->name() + "_" + name);
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
  }
  static vm::MissionResult* result_;
  static vigil::target::TargetMotion* motion_;
};
vm::MissionResult* PlotFigures::result_ = nullptr;
vigil::target::TargetMotion* PlotFigures::motion_ = nullptr;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A decoded PNG (cairo's reader), freed on scope exit.
class Png {
 public:
  explicit Png(const fs::path& p) : s_(cairo_image_surface_create_from_png(p.c_str())) {}
  ~Png() { cairo_surface_destroy(s_); }
  bool ok() const { return cairo_surface_status(s_) == CAIRO_STATUS_SUCCESS; }
  int width() const { return cairo_image_surface_get_width(s_); }
  int height() const { return cairo_image_surface_get_height(s_); }
  /// (r, g, b) in 0..255 of pixel (x, y).
  std::array<int, 3> at(int x, int y) const {
    cairo_surface_flush(s_);
    const unsigned char* row = cairo_image_surface_get_data(s_) +
                               static_cast<std::ptrdiff_t>(y) * cairo_image_surface_get_stride(s_);
    const std::uint32_t v = reinterpret_cast<const std::uint32_t*>(row)[x];
    return {static_cast<int>((v >> 16) & 0xff), static_cast<int>((v >> 8) & 0xff),
            static_cast<int>(v & 0xff)};
  }

 private:
  cairo_surface_t* s_;
};

std::array<int, 3> bytes_of(const Eigen::Vector3d& c) {
  return {static_cast<int>(std::lround(255.0 * c.x())),
          static_cast<int>(std::lround(255.0 * c.y())),
          static_cast<int>(std::lround(255.0 * c.z()))};
}

Eigen::Vector3d lighten(const Eigen::Vector3d& c, double amount) {
  return c + (Eigen::Vector3d::Ones() - c) * amount;
}

/// The piece of a UAV flown at t, found independently of the library's lookup.
const vm::Piece* flown(const std::vector<vm::Piece>& pieces, double t) {
  for (const auto& p : pieces)
    if (p.flown_from <= t && t < p.flown_to) return &p;
  for (auto it = pieces.rbegin(); it != pieces.rend(); ++it)
    if (it->flown_to > it->flown_from && it->flown_to <= t + 1e-9) return &*it;
  return nullptr;
}

/// Every element is closed in order and there is one root <svg>.
::testing::AssertionResult well_formed_svg(const std::string& svg) {
  std::vector<std::string> stack;
  int roots = 0;
  std::size_t i = 0;
  while ((i = svg.find('<', i)) != std::string::npos) {
    if (svg.compare(i, 4, "<!--") == 0) {
      i = svg.find("-->", i);
      if (i == std::string::npos) return ::testing::AssertionFailure() << "open comment";
      continue;
    }
    const std::size_t end = svg.find('>', i);
    if (end == std::string::npos) return ::testing::AssertionFailure() << "open tag at " << i;
    const std::string tag = svg.substr(i + 1, end - i - 1);
    i = end + 1;
    if (tag.empty() || tag[0] == '?') continue;
    if (tag[0] == '/') {
      const std::string name = tag.substr(1);
      if (stack.empty() || stack.back() != name)
        return ::testing::AssertionFailure() << "</" << name << "> does not close "
                                             << (stack.empty() ? "anything" : stack.back());
      stack.pop_back();
      continue;
    }
    const std::string name = tag.substr(0, tag.find_first_of(" \n\t/"));
    if (stack.empty()) ++roots;
    if (stack.empty() && name != "svg") return ::testing::AssertionFailure() << "root " << name;
    if (tag.back() != '/') stack.push_back(name);
  }
  if (!stack.empty()) return ::testing::AssertionFailure() << "<" << stack.back() << "> not closed";
  if (roots != 1) return ::testing::AssertionFailure() << roots << " root elements";
  return ::testing::AssertionSuccess();
}

/// Stroke colours (r, g, b in [0, 1]) of every <path> of an SVG written by cairo, whose styles
/// read "…stroke:rgb(R%,G%,B%)…". (No std::regex: GCC 12 warns falsely inside it at -O1.)
std::vector<Eigen::Vector3d> path_strokes(const std::string& svg) {
  std::vector<Eigen::Vector3d> out;
  static const std::string kPath = "<path", kStroke = "stroke:rgb(";
  for (std::size_t i = svg.find(kPath); i != std::string::npos; i = svg.find(kPath, i + 1)) {
    const std::size_t end = svg.find('>', i);
    const std::size_t at = svg.find(kStroke, i);
    if (at == std::string::npos || at > end) continue;
    double c[3];
    std::istringstream in(svg.substr(at + kStroke.size(), 64));
    char pct = 0, sep = 0;
    in >> c[0] >> pct >> sep >> c[1] >> pct >> sep >> c[2] >> pct;
    if (in) out.emplace_back(c[0] / 100.0, c[1] / 100.0, c[2] / 100.0);
  }
  return out;
}

int count_colour(const std::vector<Eigen::Vector3d>& strokes, const Eigen::Vector3d& c) {
  int n = 0;
  for (const auto& s : strokes) n += (s - c).cwiseAbs().maxCoeff() < 6e-4 ? 1 : 0;
  return n;
}

}  // namespace

TEST_F(PlotFigures, OptionsValidateNamesTheFieldAndTheRange) {
  vp::FigureOptions o;
  EXPECT_FALSE(o.validate(120.0));
  o.formats.clear();
  EXPECT_NE(o.validate()->find("formats is empty"), std::string::npos);
  o.formats = {vp::Format::kPng, vp::Format::kPng};
  EXPECT_NE(o.validate()->find("formats[1] = png repeats formats[0]"), std::string::npos);
  o = {};
  o.map_width = 100;
  EXPECT_NE(o.validate()->find("map_width = 100 must lie in [320, 6000]"), std::string::npos);
  o = {};
  o.sample_period = 0.0;
  EXPECT_NE(o.validate()->find("sample_period = 0 s"), std::string::npos);
  o = {};
  o.at_times = {50.0, 130.0};
  EXPECT_FALSE(o.validate());  // no duration: only finiteness and sign
  EXPECT_EQ(*o.validate(120.0),
            "at_times[1] = 130 s lies outside the mission's time range [0, 120] s");
  o.at_times = {50.0, 50.0};
  EXPECT_NE(o.validate(120.0)->find("repeats at_times[0]"), std::string::npos);
  o = {};
  o.planned_lighten = 1.0;
  EXPECT_NE(o.validate()->find("planned_lighten = 1 must lie in [0, 1)"), std::string::npos);
  EXPECT_EQ(vp::parse_format("svg"), vp::Format::kSvg);
  EXPECT_FALSE(vp::parse_format("gif"));
}

TEST_F(PlotFigures, SnapshotFileNames) {
  EXPECT_EQ(vp::snapshot_stem(50.0), "map_t050");
  EXPECT_EQ(vp::snapshot_stem(2.5), "map_t002p5");
  EXPECT_EQ(vp::snapshot_stem(120.0), "map_t120");
  EXPECT_EQ(vp::snapshot_stem(0.125), "map_t000p125");
}

TEST_F(PlotFigures, FilesAreWrittenInOrderAndNothingOnBadOptions) {
  const fs::path dir = scratch("out");
  vp::FigureOptions o;
  o.formats = {vp::Format::kSvg, vp::Format::kPng};
  o.at_times = {60.0, 2.0};
  const auto files = vp::render_figures(*result_, *motion_, o, dir);
  std::vector<std::string> names;
  for (const auto& f : files) names.push_back(f.filename().string());
  EXPECT_EQ(names, (std::vector<std::string>{"map.svg", "map.png", "map_t060.svg", "map_t060.png",
                                             "map_t002.svg", "map_t002.png", "histories.svg",
                                             "histories.png"}));
  int on_disk = 0;
  for (const auto& e : fs::directory_iterator(dir)) on_disk += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(on_disk, 8);  // no temporary files left

  const fs::path empty = scratch("bad");
  o.at_times = {500.0};
  try {
    vp::render_figures(*result_, *motion_, o, empty);
    ADD_FAILURE() << "accepted --at 500";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("at_times[0] = 500 s"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[0, 120]"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_empty(empty));
}

TEST_F(PlotFigures, PngHasTheRequestedSizeAndEachUavsColourWhereItsTrajectoryIs) {
  const fs::path dir = scratch("png");
  vp::FigureOptions o;
  o.formats = {vp::Format::kPng};
  o.map_width = 900;
  o.map_height = 760;
  o.histories_width = 800;
  o.histories_height = 1000;
  o.at_times = {2.0, 50.0, 60.0, 95.0};
  vp::render_figures(*result_, *motion_, o, dir);
  {
    const Png h(dir / "histories.png");
    ASSERT_TRUE(h.ok());
    EXPECT_EQ(h.width(), 800);
    EXPECT_EQ(h.height(), 1000);
  }
  int checked = 0;
  for (const double t : o.at_times) {
    const Png img(dir / (vp::snapshot_stem(t) + ".png"));
    ASSERT_TRUE(img.ok()) << t;
    EXPECT_EQ(img.width(), 900);
    EXPECT_EQ(img.height(), 760);
    const vp::MapTransform tr = vp::map_transform(*result_, *motion_, o, t);
    const int m = static_cast<int>(result_->uavs.size());
    std::vector<Eigen::Vector2d> where(m);
    for (int i = 0; i < m; ++i) {
      const vm::Piece* p = flown(result_->uavs[i], t);
      ASSERT_NE(p, nullptr);
      where[i] = tr.to_device(p->trajectory(t));
    }
    for (int i = 0; i < m; ++i) {
      bool alone = true;  // another UAV's marker (drawn later) may cover a close one
      for (int j = 0; j < m; ++j)
        if (j != i && (where[j] - where[i]).norm() < 14.0) alone = false;
      if (!alone) continue;
      const int x = static_cast<int>(std::floor(where[i].x()));
      const int y = static_cast<int>(std::floor(where[i].y()));
      ASSERT_TRUE(x >= 0 && y >= 0 && x < img.width() && y < img.height());
      const auto want = bytes_of(vp::uav_colour(i));
      const auto got = img.at(x, y);
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(got[c], want[c], 1)
            << "UAV " << i << " at t = " << t << " pixel " << x << "," << y;
      ++checked;
    }
  }
  EXPECT_GE(checked, 10);
}

TEST_F(PlotFigures, MapHasEqualAspectOnThePage) {
  const fs::path dir = scratch("aspect");
  vp::FigureOptions o;
  o.formats = {vp::Format::kPng};
  o.map = false;
  o.histories = false;
  o.at_times = {50.0};
  vp::render_figures(*result_, *motion_, o, dir);
  const vp::MapTransform tr = vp::map_transform(*result_, *motion_, o, 50.0);
  EXPECT_NEAR(tr.scale_x, -tr.scale_y, 1e-12 * tr.scale_x);
  const Eigen::Vector2d o0 = tr.to_device({0.0, 0.0});
  EXPECT_NEAR((tr.to_device({1.0, 0.0}) - o0).norm(), (tr.to_device({0.0, 1.0}) - o0).norm(), 1e-9);

  // The no-fly disc around the target at t, measured on the raster: its fill as wide as it is
  // tall, and R_T in radius to within its outline's width. Each half-extent is the larger of its
  // two sides, so that something drawn over one side of the disc (the target's star and path are
  // drawn over its centre) does not shorten it.
  const Png img(dir / "map_t050.png");
  ASSERT_TRUE(img.ok());
  const Eigen::Vector2d c = tr.to_device(motion_->at(50.0).position);
  const double r = result_->scenario.monitoring.no_fly_radius * tr.scale_x;
  const int reach = static_cast<int>(r) + 8;
  int x0 = 1 << 30, x1 = -1, y0 = 1 << 30, y1 = -1;
  // Disc fill: grey 0.55 at opacity 0.45 over white.
  const int fill = static_cast<int>(std::lround(255.0 * (1.0 - 0.45 + 0.45 * 0.55)));
  auto is_fill = [&](int x, int y) {
    const auto p = img.at(x, y);
    return std::abs(p[0] - fill) <= 2 && std::abs(p[1] - fill) <= 2 && std::abs(p[2] - fill) <= 2;
  };
  for (int y = static_cast<int>(c.y()) - reach; y <= static_cast<int>(c.y()) + reach; ++y)
    for (int x = static_cast<int>(c.x()) - reach; x <= static_cast<int>(c.x()) + reach; ++x) {
      // The antialiased outline passes through the fill's grey too, in isolated pixels: a disc
      // pixel has at least two fill pixels among its four neighbours.
      const int neighbours =
          is_fill(x - 1, y) + is_fill(x + 1, y) + is_fill(x, y - 1) + is_fill(x, y + 1);
      if (is_fill(x, y) && neighbours >= 2) {
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
        y0 = std::min(y0, y);
        y1 = std::max(y1, y);
      }
    }
  ASSERT_GE(x1, x0);
  // Pixel k covers [k, k + 1) in device units.
  const double half_w = std::max(c.x() - x0, x1 + 1 - c.x());
  const double half_h = std::max(c.y() - y0, y1 + 1 - c.y());
  EXPECT_NEAR(half_w, half_h, 1.0);
  EXPECT_NEAR(half_w, r, 2.0);
  EXPECT_GT(r, 8.0);  // the disc is big enough for the measurement to mean something
}

TEST_F(PlotFigures, SvgIsWellFormedWithOnePathPerDrawnPiece) {
  const fs::path dir = scratch("svg");
  vp::FigureOptions o;
  o.formats = {vp::Format::kSvg};
  const double T = result_->scenario.duration;
  o.at_times = {0.5, 2.0, 50.0, 60.0};
  vp::render_figures(*result_, *motion_, o, dir);
  std::vector<std::pair<std::string, double>> maps{{"map", T}};
  for (double t : o.at_times) maps.emplace_back(vp::snapshot_stem(t), t);
  int replaced_total = 0;
  for (const auto& [stem, t] : maps) {
    const std::string svg = slurp(dir / (stem + ".svg"));
    ASSERT_TRUE(well_formed_svg(svg)) << stem;
    const auto strokes = path_strokes(svg);
    for (std::size_t i = 0; i < result_->uavs.size(); ++i) {
      // The snapshot semantics, independently: per piece planned by t, the part flown by t; the
      // rest of it, still planned at t (or beyond T); or, when a replan cut it by t, replaced.
      int flown_parts = 0, planned = 0, replaced = 0;
      for (const auto& p : result_->uavs[i]) {
        if (p.planned_at > t + 1e-9) continue;
        if (std::min(p.flown_to, t) > p.flown_from) ++flown_parts;
        if (p.flown_to > t + 1e-9 || p.flown_to >= T - 1e-9) {
          if (p.tf > std::max(t, p.flown_from) + 1e-9) ++planned;
        } else if (p.tf > p.flown_to + 1e-9) {
          ++replaced;
        }
      }
      replaced_total += replaced;
      const Eigen::Vector3d c = vp::uav_colour(static_cast<int>(i));
      // + 1: the UAV's legend swatch.
      EXPECT_EQ(count_colour(strokes, c), flown_parts + 1) << stem << " UAV " << i;
      EXPECT_EQ(count_colour(strokes, lighten(c, o.planned_lighten)), planned)
          << stem << " UAV " << i;
      EXPECT_EQ(count_colour(strokes, lighten(c, o.replaced_lighten)), replaced)
          << stem << " UAV " << i;
    }
  }
  EXPECT_GT(replaced_total, 0);  // Scenario 2 replans: the faint style is exercised
  // Histories: per UAV its speed, turn rate, distance and line-of-sight curves, and its swatch.
  const std::string hist = slurp(dir / "histories.svg");
  ASSERT_TRUE(well_formed_svg(hist));
  const auto strokes = path_strokes(hist);
  for (std::size_t i = 0; i < result_->uavs.size(); ++i)
    EXPECT_EQ(count_colour(strokes, vp::uav_colour(static_cast<int>(i))), 5) << i;
}

TEST_F(PlotFigures, SameMissionGivesByteIdenticalFiles) {
  vp::FigureOptions o;  // PNG, SVG and PDF
  o.at_times = {50.0};
  const fs::path a = scratch("a"), b = scratch("b"), other = scratch("other");
  const auto files = vp::render_figures(*result_, *motion_, o, a);
  // Something else in between: cairo's process-wide counters move on.
  vp::FigureOptions o2;
  o2.formats = {vp::Format::kSvg, vp::Format::kPdf};
  o2.histories = false;
  vp::render_figures(*result_, *motion_, o2, other);
  vp::render_figures(*result_, *motion_, o, b);
  ASSERT_EQ(files.size(), 9u);
  for (const auto& f : files) {
    const std::string x = slurp(f), y = slurp(b / f.filename());
    EXPECT_FALSE(x.empty()) << f;
    EXPECT_TRUE(x == y) << f.filename() << " differs between two renders";
  }
  const std::string pdf = slurp(a / "map.pdf");
  EXPECT_EQ(pdf.rfind("%PDF-", 0), 0u);
  EXPECT_EQ(pdf.find("CreationDate"), std::string::npos);
  EXPECT_NE(pdf.find("/Title"), std::string::npos);
}

TEST_F(PlotFigures, RendersAMissionReadBackFromJson) {
  // What `vigil render` does: mission.json text → parse_mission → the same figures.
  const vm::MissionResult back = vigil::io::parse_mission(vigil::io::mission_json(*result_));
  vp::FigureOptions o;
  o.formats = {vp::Format::kSvg};
  const fs::path a = scratch("direct"), b = scratch("json");
  vp::render_figures(*result_, *motion_, o, a);
  vp::render_figures(back, *motion_, o, b);
  EXPECT_TRUE(slurp(a / "map.svg") == slurp(b / "map.svg"));
  EXPECT_TRUE(slurp(a / "histories.svg") == slurp(b / "histories.svg"));
}
