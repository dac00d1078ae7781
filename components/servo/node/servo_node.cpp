// quell-servo: the joint servo as a DDS process. Tick n: JointCommand(n) and PlantState(n) in,
// JointTorque(n) out.
//
// Tick n is computed in the readers' data-available listener, in Cyclone's receive thread, the
// moment its last input arrives (PlantState(n): the shaper sends commands tens of ticks
// ahead; lockstep/on_arrival.hpp). Handing the sample to a thread of the node's own would cost a
// futex wake and a thread wake-up per tick (docs/performance.md). The plant does the same.
// The node's thread sets each trial up, watches for stalls and peers' faults, and reports.
//
// JointTorque is written there without waiting (WriteFrom::kListener): a torque that readers
// hold back (a tool that acknowledges late or stops taking) goes to the node's thread, which
// waits for them for up to 2 s as any writer would, and then fails the trial naming them.
#include "quell/lockstep/on_arrival.hpp"
#include "quell/lockstep/tick_io.hpp"
#include "quell/node.hpp"
#include "quell/plant/config.hpp"
#include "quell/servo/config.hpp"

namespace {

using quell::lockstep::TickInput;
using quell::lockstep::TickOutput;

// One trial's ticks, computed as their inputs arrive (lockstep::TicksOnArrival).
class ServoTicks {
 public:
  ServoTicks(quell::lockstep::TicksOnArrival& on_arrival, TickInput<quell_JointCommand>& commands,
             TickInput<quell_PlantState>& states, TickOutput<quell_JointTorque>& torques, quell::servo::Servo& servo,
             uint32_t robot)
      : commands_(commands),
        states_(states),
        torques_(torques),
        servo_(servo),
        robot_(robot),
        on_arrival_(on_arrival) {}

  quell::lockstep::TicksOnArrival::Trial trial(uint32_t tick_count) {
    return {
        tick_count, [this, tick_count] { return advance(tick_count); },
        [this] { return held_back_.write_to(torques_); }, [this](uint32_t n) { return states_.timeout_for(n); },
        [this](uint32_t n) { return state_ == nullptr ? states_.timeout_message(n) : commands_.timeout_message(n); }};
  }

 private:
  // Every tick whose inputs are both in.
  uint32_t advance(uint32_t tick_count) {
    while (next_ < tick_count && !held_back_.holding()) {
      if (command_ == nullptr) command_ = commands_.try_take(next_);
      if (state_ == nullptr) state_ = states_.try_take(next_);
      if (command_ == nullptr || state_ == nullptr) break;
      write_tick(*command_, *state_);
      command_ = nullptr;
      state_ = nullptr;
      ++next_;
    }
    return next_;
  }

  void write_tick(const quell_JointCommand& c, const quell_PlantState& s) {
    quell::motion::JointSample reference;
    for (int i = 0; i < 3; ++i) {
      reference.position_rad[i] = c.position_rad[i];
      reference.velocity_rad_s[i] = c.velocity_rad_s[i];
      reference.acceleration_rad_s2[i] = c.acceleration_rad_s2[i];
    }
    const auto out =
        servo_.update(reference, Eigen::Vector3d(s.motor_angle_rad[0], s.motor_angle_rad[1], s.motor_angle_rad[2]),
                      Eigen::Vector3d(s.motor_rate_rad_s[0], s.motor_rate_rad_s[1], s.motor_rate_rad_s[2]));
    quell_JointTorque t{};
    t.robot = robot_;
    t.trial = s.trial;
    t.tick = next_;
    for (int i = 0; i < 3; ++i) t.motor_torque_Nm[i] = out.torque_Nm[i];
    if (!torques_.try_write(t)) {
      held_back_.hold(t);  // for the node's thread; the next state cannot come before
      on_arrival_.wake();
    }
  }

  TickInput<quell_JointCommand>& commands_;
  TickInput<quell_PlantState>& states_;
  TickOutput<quell_JointTorque>& torques_;
  quell::servo::Servo& servo_;
  uint32_t robot_;
  uint32_t next_ = 0;
  quell::lockstep::TicksOnArrival& on_arrival_;
  quell::lockstep::HeldBack<quell_JointTorque> held_back_;
  const quell_JointCommand* command_ = nullptr;  // taken for next_, waiting for its state
  const quell_PlantState* state_ = nullptr;      // taken for next_, waiting for its command
};

}  // namespace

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
    quell::NodeSession node(options, "servo", quell_INPUT_JOINT_COMMAND | quell_INPUT_PLANT_STATE);
    auto& participant = node.participant;
    auto& session = node.session;
    quell::dds::Topic<quell_JointCommand> command_topic(participant);
    quell::dds::Topic<quell_PlantState> state_topic(participant);
    quell::dds::Topic<quell_JointTorque> torque_topic(participant);
    TickInput<quell_JointCommand> command_in(session, command_topic);
    TickInput<quell_PlantState> state_in(session, state_topic);
    TickOutput<quell_JointTorque> torque_out(session, torque_topic, quell_INPUT_JOINT_TORQUE,
                                             quell::lockstep::Send::kEveryTick, quell::dds::qos::Partition::kRobot,
                                             quell::lockstep::WriteFrom::kListener);
    quell::lockstep::TicksOnArrival on_arrival({command_in.reader().handle(), state_in.reader().handle()});
    return quell::serve_trials(session, [&](const quell_Trial& trial, uint32_t& tick) {
      const quell::robot::RobotModel model(plant.robot.with_payload(trial.payload_kg));
      quell::servo::Servo servo(gains, model, trial.dt_s);
      quell::enter_trial(session, trial, torque_out, command_in, state_in);
      // The inputs wake no waitset: their samples are taken in the listener.
      command_in.pause_wakes();
      state_in.pause_wakes();
      ServoTicks ticks(on_arrival, command_in, state_in, torque_out, servo, options.robot);
      const auto ticks_of_trial = ticks.trial(trial.tick_count);
      on_arrival.run(session, ticks_of_trial, tick);
      quell_DropCounts dropped = command_in.dropped();
      quell::lockstep::accumulate(dropped, state_in.dropped());
      session.report(quell_STATUS_DONE, trial.number,
                     quell::lockstep::join_drop_notes(command_in.drop_note(), state_in.drop_note()), tick, dropped);
    });
  });
}
