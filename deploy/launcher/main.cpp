// quell-launch: runs a launch (ARCHITECTURE.md's command-line contract). deploy/launch builds
// it and calls it. Exit codes: 0 success, 2 bad input (nothing started), 1 a failure during
// the run (the message names the process and the reason).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "direct.hpp"
#include "processes.hpp"
#include "quell/config.hpp"
#include "quell/learner/launch_config.hpp"
#include "quell/learner/output.hpp"
#include "quell/node.hpp"

namespace {

using quell::learner::RunRecord;

void print_run(const RunRecord& r) {
  std::printf("run %3u %-9s M %.4f m/s   M_axis [%.4f %.4f %.4f]   %s\n", r.index, r.mode.c_str(), r.M, r.M_axis[0],
              r.M_axis[1], r.M_axis[2], r.accel_sha256.substr(0, 16).c_str());
  std::fflush(stdout);
}

void print_table(const std::vector<RunRecord>& runs, const quell::learner::Campaign& campaign) {
  std::printf("\nidentified from the baseline:");
  const char* axes[3] = {"theta1", "theta2", "theta3"};
  for (int i = 0; i < 3; ++i) {
    const auto& m = campaign.identified()[i];
    if (m) std::printf("  %s %.3f Hz, zeta %.3f", axes[i], m->natural_hz, m->damping_ratio);
  }
  std::printf("\n\n%-10s %10s %10s\n", "mode", "M [m/s]", "M / M_none");
  for (const auto& r : runs) std::printf("%-10s %10.4f %10.3f\n", r.mode.c_str(), r.M, r.M / runs.front().M);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"quell-launch: baseline, IST, TVIST (and LIST) on the simulated robot"};
  std::string config_file;
  std::string out, mode, trajectory, deployment;
  double payload = -1;
  int64_t seed = -1, trials = -1;
  bool secure = false;
  app.add_option("--config", config_file, "launch configuration (TOML); default deploy/default.toml");
  app.add_option("--out", out, "output folder (summary.json, runs/, ...)");
  app.add_option("--mode", mode, "all, or a comma list of none, ist, tvist, list, zv, zvd, mzv, ei, 2hump_ei, 3hump_ei");
  app.add_option("--trajectory", trajectory, "1, 2 or a trajectory file");
  app.add_option("--payload", payload, "payload [kg], 0-200");
  app.add_option("--trials", trials, "LIST trial budget");
  app.add_option("--seed", seed, "seed of every random source");
  app.add_option("--deployment", deployment, "processes, single or netns");
  app.add_flag("--secure", secure, "DDS Security (issue #7)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "quell-launch: " << e.what() << "\n";
    return quell::kExitBadInput;
  }
  quell::learner::LaunchConfig config;
  try {
    if (config_file.empty()) config_file = QUELL_DEFAULT_CONFIG;
    config = quell::learner::load_launch_config(config_file);
    if (!out.empty()) config.out_dir = out;
    if (!mode.empty()) config.mode = mode;
    if (!trajectory.empty()) config.campaign.trajectory_label = trajectory;
    if (!deployment.empty()) config.campaign.deployment = deployment;
    if (payload != -1) {
      if (!(payload >= 0 && payload <= 200)) throw quell::ConfigError("--payload must be in [0, 200] kg, got " + std::to_string(payload));
      config.campaign.payload_kg = payload;
    }
    if (seed != -1) {
      if (seed < 0) throw quell::ConfigError("--seed must be >= 0");
      config.campaign.seed = static_cast<uint64_t>(seed);
    }
    if (trials != -1) {
      if (trials < 1 || trials > 1000) throw quell::ConfigError("--trials must be in [1, 1000], got " + std::to_string(trials));
      config.list_trials = trials;
    }
    if (secure) throw quell::ConfigError("--secure: DDS Security arrives with issue #7");
    quell::learner::finalise(config);
    if (config.campaign.deployment == "netns") throw quell::ConfigError("--deployment netns arrives with issue #6");
  } catch (const std::invalid_argument& e) {  // ConfigError and the libraries' own checks
    std::cerr << "quell-launch: " << e.what() << "\n";
    return quell::kExitBadInput;
  }

  std::printf("quell: trajectory %s, %.0f kg, seed %llu, deployment %s, modes none", config.campaign.trajectory_label.c_str(),
              config.campaign.payload_kg, static_cast<unsigned long long>(config.campaign.seed),
              config.campaign.deployment.c_str());
  for (const auto& m : config.campaign.modes) std::printf(",%s", m.c_str());
  std::printf(" -> %s\n", config.out_dir.c_str());
  try {
    if (config.campaign.deployment == "processes") return quell::launch::run_processes(config, argv[0]);
    quell::launch::ChainConfig chain;
    if (!config.plant_config.empty()) chain.plant = quell::plant::load_plant_config(config.plant_config);
    quell::learner::Campaign campaign(config.campaign);
    const auto runs = campaign.run([&](const quell_Trial& trial) { return quell::launch::run_direct(trial, chain); },
                                   [&](const RunRecord& r) {
                                     quell::learner::write_run_csv(config.out_dir, r, config.campaign.dt_s);
                                     print_run(r);
                                   });
    quell::learner::write_summary(config.out_dir, config.campaign, campaign, runs);
    print_table(runs, campaign);
    return quell::kExitOk;
  } catch (const quell::ConfigError& e) {
    std::cerr << "quell-launch: " << e.what() << "\n";
    return quell::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "quell-launch: the run failed: " << e.what() << "\n";
    return quell::kExitFailure;
  }
}
