// quell-learner: runs a launch's trials over DDS. Publishes each Trial, waits for every
// component's READY, starts it, collects Acceleration tick by tick, waits for every DONE, and
// measures; writes summary.json and runs/ as each run completes.
//
//   quell-learner [--domain D] [--robot R] [launch flags: --config --out --mode --trajectory ...]
#include <algorithm>
#include <cstdio>
#include <iostream>

#include "quell/config.hpp"
#include "quell/dds/error.hpp"
#include "quell/dds/qos.hpp"
#include "quell/launch/launch_config.hpp"
#include "quell/launch/launch_run.hpp"
#include "quell/launch/progress.hpp"
#include "quell/launch/resources.hpp"
#include "quell/learner/list.hpp"
#include "quell/lockstep/session.hpp"
#include "quell/lockstep/tick_io.hpp"
#include "quell/node.hpp"

namespace {

constexpr int32_t kResultHistory = 64;

using quell::learner::UpdateRule;
static_assert(static_cast<int>(UpdateRule::kBest) == quell_RULE_BEST &&
                  static_cast<int>(UpdateRule::kRetrySecant) == quell_RULE_RETRY_SECANT &&
                  static_cast<int>(UpdateRule::kRetryAverage) == quell_RULE_RETRY_AVERAGE,
              "UpdateRule follows idl/Common.idl's order");

// What external tools see of a run (idl/TrialResult.idl).
quell_TrialResult trial_result(uint32_t robot, const quell::launch::RunRecord& r) {
  quell_TrialResult out{};
  out.robot = robot;
  out.trial = r.trial;
  out.run_index = r.index;
  quell::lockstep::copy_text(out.mode, r.mode);
  out.M = r.M;
  for (int i = 0; i < 3; ++i) {
    auto& a = out.axis[i];
    const auto& sh = r.shaper[i];
    a.type = quell::launch::shaper_type_of(sh.type);
    a.A1 = sh.A.empty() ? 1.0 : sh.A[0];
    a.T2_s = sh.T.size() >= 2 ? sh.T[1] : 0.0;
    a.M_axis = r.M_axis[i];
    a.phi_rad = r.phi ? (*r.phi)[i] : 0.0;
    a.phi_valid = r.phi && r.phi_valid[i];
    a.rule = r.rule ? static_cast<quell_UpdateRule>((*r.rule)[i]) : quell_RULE_NONE;
    a.clipped = r.clipped[i];
    // TVIST's T2 varies: the record holds its first impulse's time only, so only that is given.
    a.impulse_count = static_cast<uint8_t>(std::min({sh.A.size(), sh.T.size(), std::size_t{quell_MAX_IMPULSES}}));
    for (std::size_t k = 0; k < a.impulse_count; ++k) {
      a.amplitude[k] = sh.A[k];
      a.time_s[k] = sh.T[k];
    }
  }
  quell::lockstep::copy_text(out.accel_sha256, r.accel_sha256);
  out.predicted_M = r.mlist ? r.mlist->predicted_M : 0.0;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"quell-learner: runs the trials of a launch and measures their residual vibration, on DDS"};
  quell::NodeOptions options;
  quell::add_node_options(app, options);
  quell::launch::LaunchFlags flags;
  quell::launch::add_launch_flags(app, flags);
  std::string expected_fingerprint;
  app.add_option("--fingerprint", expected_fingerprint,
                 "the launch's fingerprint as the launcher resolved it: refuse to run any other");
  return quell::run_node("learner", app, argc, argv, [&] {
    quell::launch::LaunchConfig config =
        quell::launch::resolve_launch(flags, quell::launch::deploy_file("default.toml"));
    if (!expected_fingerprint.empty() && expected_fingerprint != config.fingerprint) {
      throw quell::ConfigError("the learner resolved its flags to another launch than the launcher's (fingerprint " +
                               config.fingerprint.substr(0, 16) + ", expected " + expected_fingerprint.substr(0, 16) +
                               ")");
    }
    config.campaign.robot = options.robot;
    quell::dds::Participant participant(options.domain, "learner");
    quell::lockstep::Session session(participant, quell::session_params(options, "learner", quell_INPUT_ACCELERATION));
    quell::lockstep::TrialPublisher trials(participant);
    quell::dds::Topic<quell_Acceleration> accel_topic(participant);
    quell::dds::Topic<quell_TrialResult> result_topic(participant);
    // External tools that join late see the last results of this launch (keep-last depth).
    quell::dds::Writer<quell_TrialResult> results(participant, result_topic, quell::dds::qos::event(kResultHistory));
    // The learner uses a trial's samples at its end: woken once per batch of ticks (tick_io.hpp).
    quell::lockstep::TickInput<quell_Acceleration> accel_in(session, accel_topic, quell::lockstep::Wake::kInBatches);
    const std::vector<std::string> components{"plant", "servo", "shaper", "accel"};
    uint32_t trial_number = 0;
    try {
      quell::launch::Campaign campaign(config.campaign);
      const auto execute = [&](const quell_Trial& trial) {
        trial_number = trial.number;
        accel_in.start_trial(trial.number, trial.tick_count);
        trials.publish(trial);
        session.await_all(quell_STATUS_READY, trial.number, components, session.params().ready_timeout);
        accel_in.await_matched();
        session.report(quell_STATUS_RUNNING, trial.number, quell::lockstep::join(components));
        std::vector<Eigen::Vector3d> samples;
        samples.reserve(trial.tick_count);
        auto& bar = quell::launch::ProgressBar::terminal();
        char label[48];
        std::snprintf(label, sizeof label, "run %3u %-9s", trial.run_index, trial.mode);
        for (uint32_t n = 0; n < trial.tick_count; ++n) {
          const auto& a = accel_in.await(n);
          samples.emplace_back(a.specific_force_S_m_s2[0], a.specific_force_S_m_s2[1], a.specific_force_S_m_s2[2]);
          bar.show(label, n + 1, trial.tick_count);
        }
        bar.clear();
        session.await_all(quell_STATUS_DONE, trial.number, components, session.params().ready_timeout);
        // Samples refused on the way (from outside, or broken): said here, counted in Status.
        std::string drops = accel_in.drop_note();
        for (const auto& name : components) {
          const auto* peer = session.peers().find(name);
          if (peer != nullptr && !peer->text.empty()) drops += (drops.empty() ? "" : "; ") + name + ": " + peer->text;
        }
        session.report(quell_STATUS_DONE, trial.number, drops, trial.tick_count, accel_in.dropped());
        if (!drops.empty()) {
          std::printf("run %u (trial %u): %s\n", trial.run_index, trial.number, drops.c_str());
          std::fflush(stdout);
        }
        return samples;
      };
      quell::launch::check_output_folder(config);
      quell::launch::run_launch(config, campaign, execute, [&](const quell::launch::RunRecord& r) {
        results.write(trial_result(config.campaign.robot, r));
      });
      session.report(quell_STATUS_FINISHED, trial_number);
      return quell::kExitOk;
    } catch (const std::exception& e) {
      session.report(quell_STATUS_ERROR, trial_number, e.what());
      throw;
    }
  });
}
