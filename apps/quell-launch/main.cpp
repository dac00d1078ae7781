// quell-launch: runs a launch (docs/architecture.md "Contracts"). deploy/launch builds
// it and calls it. Exit codes: 0 success, 2 bad input (nothing started), 1 a failure during
// the run (the message names the process and the reason), 130 stopped by Ctrl-C / SIGTERM.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>

#include "direct.hpp"
#include "processes.hpp"
#include "quell/accel/config.hpp"
#include "quell/app/folder_lock.hpp"
#include "quell/app/launch_config.hpp"
#include "quell/app/launch_run.hpp"
#include "quell/app/resources.hpp"
#include "quell/app/trial_topic.hpp"
#include "quell/config.hpp"
#include "quell/dds/error.hpp"
#include "quell/dds/waitset.hpp"
#include "quell/node.hpp"
#include "report.hpp"

namespace {

// The launch itself: its exit code.
int run(const quell::app::LaunchConfig& config) {
  try {
    if (config.campaign.deployment != "single") return quell::launcher::run_processes(config);
    // SIGINT and SIGTERM stop the launch between two batches of ticks, as the five processes
    // stop: the trial under way is dropped, completed runs and learning.db are kept.
    quell::dds::ShutdownGuard::install();
    const auto stop = [] {
      if (const int signal_number = quell::dds::ShutdownGuard::requested(); signal_number != 0)
        throw quell::dds::ShutdownRequested(signal_number);
    };
    const auto chain = quell::launcher::load_chain(config.plant_config, config.campaign.servo, config.accel_config);
    quell::campaign::Campaign campaign(config.campaign);
    quell::app::run_launch(config, campaign, [&](const quell::campaign::Trial& trial) {
      return quell::launcher::run_direct(quell::app::to_topic(trial), chain, nullptr, stop);
    });
    return quell::kExitOk;
  } catch (const quell::dds::ShutdownRequested& e) {
    std::cerr << quell::launcher::stopped_text(e.signal_number(), config.out_dir) << "\n";
    return quell::kExitStopped;
  } catch (const quell::ConfigError& e) {
    std::cerr << "quell-launch: " << e.what() << "\n";
    return quell::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "quell-launch: the run failed: " << e.what() << "\n";
    return quell::kExitFailure;
  }
}

// The launch's line: what it runs, where its outputs go.
void print_banner(const quell::app::LaunchConfig& config) {
  std::printf("quell: trajectory %s, %.0f kg, seed %llu, deployment %s, modes none",
              config.campaign.trajectory_label.c_str(), config.campaign.payload_kg,
              static_cast<unsigned long long>(config.campaign.seed), config.campaign.deployment.c_str());
  for (const auto& m : config.campaign.modes) std::printf(",%s", m.c_str());
  std::printf(" -> %s\n", config.out_dir.c_str());
  std::fflush(stdout);
}

// After every run: the report drawn (report.plots), or why it was not. A signal after the last
// run (before the report, or during it) still ends the launch with 130, every result written.
int draw_report_after(const quell::app::LaunchConfig& config) {
  // The report's command as this install names it (deploy/report, quell-report).
  std::string report = "deploy/report";
  try {
    report = quell::launcher::report_script();
  } catch (const std::exception&) {  // draw_report names what is missing
  }
  const auto stopped = [&](const std::string& what) {
    std::cerr << "quell-launch: " << strsignal(quell::dds::ShutdownGuard::requested()) << ": every run is complete in "
              << config.out_dir << what << "\n";
    return quell::kExitStopped;
  };
  const std::string redraw = " (" + report + " " + config.out_dir + " draws it)";
  if (quell::dds::ShutdownGuard::requested() != 0)
    return stopped(config.plots ? "; the report was not drawn" + redraw : std::string());
  if (!config.plots) return quell::kExitOk;
  // The results are complete before the report is drawn: a report that fails loses none of them.
  const int drawn = quell::launcher::draw_report(config.out_dir);
  if (quell::dds::ShutdownGuard::requested() != 0) {
    if (drawn == 0) return stopped(", and its report drawn");
    return stopped(
        (drawn == quell::launcher::kReportStopped ? "; the report was stopped" : "; the report was not drawn") +
        redraw);
  }
  if (drawn != 0) {
    std::cerr << "quell-launch: the report could not be drawn (" << report << " exit " << drawn << "); the results in "
              << config.out_dir << " are complete: redraw with " << report << " " << config.out_dir << "\n";
    return quell::kExitFailure;
  }
  return quell::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"quell-launch: the baseline, fixed shapers, IST, TVIST, LIST and MLIST on the simulated robot"};
  quell::app::LaunchFlags flags;
  quell::app::add_launch_flags(app, flags);
  if (const auto code = quell::parse_command_line("quell-launch", app, argc, argv)) return *code;
  std::string default_config;
  try {
    default_config = quell::app::deploy_file("default.toml");
  } catch (const std::exception& e) {
    std::cerr << "quell-launch: " << e.what() << "\n";
    return quell::kExitFailure;
  }
  quell::app::LaunchConfig config;
  std::optional<quell::app::FolderLock> folder_lock;
  try {
    if (flags.print_config) {  // resolved and printed; no folder made, locked or touched
      std::fputs(quell::app::config_text(quell::app::resolve_launch(flags, default_config)).c_str(), stdout);
      return quell::kExitOk;
    }
    // Before anything in the folder is read or removed: --resume names it, else the
    // configuration does.
    if (!flags.resume.empty() && std::filesystem::is_directory(flags.resume))
      folder_lock.emplace(flags.resume, "--resume", "quell-launch");
    config = quell::app::resolve_launch(flags, default_config);
    if (!folder_lock) folder_lock.emplace(config.out_dir, "--out", "quell-launch");
    quell::app::check_output_folder(config, flags.overwrite);
  } catch (const std::invalid_argument& e) {  // ConfigError and the libraries' own checks
    std::cerr << "quell-launch: " << e.what() << "\n";
    return quell::kExitBadInput;
  }

  print_banner(config);
  const int code = run(config);
  if (code != quell::kExitOk) return code;
  return draw_report_after(config);
}
