// quell-learner: runs a launch's trials over DDS. Publishes each Trial, waits for every
// component's READY, starts it, collects Acceleration tick by tick, waits for every DONE, and
// measures; writes summary.json and runs/ as each run completes.
//
//   quell-learner --launch OUT/logs/launch.json [--domain D] [--robot R]
#include <algorithm>
#include <cstdio>
#include <iostream>

#include "quell/config.hpp"
#include "quell/dds/error.hpp"
#include "quell/dds/qos.hpp"
#include "quell/launch/launch_run.hpp"
#include "quell/launch/progress.hpp"
#include "quell/launch/resolved_launch.hpp"
#include "quell/launch/trial_topic.hpp"
#include "quell/lockstep/session.hpp"
#include "quell/lockstep/tick_io.hpp"
#include "quell/node.hpp"

namespace {
constexpr int32_t kResultHistory = 64;
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"quell-learner: runs the trials of a launch and measures their residual vibration, on DDS"};
  quell::NodeOptions options;
  quell::add_node_options(app, options);
  std::string launch_file;
  app.add_option("--launch", launch_file, "the launch as quell-launch resolved it (OUT/logs/launch.json)")->required();
  return quell::run_node("learner", app, argc, argv, [&] {
    quell::launch::LaunchConfig config = quell::launch::read_resolved_launch(launch_file);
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
      quell::campaign::Campaign campaign(config.campaign);
      const auto execute = [&](const quell::campaign::Trial& planned) {
        const quell_Trial trial = quell::launch::to_topic(planned);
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
      quell::launch::run_launch(config, campaign, execute, [&](const quell::campaign::RunRecord& r) {
        results.write(quell::launch::to_topic(config.campaign.robot, r));
      });
      session.report(quell_STATUS_FINISHED, trial_number);
      return quell::kExitOk;
    } catch (const std::exception& e) {
      session.report(quell_STATUS_ERROR, trial_number, e.what());
      throw;
    }
  });
}
