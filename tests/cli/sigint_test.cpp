// SIGINT during `vigil run` and `vigil campaign` (ctest: tests/CMakeLists.txt): runs the built
// vigil in a child process, interrupts it after a delay and checks what it left.
//   vigil run: exit 130 and no output directory, or (if the mission had finished) exit 0 and
//   both files complete; never a temporary file left behind.
//   vigil campaign: exit 130, every line of the file a complete campaign line, the summary
//   written; then --resume finishes the campaign without running a finished seed again.
// Usage: vigil_sigint_test VIGIL SCENARIO_RUN SCENARIO_CAMPAIGN WORK_DIR
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "vigil/io/io.hpp"

namespace fs = std::filesystem;

namespace {

int failures = 0;

void check(bool ok, const std::string& what) {
  std::printf("%s: %s\n", ok ? "ok" : "FAIL", what.c_str());
  if (!ok) ++failures;
}

/// Runs `args` in `dir`; sends SIGINT after `delay`, or once `wait_for` (if given) has a
/// complete line and `delay` has passed (at most 300 s); `interrupt` false: lets it finish.
/// Returns the exit code.
int run_and_interrupt(const std::vector<std::string>& args, const fs::path& dir,
                      std::chrono::milliseconds delay, const fs::path& wait_for = {},
                      bool interrupt = true) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (::chdir(dir.c_str()) != 0) ::_exit(127);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  if (interrupt) {
    std::this_thread::sleep_for(delay);
    for (int k = 0; !wait_for.empty() && k < 3000; ++k) {
      std::ifstream in(wait_for);
      std::string line;
      if (std::getline(in, line) && !in.eof()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ::kill(pid, SIGINT);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + WTERMSIG(status);
}

std::vector<std::string> lines_of(const fs::path& p, bool& ends_with_newline) {
  std::ifstream in(p, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ends_with_newline = text.empty() || text.back() == '\n';
  std::vector<std::string> lines;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t end = text.find('\n', at);
    lines.push_back(text.substr(at, end == std::string::npos ? std::string::npos : end - at));
    if (end == std::string::npos) break;
    at = end + 1;
  }
  return lines;
}

bool no_temporaries(const fs::path& dir) {
  if (!fs::exists(dir)) return true;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) return false;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s VIGIL SCENARIO_RUN SCENARIO_CAMPAIGN WORK_DIR\n", argv[0]);
    return 2;
  }
  const std::string vigil = argv[1], run_scenario = argv[2], campaign_scenario = argv[3];
  const fs::path work = argv[4];
  fs::remove_all(work);
  fs::create_directories(work);

  // vigil run, interrupted early (the mission takes ~0.5 s) and late.
  for (const int ms : {150, 300}) {
    const fs::path out = work / ("run" + std::to_string(ms));
    const int rc = run_and_interrupt({vigil, "run", run_scenario, "--out", out.string(), "-q"},
                                     work, std::chrono::milliseconds(ms));
    const bool complete = fs::exists(out / "mission.json") && fs::exists(out / "samples.csv");
    check(rc == 130 || rc == 0, "vigil run interrupted after " + std::to_string(ms) +
                                    " ms exits 130 (or 0 if done): " + std::to_string(rc));
    if (rc == 130 && !complete)
      check(!fs::exists(out), "interrupted vigil run wrote nothing");
    else
      check(complete, "vigil run left complete files");
    check(no_temporaries(out), "no temporary file left in " + out.string());
  }

  // vigil campaign, interrupted mid-way.
  const fs::path file = work / "c.jsonl";
  const std::vector<std::string> args = {
      vigil, "campaign", campaign_scenario, "--seeds", "1:400",         "--jobs",
      "2",   "--out",    file.string(),     "-q",      "--reproducible"};
  const int rc = run_and_interrupt(args, work, std::chrono::milliseconds(1500), file);
  check(rc == 130, "vigil campaign interrupted exits 130: " + std::to_string(rc));
  bool newline = false;
  const auto lines = lines_of(file, newline);
  check(newline, "the campaign file ends with a complete line");
  check(!lines.empty() && lines.size() < 400,
        "some but not all missions finished: " + std::to_string(lines.size()));
  std::set<std::uint64_t> seeds;
  bool parsed = true;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    try {
      seeds.insert(
          vigil::io::parse_campaign_line(lines[k], "c.jsonl:" + std::to_string(k + 1)).seed);
    } catch (const std::exception& e) {
      parsed = false;
      std::printf("  %s\n", e.what());
    }
  }
  check(parsed, "every line is a complete campaign line");
  check(seeds.size() == lines.size(), "no seed twice");
  check(fs::exists(work / "c.jsonl.summary.json"), "the summary of what finished is written");
  check(no_temporaries(work), "no temporary file left in " + work.string());

  // Resume a few more seeds: the finished lines stay, the new ones are appended once.
  const std::uint64_t upto = *seeds.rbegin() + 3;
  const std::string range = "1:" + std::to_string(upto);
  const int rc2 =
      run_and_interrupt({vigil, "campaign", campaign_scenario, "--seeds", range, "--jobs", "2",
                         "--out", file.string(), "-q", "--resume", "--reproducible"},
                        work, std::chrono::milliseconds(0), {}, false);
  check(rc2 == 0, "--resume " + range + " exits 0: " + std::to_string(rc2));
  const auto after = lines_of(file, newline);
  bool same = after.size() >= lines.size();
  for (std::size_t k = 0; same && k < lines.size(); ++k) same = after[k] == lines[k];
  check(same, "the finished lines are unchanged");
  std::set<std::uint64_t> all;
  for (std::size_t k = 0; k < after.size(); ++k)
    all.insert(vigil::io::parse_campaign_line(after[k], "c.jsonl").seed);
  check(all.size() == after.size() && all.size() == upto,
        "each of seeds " + range + " once: " + std::to_string(after.size()) + " lines");

  return failures == 0 ? 0 : 1;
}
