// Drives quell-plant over DDS for its tests: `coordinator` publishes one Trial and runs the
// handshake; `servo` answers each PlantState with a JointTorque (plant_drive.hpp) and reports
// the SHA-256 of every PlantState it received.
//
//   plant_driver coordinator --domain D --ticks N --payload KG --start-deg A,B,C
//   plant_driver servo --domain D
#include <CLI/CLI.hpp>

#include <iostream>
#include <numbers>

#include "plant_drive.hpp"
#include "quell/lockstep/session.hpp"
#include "quell/lockstep/validate.hpp"
#include "quell/lockstep/tick_io.hpp"
#include "quell/node.hpp"

namespace {

using namespace std::chrono_literals;

struct Options {
  std::string role;
  quell::NodeOptions node;
  uint32_t ticks = 2000;
  double payload_kg = 120;
  std::vector<double> start_deg{0, 57, 36};
  double dt_s = 1e-3;
};

int coordinator(const Options& o) {
  quell::dds::Participant participant(o.node.domain, "learner");
  quell::lockstep::Session session(participant, quell::session_params(o.node, "learner", 0));
  quell::lockstep::TrialPublisher trials(participant);
  double pose_rad[3];
  for (int i = 0; i < 3; ++i) pose_rad[i] = o.start_deg[i] * std::numbers::pi / 180.0;
  quell_Trial trial = quell::lockstep::hold_trial(o.node.robot, 0, o.ticks, o.dt_s, pose_rad);
  trial.payload_kg = o.payload_kg;
  const std::vector<std::string> components{"plant", "servo"};
  try {
    trials.publish(trial);
    session.await_all(quell_STATUS_READY, 0, components, 30s);
    session.report(quell_STATUS_RUNNING, 0, quell::lockstep::join(components));
    session.await_all(quell_STATUS_DONE, 0, components, 600s);
    std::cout << "servo digest " << session.peers().find("servo")->text << std::endl;
    session.report(quell_STATUS_FINISHED, 0);
    return 0;
  } catch (const std::exception& e) {
    session.report(quell_STATUS_ERROR, 0, e.what());
    std::cerr << "coordinator: " << e.what() << std::endl;
    return 1;
  }
}

int servo(const Options& o) {
  quell::dds::Participant participant(o.node.domain, "servo");
  quell::lockstep::Session session(participant, quell::session_params(o.node, "servo", quell_INPUT_PLANT_STATE));
  quell::dds::Topic<quell_PlantState> state_topic(participant);
  quell::dds::Topic<quell_JointTorque> torque_topic(participant);
  quell::lockstep::TickInput<quell_PlantState> state_in(session, state_topic);
  quell::lockstep::TickOutput<quell_JointTorque> torque_out(session, torque_topic, quell_INPUT_JOINT_TORQUE);
  try {
    while (auto trial = session.await_trial()) {
      // The holding torque, as the plant computes it, from the same library.
      const auto params = quell::robot::RobotParams::defaults().with_payload(trial->payload_kg);
      const quell::robot::Vector3 start(trial->points_rad[0][0], trial->points_rad[0][1], trial->points_rad[0][2]);
      const quell::plant::PlantSimulation reference(params, start, trial->dt_s);
      state_in.await_matched();
      state_in.start_trial(trial->number, trial->tick_count);
      session.report(quell_STATUS_READY, trial->number);
      session.await_start(trial->number);
      torque_out.await_readers(trial->number);
      quell::Sha256 sha;
      for (uint32_t n = 0; n < trial->tick_count; ++n) {
        const auto& s = state_in.await(n);
        quell::plant::test::hash(sha, s);
        const auto tau = quell::plant::test::drive_torque(reference.holding_torque(), s);
        quell_JointTorque out{};
        out.robot = o.node.robot;
        out.trial = trial->number;
        out.tick = n;
        for (int i = 0; i < 3; ++i) out.motor_torque_Nm[i] = tau[i];
        torque_out.write(out);
      }
      session.report(quell_STATUS_DONE, trial->number, sha.hex(), trial->tick_count, state_in.dropped());
    }
    return 0;
  } catch (const std::exception& e) {
    session.report(quell_STATUS_ERROR, 0, e.what());
    std::cerr << "servo: " << e.what() << std::endl;
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"quell-plant test driver"};
  Options o;
  app.add_option("role", o.role)->required()->check(CLI::IsMember({"coordinator", "servo"}));
  quell::add_node_options(app, o.node);
  app.add_option("--ticks", o.ticks);
  app.add_option("--payload", o.payload_kg);
  app.add_option("--start-deg", o.start_deg)->expected(3)->delimiter(',');
  return quell::run_node(o.role.empty() ? "driver" : o.role, app, argc, argv,
                         [&] { return o.role == "coordinator" ? coordinator(o) : servo(o); });
}
