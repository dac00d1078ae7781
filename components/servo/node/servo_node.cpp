// quell-servo: the joint servo as a DDS process. Tick n: JointCommand(n) and PlantState(n) in,
// JointTorque(n) out, on its own thread, woken by a waitset. Not in the readers' listener, which
// would save a thread wake-up per tick: a write there that meets back-pressure (256
// unacknowledged samples) blocks Cyclone's receive thread, the very one that must take the
// plant's acknowledgements, so the tick waits out the 2 s blocking time (seen under load).
#include "quell/dds/error.hpp"
#include "quell/lockstep/tick_io.hpp"
#include "quell/node.hpp"
#include "quell/plant/config.hpp"
#include "quell/servo/config.hpp"

int main(int argc, char** argv) {
  CLI::App app{"quell-servo: P position / PI velocity cascade per axis, on DDS"};
  quell::NodeOptions options;
  quell::add_node_options(app, options);
  std::string plant_config;
  app.add_option("--plant-config", plant_config, "the robot model the feed-forward uses (deploy/plant.toml)");
  std::string servo_config;
  app.add_option("--config", servo_config, "the servo's gains (deploy/servo.toml); default: built-in");
  return quell::run_node("servo", app, argc, argv, [&] {
    const quell::plant::PlantConfig plant = quell::plant::load_plant_config(plant_config);
    const quell::servo::ServoParams gains = quell::servo::load_servo_config(servo_config);
    quell::dds::Participant participant(options.domain, "servo");
    quell::lockstep::Session session(
        participant, quell::session_params(options, "servo", quell_INPUT_JOINT_COMMAND | quell_INPUT_PLANT_STATE));
    quell::dds::Topic<quell_JointCommand> command_topic(participant);
    quell::dds::Topic<quell_PlantState> state_topic(participant);
    quell::dds::Topic<quell_JointTorque> torque_topic(participant);
    quell::lockstep::TickInput<quell_JointCommand> command_in(session, command_topic);
    quell::lockstep::TickInput<quell_PlantState> state_in(session, state_topic);
    quell::lockstep::TickOutput<quell_JointTorque> torque_out(session, torque_topic, quell_INPUT_JOINT_TORQUE);
    return quell::serve_trials(session, [&](const quell_Trial& trial, uint32_t& tick) {
      auto robot = plant.robot;
      robot.payload_kg = trial.payload_kg;
      const quell::plant::RobotModel model(robot);
      quell::servo::Servo servo(gains, model, trial.dt_s);
      quell::enter_trial(session, trial, torque_out, command_in, state_in);
      for (; tick < trial.tick_count; ++tick) {
        const auto& c = command_in.await(tick);
        const auto& s = state_in.await(tick);
        quell::shaper::JointSample reference;
        for (int i = 0; i < 3; ++i) {
          reference.position_rad[i] = c.position_rad[i];
          reference.velocity_rad_s[i] = c.velocity_rad_s[i];
          reference.acceleration_rad_s2[i] = c.acceleration_rad_s2[i];
        }
        const auto out =
            servo.update(reference, Eigen::Vector3d(s.motor_angle_rad[0], s.motor_angle_rad[1], s.motor_angle_rad[2]),
                         Eigen::Vector3d(s.motor_rate_rad_s[0], s.motor_rate_rad_s[1], s.motor_rate_rad_s[2]));
        quell_JointTorque t{};
        t.robot = options.robot;
        t.trial = trial.number;
        t.tick = tick;
        for (int i = 0; i < 3; ++i) t.motor_torque_Nm[i] = out.torque_Nm[i];
        torque_out.write(t);
      }
      quell_DropCounts dropped = command_in.dropped();
      quell::lockstep::accumulate(dropped, state_in.dropped());
      const std::string notes[] = {command_in.drop_note(), state_in.drop_note()};
      session.report(quell_STATUS_DONE, trial.number,
                     notes[0].empty() || notes[1].empty() ? notes[0] + notes[1] : notes[0] + "; " + notes[1], tick,
                     dropped);
    });
  });
}
