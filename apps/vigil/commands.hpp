#pragma once
// Subcommands of the vigil tool that live in their own files, and the SIGINT handling they share
// with `vigil run`.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>

namespace vigil::cli {

constexpr int kOk = 0, kNotCertified = 1, kBadInput = 2, kInterrupted = 130;

/// Installs a SIGINT handler that only records the interrupt (a second SIGINT kills at once).
void install_interrupt_handler();
/// Whether SIGINT has arrived since install_interrupt_handler().
bool interrupted();

struct CampaignOptions {
  std::string scenario;
  std::string seeds;        ///< "A:B", parsed by campaign()
  std::optional<int> jobs;  ///< nullopt: the number of hardware threads
  std::string out;
  bool resume = false;
  bool reproducible = false;
  bool quiet = false;
  double dense_step = 1e-3;
  int worst = 5;
};

/// Adds `vigil campaign` to `app`, filling `o`.
CLI::App* add_campaign_command(CLI::App& app, CampaignOptions& o);
/// Runs it; returns the exit code (docs: README, `vigil campaign --help`).
int campaign(const CampaignOptions& o);

}  // namespace vigil::cli
