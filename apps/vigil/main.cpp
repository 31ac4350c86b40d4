// vigil — the command-line tool: run a scenario file, check a mission.json.
//
//   vigil run SCENARIO.yaml --out DIR [--seed S] [--quiet] [--reproducible] [--at T]...
//             [--format F] [--no-figures] [--no-replay]
//   vigil campaign SCENARIO.yaml --seeds A:B [--jobs N] --out FILE.jsonl [--resume]  (campaign.cpp)
//   vigil check DIR/mission.json
//   vigil render DIR/mission.json [--out DIR2] [--at T]... [--format png,svg,pdf]
//
// Exit codes: 0 success (every flown piece certified / the audit holds), 1 the mission ran (or the
// file was read) but something did not certify, 2 bad input (scenario, mission file, options) or
// an output that cannot be written; 130 interrupted (SIGINT).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>

#include "commands.hpp"
#include "figures_cli.hpp"
#include "vigil/io/io.hpp"
#include "vigil/mission/campaign.hpp"
#include "vigil/mission/mission.hpp"
#include "vigil/replay/replay.hpp"

namespace {

namespace fs = std::filesystem;
using vigil::mission::MissionResult;

constexpr const char* kVersion = "vigil 0.1.0";
constexpr int kOk = 0, kNotCertified = 1, kBadInput = 2;

double degrees(double rad) {
  return rad * 180.0 / std::numbers::pi;
}

// ---- run ---------------------------------------------------------------------------------------

struct RunOptions {
  std::string scenario;
  std::string out;
  bool quiet = false;
  bool reproducible = false;
  bool no_replay = false;             ///< do not write DIR/replay.html
  vigil::cli::FigureArgs figures;     // --at, --format, --no-figures
  std::optional<std::uint64_t> seed;  ///< --seed: the campaign mission of this seed
};

/// Thrown from the progress callback when SIGINT arrives: the mission is abandoned.
struct Interrupted {};

/// Why `dir` cannot become the output directory, or empty. Checked before the mission runs, so a
/// bad --out costs nothing: DIR must be a directory if it exists, otherwise its nearest existing
/// ancestor must be a writable directory.
std::string output_problem(const fs::path& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) return dir.string() + " exists and is not a directory";
    if (::access(dir.c_str(), W_OK | X_OK) != 0) return dir.string() + " is not writable";
    return "";
  }
  fs::path parent = fs::absolute(dir, ec).parent_path();
  while (!parent.empty() && !fs::exists(parent, ec)) {
    if (parent == parent.parent_path()) break;
    parent = parent.parent_path();
  }
  if (!fs::is_directory(parent, ec))
    return "cannot create " + dir.string() + ": " + parent.string() + " is not a directory";
  if (::access(parent.c_str(), W_OK | X_OK) != 0)
    return "cannot create " + dir.string() + ": " + parent.string() + " is not writable";
  return "";
}

/// Progress on stderr: one updating bar on a terminal, a plain line every 10 simulated seconds
/// otherwise.
class ProgressReport {
 public:
  explicit ProgressReport(bool enabled)
      : enabled_(enabled),
        terminal_(::isatty(::fileno(stderr)) != 0),
        start_(std::chrono::steady_clock::now()) {}

  void operator()(const vigil::mission::Progress& p) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    const double wall = std::chrono::duration<double>(now - start_).count();
    const double rate = wall > 0.0 ? p.time / wall : 0.0;
    if (terminal_) {
      const bool last = p.time >= p.duration;
      if (!last && now - last_draw_ < std::chrono::milliseconds(100)) return;
      last_draw_ = now;
      constexpr int kWidth = 30;
      const double f = p.duration > 0.0 ? std::clamp(p.time / p.duration, 0.0, 1.0) : 1.0;
      const int filled = static_cast<int>(std::lround(f * kWidth));
      std::fprintf(stderr, "\r[%s%s] t %6.1f / %.0f s  x%-6.1f plans %d  replans %d\x1b[K",
                   std::string(filled, '#').c_str(), std::string(kWidth - filled, '.').c_str(),
                   p.time, p.duration, rate, p.plans, p.replans);
      std::fflush(stderr);
      drawn_ = true;
    } else {
      while (p.time >= next_line_ - 1e-9) {
        std::fprintf(stderr,
                     "vigil: t = %.0f s of %.0f s (x%.1f real time), plans %d, replans %d\n",
                     next_line_, p.duration, rate, p.plans, p.replans);
        next_line_ += 10.0;
      }
    }
  }

  /// Ends the bar's line.
  void finish() {
    if (drawn_) std::fputc('\n', stderr);
    drawn_ = false;
  }

 private:
  bool enabled_, terminal_, drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_{};
  double next_line_ = 10.0;
};

void print_summary(const MissionResult& r) {
  const auto& m = r.metrics;
  const auto& s = r.scenario;
  std::printf("vigil run: %s (seed %llu), %zu UAVs, %g s\n", s.name.c_str(),
              static_cast<unsigned long long>(s.seed), s.uavs.size(), s.duration);
  const auto row = [](const char* name, const std::string& value) {
    std::printf("  %-30s %s\n", name, value.c_str());
  };
  char buf[160];
  const auto fmt = [&buf](const char* f, auto... args) {
    std::snprintf(buf, sizeof buf, f, args...);
    return std::string(buf);
  };
  row("coverage", fmt("%.1f %%", 100.0 * m.coverage));
  row("view fraction", fmt("%.1f %%", 100.0 * m.view_fraction));
  row("LOS error mean / p95 / max", fmt("%.2f / %.2f / %.2f deg", degrees(m.los_error_mean),
                                        degrees(m.los_error_p95), degrees(m.los_error_max)));
  row("certified speed min / max", fmt("%.3f / %.3f m/s", m.min_speed, m.max_speed));
  row("certified max |turn rate|", fmt("%.3f rad/s", m.max_turn_rate));
  row("certified min separation", fmt("%.2f m", m.min_separation));
  row("min distance to true target", fmt("%.2f m", m.min_target_distance));
  row("plans / replans / fallbacks", fmt("%d / %d / %d", m.plans, m.replans, m.fallbacks));
  if (!s.faults.empty())
    row("faults / conflicts (unresolved)",
        fmt("%zu injected / %d (%d)", s.faults.size(), m.conflicts, m.unresolved_conflicts));
  row("solves", fmt("%d", m.solves));
  row("solve time median / p90 / max", fmt("%.1f / %.1f / %.1f ms", 1e3 * m.solve_time.median,
                                           1e3 * m.solve_time.p90, 1e3 * m.solve_time.max));
  row("mission wall time", fmt("%.1f ms", 1e3 * m.wall_time));
  row("all flown pieces certified",
      m.all_certified ? std::string("yes") : fmt("NO (%d violations)", m.violations));
}

/// Zeroes every wall-clock field, so that the same scenario and seed give the same bytes.
void strip_wall_clock(MissionResult& r) {
  for (auto& s : r.solves) s.wall_time = 0.0;
  r.metrics.solve_time = {0.0, 0.0, 0.0, 0.0};
  r.metrics.planning_wall_time = 0.0;
  r.metrics.wall_time = 0.0;
  for (auto& pieces : r.uavs)
    for (auto& p : pieces) p.certificate.wall_time = 0.0;
}

int run(const RunOptions& o) {
  vigil::mission::Scenario scenario;
  try {
    scenario = vigil::io::load_scenario(o.scenario);
  } catch (const vigil::io::InputError& e) {
    std::fprintf(stderr, "vigil: %s\n", e.what());
    return kBadInput;
  }
  if (o.seed) {  // exactly the mission `vigil campaign` flies for this seed
    scenario = vigil::mission::vary(scenario, *o.seed);
    if (auto why = scenario.validate()) {
      std::fprintf(stderr, "vigil: %s with --seed %llu: rejected: %s\n", o.scenario.c_str(),
                   static_cast<unsigned long long>(*o.seed), why->c_str());
      return kBadInput;
    }
  }
  vigil::plot::FigureOptions figures;
  if (!o.figures.none) {
    if (auto why = vigil::cli::figure_options(o.figures, scenario.duration, figures)) {
      std::fprintf(stderr, "vigil: %s\n", why->c_str());
      return kBadInput;
    }
  }
  const fs::path dir(o.out);
  if (const std::string why = output_problem(dir); !why.empty()) {
    std::fprintf(stderr, "vigil: --out: %s\n", why.c_str());
    return kBadInput;
  }

  ProgressReport progress(!o.quiet);
  MissionResult result;
  vigil::cli::install_interrupt_handler();
  try {
    result = vigil::mission::run_mission(scenario, [&progress](const vigil::mission::Progress& p) {
      if (vigil::cli::interrupted()) throw Interrupted{};
      progress(p);
    });
  } catch (const Interrupted&) {
    progress.finish();
    std::fprintf(stderr, "vigil: interrupted; nothing written\n");
    return vigil::cli::kInterrupted;
  } catch (const std::invalid_argument& e) {
    progress.finish();
    std::fprintf(stderr, "vigil: %s: %s\n", o.scenario.c_str(), e.what());
    return kBadInput;
  } catch (const std::exception& e) {
    progress.finish();
    std::fprintf(stderr, "vigil: the mission failed: %s\n", e.what());
    return kNotCertified;
  }
  progress.finish();
  if (vigil::cli::interrupted()) {
    std::fprintf(stderr, "vigil: interrupted; nothing written\n");
    return vigil::cli::kInterrupted;
  }
  if (!o.quiet) print_summary(result);

  MissionResult written = result;
  if (o.reproducible) strip_wall_clock(written);
  // The truth, for the replay and the figures (the mission validated the scenario's target).
  const vigil::target::TargetMotion motion(scenario.target, scenario.duration, scenario.seed);
  try {
    const std::string json = vigil::io::mission_json(written);
    const std::string csv = vigil::io::samples_csv(written);
    std::string page;  // the replay (docs/replay.md); it embeds no wall-clock field
    if (!o.no_replay) page = vigil::replay::html(written, motion);
    fs::create_directories(dir);
    vigil::io::write_atomically(dir / "mission.json", json);
    vigil::io::write_atomically(dir / "samples.csv", csv);
    if (!o.no_replay) vigil::io::write_atomically(dir / "replay.html", page);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vigil: cannot write the results: %s\n", e.what());
    return kBadInput;
  }
  if (!o.quiet) {
    std::printf("wrote %s, %s", (dir / "mission.json").c_str(), (dir / "samples.csv").c_str());
    if (!o.no_replay) std::printf(", %s", (dir / "replay.html").c_str());
    std::printf("\n");
  }
  if (!o.figures.none) {
    try {
      const auto files = vigil::plot::render_figures(written, motion, figures, dir);
      vigil::plot::release_caches();
      if (!o.quiet) {
        std::printf("wrote figures:");
        for (const auto& f : files) std::printf(" %s", f.filename().c_str());
        std::printf("\n");
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "vigil: cannot write the figures: %s\n", e.what());
      return kBadInput;
    }
  }
  // SIGINT while writing: the files are complete (each was renamed into place whole).
  if (vigil::cli::interrupted()) return vigil::cli::kInterrupted;
  return result.metrics.all_certified ? kOk : kNotCertified;
}

// ---- check -------------------------------------------------------------------------------------

std::string one_line(const std::string& text) {
  std::string out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    if (!out.empty()) out += "; ";
    out += line;
  }
  return out;
}

int check(const std::string& file) {
  MissionResult result;
  std::optional<vigil::target::TargetMotion> motion;
  try {
    result = vigil::io::parse_mission(vigil::io::read_file(file), file);
    const auto& s = result.scenario;
    motion.emplace(s.target, s.duration, s.seed);
  } catch (const std::exception& e) {  // InputError, or a target the motion model rejects
    std::fprintf(stderr, "vigil: %s\n", e.what());
    return kBadInput;
  }
  vigil::mission::Audit a;
  try {
    a = vigil::mission::audit(result, *motion);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vigil: %s: cannot audit: %s\n", file.c_str(), e.what());
    return kBadInput;
  }

  int failing = 0;
  for (const auto& pa : a.pieces) {
    if (pa.certificate.holds) continue;
    ++failing;
    const auto& p = result.uavs.at(pa.uav).at(pa.index);
    std::printf("FAIL uav %d piece %d (%s, slot %d, flown %g..%g s): %s\n", pa.uav, pa.index,
                vigil::mission::to_string(p.kind), p.slot, p.flown_from, p.flown_to,
                one_line(pa.certificate.failures()).c_str());
  }
  if (!a.tiles) std::printf("FAIL the flown parts of each UAV do not tile [0, T] in order\n");
  if (!a.holds && failing == 0 && a.tiles && !a.failures.empty())
    std::printf("FAIL %s\n", one_line(a.failures).c_str());

  const auto& s = result.scenario;
  std::printf("vigil check: %s (%s, %zu UAVs, %g s)\n", file.c_str(), s.name.c_str(), s.uavs.size(),
              s.duration);
  std::printf("  %-30s %zu (%d failing)\n", "pieces checked", a.pieces.size(), failing);
  std::printf("  %-30s %s\n", "flown parts tile [0, T]", a.tiles ? "yes" : "no");
  std::printf("  %-30s %.3f / %.3f m/s\n", "certified speed min / max", a.min_speed, a.max_speed);
  std::printf("  %-30s %.3f rad/s\n", "certified max |turn rate|", a.max_turn_rate);
  std::printf("  %-30s %.2f m\n", "certified min separation", a.min_separation);
  std::printf("  %-30s %.2f m\n", "min distance to true target", a.min_target_distance);
  std::printf("  %-30s position %.3g m, velocity %.3g m/s, acceleration %.3g m/s^2\n",
              "continuity jumps (max)", a.max_position_jump, a.max_velocity_jump,
              a.max_acceleration_jump);
  std::printf("  %-30s %s\n", "audit", a.holds ? "holds" : "FAILS");
  return a.holds ? kOk : kNotCertified;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vigil — certified Bernstein-polynomial planning for persistent UAV monitoring",
               "vigil"};
  app.set_version_flag("--version", kVersion);
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 success; 1 the mission ran but a flown piece did not certify (run) or the\n"
      "audit fails (check); 2 bad input: scenario or mission file, options, unwritable --out.\n"
      "Scenario keys: docs/scenario.md. mission.json: docs/mission-schema.md.");

  RunOptions ro;
  CLI::App* run_cmd = app.add_subcommand(
      "run",
      "Plan and simulate the mission of a scenario file; write DIR/mission.json, "
      "DIR/samples.csv, the figures (docs/figures.md) and DIR/replay.html");
  run_cmd->add_option("scenario", ro.scenario, "Scenario file (YAML, docs/scenario.md)")
      ->required()
      ->type_name("SCENARIO.yaml");
  run_cmd
      ->add_option("--out,-o", ro.out,
                   "Output directory, created once the mission has run; mission.json, "
                   "samples.csv and replay.html in it are replaced atomically")
      ->required()
      ->type_name("DIR");
  run_cmd->add_flag("--quiet,-q", ro.quiet, "No progress and no summary (errors only)");
  run_cmd->add_flag("--reproducible", ro.reproducible,
                    "Write every wall-clock field (solve times, wall times) as 0, so that the "
                    "same scenario and seed give a byte-identical mission.json");
  run_cmd
      ->add_option("--seed", ro.seed,
                   "Fly the campaign mission of this seed: the scenario's seed replaced and its "
                   "variations drawn from it, exactly as `vigil campaign` does")
      ->type_name("S");
  vigil::cli::add_figure_options(run_cmd, ro.figures, true);
  run_cmd->add_flag("--no-replay", ro.no_replay,
                    "Do not write DIR/replay.html (the interactive replay, docs/replay.md)");
  run_cmd->footer(
      "Exit codes: 0 every flown piece certified; 1 something did not certify (or the\n"
      "simulation failed); 2 bad scenario or options, --out cannot be written (nothing is\n"
      "written then); 130 interrupted by SIGINT (nothing is written).");

  vigil::cli::CampaignOptions co;
  CLI::App* campaign_cmd = vigil::cli::add_campaign_command(app, co);

  std::string mission_file;
  CLI::App* check_cmd = app.add_subcommand(
      "check",
      "Re-certify every flown piece of a mission.json against its scenario and the true target");
  check_cmd->add_option("mission", mission_file, "A mission.json written by vigil run")
      ->required()
      ->type_name("DIR/mission.json");
  check_cmd->footer(
      "Exit codes: 0 the audit holds; 1 it fails (one line per failing piece); 2 the file\n"
      "cannot be read or is not a valid mission.json.");

  vigil::cli::RenderArgs render_args;
  CLI::App* render_cmd = vigil::cli::add_render_command(app, render_args);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kOk : kBadInput;
  }
  if (*run_cmd) return run(ro);
  if (*campaign_cmd) return vigil::cli::campaign(co);
  if (*check_cmd) return check(mission_file);
  if (*render_cmd) return vigil::cli::render(render_args);
  return kBadInput;
}
