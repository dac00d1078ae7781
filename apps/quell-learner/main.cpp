// quell-learner: runs a launch's trials over DDS. Publishes each Trial, waits for every
// component's READY, starts it, collects Acceleration tick by tick, waits for every DONE, and
// measures; writes summary.json and runs/ as each run completes.
//
//   quell-learner --launch OUT/logs/launch.json [--domain D] [--robot R]
#include <algorithm>
#include <cstdio>
#include <iostream>

#include "quell/app/launch_run.hpp"
#include "quell/app/progress.hpp"
#include "quell/app/resolved_launch.hpp"
#include "quell/app/trial_topic.hpp"
#include "quell/config.hpp"
#include "quell/dds/error.hpp"
#include "quell/dds/qos.hpp"
#include "quell/lockstep/session.hpp"
#include "quell/lockstep/tick_io.hpp"
#include "quell/node.hpp"

namespace {

constexpr int32_t kResultHistory = 64;

// One trial over DDS: the Trial published, every component's READY awaited, RUNNING reported,
// the Acceleration collected tick by tick, every DONE awaited; the drops on the way said and
// counted in Status.
class DdsTrials {
 public:
  DdsTrials(quell::dds::Participant& participant, quell::lockstep::Session& session)
      : session_(session),
        trials_(participant),
        accel_topic_(participant),
        // The learner uses a trial's samples at its end: woken once per batch of ticks (tick_io.hpp).
        accel_in_(session, accel_topic_, quell::lockstep::Wake::kInBatches) {}

  std::vector<Eigen::Vector3d> run(const quell::campaign::Trial& planned) {
    const quell_Trial trial = quell::app::to_topic(planned);
    number_ = trial.number;
    accel_in_.start_trial(trial.number, trial.tick_count);
    trials_.publish(trial);
    session_.await_all(quell_STATUS_READY, trial.number, kComponents, session_.params().ready_timeout);
    accel_in_.await_matched();
    session_.report(quell_STATUS_RUNNING, trial.number, quell::lockstep::join(kComponents));
    std::vector<Eigen::Vector3d> samples;
    samples.reserve(trial.tick_count);
    auto& bar = quell::app::ProgressBar::terminal();
    char label[48];
    std::snprintf(label, sizeof label, "run %3u %-9s", trial.run_index, trial.mode);
    for (uint32_t n = 0; n < trial.tick_count; ++n) {
      const auto& a = accel_in_.await(n);
      samples.emplace_back(a.specific_force_S_m_s2[0], a.specific_force_S_m_s2[1], a.specific_force_S_m_s2[2]);
      bar.show(label, n + 1, trial.tick_count);
    }
    bar.clear();
    session_.await_all(quell_STATUS_DONE, trial.number, kComponents, session_.params().ready_timeout);
    report_drops(trial);
    return samples;
  }

  // The trial under way, or the last one (what Status reports an error of).
  [[nodiscard]] uint32_t number() const noexcept { return number_; }

 private:
  // Samples refused on the way (from outside, or broken): said here, counted in Status.
  void report_drops(const quell_Trial& trial) {
    std::string drops = accel_in_.drop_note();
    for (const auto& name : kComponents) {
      const auto* peer = session_.peers().find(name);
      if (peer != nullptr && !peer->text.empty()) drops += (drops.empty() ? "" : "; ") + name + ": " + peer->text;
    }
    session_.report(quell_STATUS_DONE, trial.number, drops, trial.tick_count, accel_in_.dropped());
    if (!drops.empty()) {
      std::printf("run %u (trial %u): %s\n", trial.run_index, trial.number, drops.c_str());
      std::fflush(stdout);
    }
  }

  inline static const std::vector<std::string> kComponents{"plant", "servo", "shaper", "accel"};
  quell::lockstep::Session& session_;
  quell::lockstep::TrialPublisher trials_;
  quell::dds::Topic<quell_Acceleration> accel_topic_;
  quell::lockstep::TickInput<quell_Acceleration> accel_in_;
  uint32_t number_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"quell-learner: runs the trials of a launch and measures their residual vibration, on DDS"};
  quell::NodeOptions options;
  quell::add_node_options(app, options);
  std::string launch_file;
  app.add_option("--launch", launch_file, "the launch as quell-launch resolved it (OUT/logs/launch.json)")->required();
  return quell::run_node("learner", app, argc, argv, [&] {
    quell::app::LaunchConfig config = quell::app::read_resolved_launch(launch_file);
    config.campaign.robot = options.robot;
    quell::NodeSession node(options, "learner", quell_INPUT_ACCELERATION);
    auto& participant = node.participant;
    auto& session = node.session;
    quell::dds::Topic<quell_TrialResult> result_topic(participant);
    // External tools that join late see the last results of this launch (keep-last depth).
    quell::dds::Writer<quell_TrialResult> results(participant, result_topic, quell::dds::qos::event(kResultHistory));
    DdsTrials trials(participant, session);
    try {
      quell::campaign::Campaign campaign(config.campaign);
      quell::app::check_output_folder(config);
      quell::app::run_launch(
          config, campaign, [&](const quell::campaign::Trial& t) { return trials.run(t); },
          [&](const quell::campaign::RunRecord& r) { results.write(quell::app::to_topic(config.campaign.robot, r)); });
      session.report(quell_STATUS_FINISHED, trials.number());
      return quell::kExitOk;
    } catch (const std::exception& e) {
      session.report(quell_STATUS_ERROR, trials.number(), e.what());
      throw;
    }
  });
}
