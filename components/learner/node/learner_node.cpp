// quell-learner: runs a launch's trials over DDS. Publishes each Trial, waits for every
// component's READY, starts it, collects Acceleration tick by tick, waits for every DONE, and
// measures; writes summary.json and runs/ as each run completes.
//
//   quell-learner [--domain D] [--robot R] [launch flags: --config --out --mode --trajectory ...]
#include <iostream>

#include "quell/dds/error.hpp"
#include "quell/learner/launch_config.hpp"
#include "quell/learner/output.hpp"
#include "quell/lockstep/tick_io.hpp"
#include "quell/node.hpp"

int main(int argc, char** argv) {
  CLI::App app{"quell-learner: runs the trials of a launch and measures their residual vibration, on DDS"};
  quell::NodeOptions options;
  quell::add_node_options(app, options);
  quell::learner::LaunchFlags flags;
  quell::learner::add_launch_flags(app, flags);
  return quell::run_node("learner", app, argc, argv, [&] {
    quell::learner::LaunchConfig config = quell::learner::resolve_launch(flags, QUELL_DEFAULT_CONFIG);
    config.campaign.robot = options.robot;
    quell::dds::Participant participant(options.domain, "learner");
    quell::lockstep::Session session(participant, quell::session_params(options, "learner", quell_INPUT_ACCELERATION));
    quell::lockstep::TrialPublisher trials(participant);
    quell::dds::Topic<quell_Acceleration> accel_topic(participant);
    quell::lockstep::TickInput<quell_Acceleration> accel_in(session, accel_topic);
    const std::vector<std::string> components{"plant", "servo", "shaper", "accel"};
    uint32_t trial_number = 0;
    try {
      quell::learner::Campaign campaign(config.campaign);
      const auto execute = [&](const quell_Trial& trial) {
        trial_number = trial.number;
        accel_in.start_trial(trial.number, trial.tick_count);
        trials.publish(trial);
        session.await_all(quell_STATUS_READY, trial.number, components, session.params().ready_timeout);
        accel_in.await_matched();
        session.report(quell_STATUS_RUNNING, trial.number, quell::lockstep::join(components));
        std::vector<Eigen::Vector3d> samples;
        samples.reserve(trial.tick_count);
        for (uint32_t n = 0; n < trial.tick_count; ++n) {
          const auto& a = accel_in.await(n);
          samples.emplace_back(a.specific_force_S_m_s2[0], a.specific_force_S_m_s2[1], a.specific_force_S_m_s2[2]);
        }
        session.await_all(quell_STATUS_DONE, trial.number, components, session.params().ready_timeout);
        return samples;
      };
      const auto runs = campaign.run(execute, [&](const quell::learner::RunRecord& r) {
        quell::learner::write_run_csv(config.out_dir, r, config.campaign.dt_s);
        quell::learner::print_run(r);
      });
      quell::learner::write_summary(config.out_dir, config.campaign, campaign, runs);
      quell::learner::print_table(runs, campaign);
      session.report(quell_STATUS_FINISHED, trial_number);
      return quell::kExitOk;
    } catch (const std::exception& e) {
      session.report(quell_STATUS_ERROR, trial_number, e.what());
      throw;
    }
  });
}
