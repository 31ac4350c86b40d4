// vigil campaign SCENARIO.yaml --seeds A:B [--jobs N] --out FILE.jsonl [--resume]
//
// One mission per seed (mission::run_campaign_mission), in parallel threads, one JSON line per
// mission appended to FILE in seed order with a single write(2) and fdatasync each, then a summary
// (stdout and FILE.summary.json). SIGINT: no new seeds, running missions abandoned, the finished
// lines flushed, the summary of what finished printed, exit 130. --resume continues FILE: a
// trailing partial line (an interrupted write) is cut off, finished seeds are not run again.
#include "vigil/mission/campaign.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "vigil/io/io.hpp"

namespace vigil::cli {

namespace {

namespace fs = std::filesystem;
using mission::CampaignRecord;

volatile sig_atomic_t g_interrupted = 0;

extern "C" void on_sigint(int) {
  g_interrupted = 1;
  // A second SIGINT ends the process at once (the default action).
  ::signal(SIGINT, SIG_DFL);
}

/// Parses "A:B" (inclusive, 0 <= A <= B < 2^64).
bool parse_seeds(const std::string& text, std::uint64_t& a, std::uint64_t& b) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) return false;
  const auto one = [](std::string_view s, std::uint64_t& v) {
    if (s.empty() || s[0] == '+' || s[0] == '-') return false;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    return r.ec == std::errc() && r.ptr == s.data() + s.size();
  };
  const std::string_view all(text);
  return one(all.substr(0, colon), a) && one(all.substr(colon + 1), b) && a <= b;
}

std::string duration_text(double s) {
  char buf[32];
  if (!std::isfinite(s) || s < 0) return "?";
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%.0fs", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  else
    std::snprintf(buf, sizeof buf, "%dh%02dm", static_cast<int>(s) / 3600,
                  (static_cast<int>(s) / 60) % 60);
  return buf;
}

/// Appends whole lines to the campaign file: each with one write(2), then fdatasync, so that an
/// interrupt leaves at most a partial last line (which --resume cuts off).
class LineFile {
 public:
  explicit LineFile(const fs::path& path) : path_(path) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0666);
    if (fd_ < 0) throw std::runtime_error(path.string() + ": cannot open: " + std::strerror(errno));
  }
  ~LineFile() {
    if (fd_ >= 0) ::close(fd_);
  }
  LineFile(const LineFile&) = delete;
  LineFile& operator=(const LineFile&) = delete;
  void append(const std::string& line) {
    const char* data = line.data();
    std::size_t left = line.size();
    while (left > 0) {
      const ssize_t n = ::write(fd_, data, left);
      if (n < 0) {
        if (errno == EINTR) continue;
        throw std::runtime_error(path_.string() + ": cannot write: " + std::strerror(errno));
      }
      data += n;
      left -= static_cast<std::size_t>(n);
    }
    ::fdatasync(fd_);
  }

 private:
  fs::path path_;
  int fd_ = -1;
};

/// The finished records of FILE (resume), after cutting a trailing partial line off.
std::map<std::uint64_t, CampaignRecord> read_finished(const fs::path& path,
                                                      std::uint64_t fingerprint, bool& cut) {
  std::map<std::uint64_t, CampaignRecord> done;
  std::string text = io::read_file(path);
  cut = false;
  const auto last = text.rfind('\n');
  const std::size_t keep = last == std::string::npos ? 0 : last + 1;
  if (keep != text.size()) {
    cut = true;
    if (::truncate(path.c_str(), static_cast<off_t>(keep)) != 0)
      throw io::InputError(path.string() +
                           ": cannot cut off its partial last line: " + std::strerror(errno));
    text.resize(keep);
  }
  std::size_t line_no = 0, at = 0;
  while (at < text.size()) {
    const std::size_t end = text.find('\n', at);
    const std::string line = text.substr(at, end - at);
    at = end + 1;
    ++line_no;
    if (line.empty()) continue;
    const std::string origin = path.string() + ":" + std::to_string(line_no);
    std::uint64_t fp = 0;
    CampaignRecord r = io::parse_campaign_line(line, origin, &fp);
    if (fp != fingerprint)
      throw io::InputError(origin +
                           ": written for another scenario (fingerprint differs); "
                           "resume with the scenario file it was run with");
    done.emplace(r.seed, std::move(r));  // a duplicate seed keeps its first line
  }
  return done;
}

void print_summary(const mission::CampaignSummary& s, const CampaignOptions& o) {
  std::printf(
      "vigil campaign: %s, seeds %s: %lld missions (%lld flown, %lld rejected, %lld "
      "failed)\n",
      o.scenario.c_str(), o.seeds.c_str(), s.missions, s.flown, s.rejected, s.failed);
  std::printf("  %-32s %lld of %lld flown\n", "coverage 1.0", s.full_coverage, s.flown);
  std::printf("  %-32s %lld (unexplained: %lld)\n", "coverage < 1, with reasons", s.with_gaps,
              s.unexplained);
  for (const auto& [cause, n] : s.gaps_by_cause)
    std::printf("    %-30s %lld windows\n", cause.c_str(), n);
  const auto& f = s.fallbacks;
  std::printf(
      "  %-32s flight: %d safe, %d no_safe_plan; monitoring: %d safe, %d no_safe_plan; "
      "previous kept: %d\n",
      "fallbacks flown", f.flight_safe, f.flight_no_safe_plan, f.monitoring_safe,
      f.monitoring_no_safe_plan, f.previous_kept);
  // By cause, most frequent first.
  std::vector<std::pair<std::string, int>> causes(f.by_cause.begin(), f.by_cause.end());
  std::stable_sort(causes.begin(), causes.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  for (const auto& [cause, n] : causes) std::printf("    %-62s %d\n", cause.c_str(), n);
  std::printf("  %-32s %lld samples, %lld violations, %lld uncertified pieces flown\n",
              "dense re-check (certified pieces)", s.dense_samples, s.dense_violations,
              s.uncertified_pieces);
  std::printf(
      "  worst certified margins (value, seed; missions whose flown pieces all certified):\n");
  for (const auto& w : s.worst) {
    std::printf("    %-30s", w.what.c_str());
    for (const auto& [v, seed] : w.cases)
      std::printf(" %.4g (%llu)", v, static_cast<unsigned long long>(seed));
    std::printf("\n");
  }
  for (const auto& [seed, msg] : s.rejections)
    std::printf("  rejected seed %llu: %s\n", static_cast<unsigned long long>(seed), msg.c_str());
  for (const auto& [seed, msg] : s.failures)
    std::printf("  FAILED seed %llu: %s\n", static_cast<unsigned long long>(seed), msg.c_str());
  if (!s.worst.empty() && !s.worst.back().cases.empty())
    std::printf("  rerun one: vigil run %s --seed %llu --out DIR\n", o.scenario.c_str(),
                static_cast<unsigned long long>(s.worst.back().cases.front().second));
}

}  // namespace

void install_interrupt_handler() {
  struct sigaction sa {};
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &sa, nullptr);
}

bool interrupted() {
  return g_interrupted != 0;
}

CLI::App* add_campaign_command(CLI::App& app, CampaignOptions& o) {
  CLI::App* c = app.add_subcommand(
      "campaign",
      "Run one mission per seed (the scenario's variations drawn from each seed) in parallel; "
      "one JSON line per mission, then a summary with the worst cases and their seeds");
  c->add_option("scenario", o.scenario, "Scenario file (YAML, docs/scenario.md: variations)")
      ->required()
      ->type_name("SCENARIO.yaml");
  c->add_option("--seeds", o.seeds, "Seeds A, A+1, ..., B (inclusive), 0 <= A <= B < 2^64")
      ->required()
      ->type_name("A:B");
  c->add_option("--jobs,-j", o.jobs, "Worker threads, 1 to 256 (default: hardware threads)")
      ->type_name("N");
  c->add_option("--out,-o", o.out,
                "JSON-lines file, one line per mission (docs/campaign.md); the summary goes "
                "to FILE.summary.json")
      ->required()
      ->type_name("FILE.jsonl");
  c->add_flag("--resume", o.resume,
              "Continue FILE: keep its finished seeds, cut off a partial last line, run the rest");
  c->add_flag("--reproducible", o.reproducible,
              "Write wall-clock fields as 0, so that the lines do not depend on timing");
  c->add_flag("--quiet,-q", o.quiet, "No progress and no summary on the terminal");
  c->add_option("--dense-step", o.dense_step,
                "Step of the dense re-check of every flown piece, s (default 0.001)")
      ->type_name("S");
  c->add_option("--worst", o.worst, "Worst cases listed per margin (default 5)")->type_name("K");
  c->footer(
      "Exit codes: 0 every mission ran with every flown piece certified and no dense-check\n"
      "violation (rejected variations are reported, not errors); 1 otherwise; 2 bad input;\n"
      "130 interrupted (SIGINT): FILE holds the finished missions, --resume continues.");
  return c;
}

int campaign(const CampaignOptions& o) {
  std::uint64_t first = 0, last = 0;
  if (!parse_seeds(o.seeds, first, last)) {
    std::fprintf(stderr,
                 "vigil: --seeds: '%s' is not A:B with integers 0 <= A <= B <= "
                 "18446744073709551615\n",
                 o.seeds.c_str());
    return kBadInput;
  }
  if (last - first >= 100000000ull) {
    std::fprintf(stderr, "vigil: --seeds: '%s' is %llu seeds; at most 100000000 per campaign\n",
                 o.seeds.c_str(), static_cast<unsigned long long>(last - first) + 1ull);
    return kBadInput;
  }
  const int jobs =
      o.jobs.value_or(static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  if (jobs < 1 || jobs > 256) {
    std::fprintf(stderr, "vigil: --jobs: %d is not in [1, 256]\n", jobs);
    return kBadInput;
  }
  if (!(o.dense_step > 0.0 && o.dense_step <= 1.0)) {
    std::fprintf(stderr, "vigil: --dense-step: %g s is not in (0, 1]\n", o.dense_step);
    return kBadInput;
  }
  if (o.worst < 0 || o.worst > 1000) {
    std::fprintf(stderr, "vigil: --worst: %d is not in [0, 1000]\n", o.worst);
    return kBadInput;
  }
  mission::Scenario base;
  try {
    base = io::load_scenario(o.scenario);
  } catch (const io::InputError& e) {
    std::fprintf(stderr, "vigil: %s\n", e.what());
    return kBadInput;
  }
  const fs::path out(o.out);
  std::error_code ec;
  if (fs::is_directory(out, ec)) {
    std::fprintf(stderr, "vigil: --out: %s is a directory\n", o.out.c_str());
    return kBadInput;
  }
  const bool exists = fs::exists(out, ec);
  if (exists && !o.resume) {
    std::fprintf(stderr,
                 "vigil: --out: %s exists; pass --resume to continue that campaign, or remove "
                 "it\n",
                 o.out.c_str());
    return kBadInput;
  }
  const std::uint64_t fingerprint = io::scenario_fingerprint(base);
  std::map<std::uint64_t, CampaignRecord> done;
  if (exists) {
    try {
      bool cut = false;
      done = read_finished(out, fingerprint, cut);
      if (cut && !o.quiet)
        std::fprintf(stderr, "vigil: %s: cut off a partial last line (an interrupted write)\n",
                     o.out.c_str());
    } catch (const io::InputError& e) {
      std::fprintf(stderr, "vigil: --resume: %s\n", e.what());
      return kBadInput;
    }
  }
  std::vector<std::uint64_t> todo;
  for (std::uint64_t s = first;; ++s) {
    if (!done.count(s)) todo.push_back(s);
    if (s == last) break;
  }
  std::unique_ptr<LineFile> file;
  try {
    file = std::make_unique<LineFile>(out);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vigil: --out: %s\n", e.what());
    return kBadInput;
  }
  if (!o.quiet && !done.empty())
    std::fprintf(stderr, "vigil: resuming %s: %zu of %llu seeds already done\n", o.out.c_str(),
                 static_cast<size_t>(std::count_if(
                     done.begin(), done.end(),
                     [&](const auto& d) { return d.first >= first && d.first <= last; })),
                 static_cast<unsigned long long>(last - first) + 1ull);

  install_interrupt_handler();
  // Workers take seeds in order from `next`; finished records wait in `ready` until every earlier
  // seed of `todo` is written, so that the file is in seed order whatever --jobs.
  std::atomic<size_t> next{0};
  std::mutex mutex;
  std::condition_variable changed;
  std::map<size_t, CampaignRecord> ready;
  size_t written = 0, finished = 0;
  int running = jobs;
  long long fallbacks = 0, gaps = 0, problems = 0;
  std::string write_error;
  const auto write_ready = [&](bool all) {  // under `mutex`
    while (!ready.empty() && (all || ready.begin()->first == written)) {
      auto node = ready.extract(ready.begin());
      CampaignRecord& r = node.mapped();
      if (o.reproducible) r.metrics.wall_time = 0.0;
      try {
        file->append(io::campaign_line(r, fingerprint) + "\n");
      } catch (const std::exception& e) {
        if (write_error.empty()) write_error = e.what();
        g_interrupted = 1;  // stop taking seeds
      }
      done.emplace(r.seed, std::move(r));
      written = node.key() + 1;
    }
  };
  const auto cancel = [] { return interrupted(); };
  {
    std::vector<std::jthread> workers;
    for (int w = 0; w < jobs; ++w)
      workers.emplace_back([&] {
        for (;;) {
          if (interrupted()) break;
          const size_t k = next.fetch_add(1);
          if (k >= todo.size()) break;
          std::optional<CampaignRecord> r;
          try {
            r = mission::run_campaign_mission(base, todo[k], o.dense_step, cancel);
          } catch (const std::exception& e) {  // not expected: run_campaign_mission records them
            r = CampaignRecord{};
            r->seed = todo[k];
            r->outcome = "failed";
            r->message = e.what();
          }
          if (!r) break;  // abandoned on SIGINT
          const std::lock_guard lock(mutex);
          ++finished;
          fallbacks += r->fallbacks.total();
          gaps += static_cast<long long>(r->gaps.size());
          problems += r->outcome != "flown" || r->dense.violations > 0 || r->dense.uncertified > 0;
          ready.emplace(k, std::move(*r));
          write_ready(false);
          changed.notify_all();
        }
        const std::lock_guard lock(mutex);
        --running;
        changed.notify_all();
      });

    // Progress on stderr: a bar with rate and ETA on a terminal, a line per 10 % otherwise.
    const bool terminal = ::isatty(::fileno(stderr)) != 0;
    const auto start = std::chrono::steady_clock::now();
    size_t next_line = std::max<size_t>(1, todo.size() / 10);
    std::unique_lock lock(mutex);
    for (;;) {
      changed.wait_for(lock, std::chrono::milliseconds(200));
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double rate = wall > 0 ? finished / wall : 0.0;
      const double eta = rate > 0 ? (todo.size() - finished) / rate : NAN;
      if (!o.quiet && terminal) {
        constexpr int kWidth = 30;
        const double f = todo.empty() ? 1.0 : static_cast<double>(finished) / todo.size();
        const int filled = static_cast<int>(std::lround(f * kWidth));
        std::fprintf(stderr,
                     "\r[%s%s] %zu/%zu missions  %.1f/s  ETA %s  fallbacks %lld  gaps %lld  "
                     "problems %lld\x1b[K",
                     std::string(filled, '#').c_str(), std::string(kWidth - filled, '.').c_str(),
                     finished, todo.size(), rate, duration_text(eta).c_str(), fallbacks, gaps,
                     problems);
        std::fflush(stderr);
      } else if (!o.quiet && finished >= next_line && finished < todo.size()) {
        std::fprintf(stderr, "vigil: %zu/%zu missions, %.1f/s, ETA %s\n", finished, todo.size(),
                     rate, duration_text(eta).c_str());
        next_line += std::max<size_t>(1, todo.size() / 10);
      }
      if (running == 0) break;
    }
    if (!o.quiet && terminal) std::fputc('\n', stderr);
    write_ready(true);  // after an interrupt: the finished ones, out of order
  }

  std::vector<CampaignRecord> records;
  for (const auto& [seed, r] : done)
    if (seed >= first && seed <= last) records.push_back(r);
  const mission::CampaignSummary summary = mission::summarize(records, o.worst);
  if (!o.quiet) print_summary(summary, o);
  try {
    io::write_atomically(fs::path(o.out + ".summary.json"), io::campaign_summary_json(summary));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vigil: cannot write the summary: %s\n", e.what());
    return kBadInput;
  }
  if (!write_error.empty()) {
    std::fprintf(stderr, "vigil: %s\n", write_error.c_str());
    return kBadInput;
  }
  if (interrupted()) {
    std::fprintf(stderr,
                 "vigil: interrupted: %zu of %zu missions finished and written to %s; "
                 "--resume continues\n",
                 finished, todo.size(), o.out.c_str());
    return kInterrupted;
  }
  const bool clean = summary.failed == 0 && summary.dense_violations == 0 &&
                     summary.uncertified_pieces == 0 && summary.unexplained == 0;
  return clean ? kOk : kNotCertified;
}

}  // namespace vigil::cli
