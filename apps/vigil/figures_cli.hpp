// vigil's figure options (`vigil run … [--at T]… [--format F] [--no-figures]`) and the
// `vigil render DIR/mission.json` command (figures: include/vigil/plot/figures.hpp).
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "vigil/plot/figures.hpp"

namespace vigil::cli {

/// The figure options of the command line.
struct FigureArgs {
  std::vector<double> at;  ///< --at, s (repeatable; comma-separated lists too)
  std::string formats;     ///< --format, e.g. "png,svg" (empty: every format)
  bool none = false;       ///< --no-figures (vigil run only)
};

/// Adds --at and --format (and, with `with_disable`, --no-figures) to `cmd`.
void add_figure_options(CLI::App* cmd, FigureArgs& args, bool with_disable);

/// The plot::FigureOptions of `args` for a mission of `duration` s, or a message naming the
/// option, the value and what is allowed.
std::optional<std::string> figure_options(const FigureArgs& args, double duration,
                                          plot::FigureOptions& out);

struct RenderArgs {
  std::string mission;  ///< DIR/mission.json
  std::string out;      ///< --out (empty: the mission file's directory)
  bool quiet = false;
  FigureArgs figures;
};

/// Adds the `render` subcommand to `app`.
CLI::App* add_render_command(CLI::App& app, RenderArgs& args);

/// Runs `vigil render`: 0 written, 2 bad input (nothing written) or an output that cannot be
/// written.
int render(const RenderArgs& args);

}  // namespace vigil::cli
