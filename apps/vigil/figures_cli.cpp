#include "figures_cli.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "vigil/io/io.hpp"

namespace vigil::cli {

namespace {

namespace fs = std::filesystem;
constexpr int kOk = 0, kBadInput = 2;

std::string num(double v) {
  return bernstein::detail::format_number(v);
}

}  // namespace

void add_figure_options(CLI::App* cmd, FigureArgs& args, bool with_disable) {
  cmd->add_option("--at", args.at,
                  "Also draw a map snapshot at this time (s, in [0, T]): what had been flown and "
                  "what was still planned then; repeatable (--at 2 --at 50) or comma-separated")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->delimiter(',')
      ->type_name("T");
  cmd->add_option("--format", args.formats,
                  "Figure formats, comma-separated: png, svg, pdf (default: all three)")
      ->type_name("LIST");
  if (with_disable)
    cmd->add_flag("--no-figures", args.none,
                  "Do not draw the figures (map.*, histories.*, map_tNNN.*)");
}

std::optional<std::string> figure_options(const FigureArgs& args, double duration,
                                          plot::FigureOptions& out) {
  out = plot::FigureOptions{};
  if (!args.formats.empty()) {
    out.formats.clear();
    std::istringstream in(args.formats);
    for (std::string name; std::getline(in, name, ',');) {
      const auto f = plot::parse_format(name);
      if (!f)
        return "--format: unknown format '" + name + "' in '" + args.formats +
               "'; allowed: png, svg, pdf (comma-separated)";
      for (plot::Format g : out.formats)
        if (g == *f) return "--format: '" + name + "' is given twice in '" + args.formats + "'";
      out.formats.push_back(*f);
    }
    if (out.formats.empty()) return "--format: no format given; allowed: png, svg, pdf";
  }
  for (std::size_t i = 0; i < args.at.size(); ++i) {
    const double t = args.at[i];
    if (!std::isfinite(t) || t < 0.0 || t > duration)
      return "--at " + num(t) + ": outside the mission's time range [0, " + num(duration) + "] s";
    for (std::size_t j = 0; j < i; ++j)
      if (plot::snapshot_stem(args.at[j]) == plot::snapshot_stem(t))
        return "--at " + num(t) + ": given twice (as " + num(args.at[j]) + ")";
  }
  out.at_times = args.at;
  if (auto why = out.validate(duration)) return "figure options: " + *why;
  return std::nullopt;
}

CLI::App* add_render_command(CLI::App& app, RenderArgs& args) {
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Draw the figures of a mission.json: DIR/map.*, DIR/histories.* and map snapshots "
      "(docs/figures.md)");
  cmd->add_option("mission", args.mission, "A mission.json written by vigil run")
      ->required()
      ->type_name("DIR/mission.json");
  cmd->add_option("--out,-o", args.out,
                  "Output directory (default: the directory of the mission file); created if "
                  "missing; figures in it are replaced atomically")
      ->type_name("DIR2");
  cmd->add_flag("--quiet,-q", args.quiet, "Do not list the files written");
  add_figure_options(cmd, args.figures, false);
  cmd->footer(
      "Exit codes: 0 the figures were written; 2 the file cannot be read or is not a valid\n"
      "mission.json, a bad option (--at outside [0, T], unknown --format), or an output that\n"
      "cannot be written (nothing is written on bad input).");
  return cmd;
}

int render(const RenderArgs& args) {
  mission::MissionResult result;
  std::optional<target::TargetMotion> motion;
  try {
    result = io::parse_mission(io::read_file(args.mission), args.mission);
    const auto& s = result.scenario;
    motion.emplace(s.target, s.duration, s.seed);
  } catch (const std::exception& e) {  // InputError, or a target the motion model rejects
    std::fprintf(stderr, "vigil: %s\n", e.what());
    return kBadInput;
  }
  plot::FigureOptions options;
  if (auto why = figure_options(args.figures, result.scenario.duration, options)) {
    std::fprintf(stderr, "vigil: %s\n", why->c_str());
    return kBadInput;
  }
  fs::path dir = args.out.empty() ? fs::path(args.mission).parent_path() : fs::path(args.out);
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    std::fprintf(stderr, "vigil: --out: %s exists and is not a directory\n", dir.c_str());
    return kBadInput;
  }
  try {
    fs::create_directories(dir);
    if (::access(dir.c_str(), W_OK | X_OK) != 0)
      throw std::runtime_error(dir.string() + " is not writable");
    const auto files = plot::render_figures(result, *motion, options, dir);
    plot::release_caches();
    if (!args.quiet) {
      std::printf("vigil render: %s\n", args.mission.c_str());
      for (const auto& f : files) std::printf("  wrote %s\n", f.c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vigil: cannot write the figures: %s\n", e.what());
    return kBadInput;
  }
  return kOk;
}

}  // namespace vigil::cli
