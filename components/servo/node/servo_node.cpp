// quell-servo: the joint servo as a DDS process. Tick n: JointCommand(n) and PlantState(n) in,
// JointTorque(n) out.
//
// Tick n is computed in the readers' data-available listener, in Cyclone's receive thread, the
// moment its last input arrives (PlantState(n): the shaper sends commands tens of ticks
// ahead). Handing the sample to a thread of the node's own, as the plant does, costs a futex
// wake and a thread wake-up per tick: the five-process tick went from 147 to 126 µs (median of
// three alternated launches, same machine, 2026-12-16).
// The node's thread sets each trial up, watches for stalls and peers' faults, and reports.
//
// Writing in the receive thread is safe because the write never waits in the lockstep: the
// plant acknowledges JointTorque as it arrives (its reader has no sample limit, qos.hpp) and
// takes each torque before it sends the next state, so the writer never holds its 256
// unacknowledged samples. A tool's keep-all reader that stops taking with a full history
// does hold it back: the write then blocks for 2 s, as on any thread, the receive thread
// with it (it also takes that tool's acknowledgements), and the trial ends with the error
// naming the readers. (An earlier listener version, 2026-12-15, stalled under load; its cause
// was the other deadlock of qos.hpp, full readers, since removed.)
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>

#include "quell/dds/error.hpp"
#include "quell/dds/waitset.hpp"
#include "quell/lockstep/tick_io.hpp"
#include "quell/node.hpp"
#include "quell/plant/config.hpp"
#include "quell/servo/config.hpp"

namespace {

using quell::lockstep::TickInput;
using quell::lockstep::TickOutput;

class TicksOnArrival {
 public:
  TicksOnArrival(TickInput<quell_JointCommand>& commands, TickInput<quell_PlantState>& states,
                 TickOutput<quell_JointTorque>& torques, uint32_t robot)
      : commands_(commands), states_(states), torques_(torques), robot_(robot) {
    dds_listener_t* listener = dds_create_listener(this);
    dds_lset_data_available(listener, &TicksOnArrival::on_data);
    quell::dds::check(dds_set_listener(commands_.reader().handle(), listener), "dds_set_listener", "JointCommand");
    quell::dds::check(dds_set_listener(states_.reader().handle(), listener), "dds_set_listener", "PlantState");
    dds_delete_listener(listener);
  }
  TicksOnArrival(const TicksOnArrival&) = delete;
  TicksOnArrival& operator=(const TicksOnArrival&) = delete;
  ~TicksOnArrival() {
    deactivate();
    dds_set_listener(commands_.reader().handle(), nullptr);
    dds_set_listener(states_.reader().handle(), nullptr);
  }

  // Runs the trial's ticks in the listener; returns once the last is written. Throws
  // LockstepError on a gap, an invalid stream, a blocked write or no input within the
  // input's timeout (naming its writers), and what session.service() throws (peers' faults,
  // signals). `tick` follows the ticks done.
  void run(quell::lockstep::Session& session, quell::servo::Servo& servo, uint32_t tick_count, uint32_t& tick) {
    // The inputs wake no waitset: their samples are taken here, not by await().
    commands_.pause_wakes();
    states_.pause_wakes();
    {
      const std::lock_guard lock(mutex_);
      servo_ = &servo;
      next_ = 0;
      count_ = tick_count;
      command_ = nullptr;
      state_ = nullptr;
      error_.reset();
      active_ = true;
      advance_or_fail();  // what arrived before
    }
    struct Deactivate {
      TicksOnArrival& self;
      ~Deactivate() { self.deactivate(); }
    } guard{*this};
    constexpr auto kServicePeriod = std::chrono::milliseconds(20);
    uint32_t progress = 0;
    auto since = std::chrono::steady_clock::now();
    for (;;) {
      {
        std::unique_lock lock(mutex_);
        done_.wait_for(lock, kServicePeriod, [&] { return !active_; });
        tick = next_;
        if (error_) throw quell::dds::LockstepError(*error_);
        if (next_ >= count_) return;
        const auto now = std::chrono::steady_clock::now();
        if (next_ != progress) {
          progress = next_;
          since = now;
        } else if (now - since >= states_.timeout_for(next_)) {
          throw quell::dds::LockstepError(state_ == nullptr ? states_.timeout_message(next_)
                                                            : commands_.timeout_message(next_));
        }
      }
      // What a waitset would say: a signal, a peer's fault or a new Status.
      if (const int signal_number = quell::dds::ShutdownGuard::requested(); signal_number != 0) {
        throw quell::dds::ShutdownRequested(signal_number);
      }
      session.service();
    }
  }

 private:
  static void on_data(dds_entity_t /*reader*/, void* arg) {
    auto* self = static_cast<TicksOnArrival*>(arg);
    const std::lock_guard lock(self->mutex_);
    self->advance_or_fail();
  }

  // Under mutex_: every tick whose inputs are both in.
  void advance_or_fail() {
    if (!active_) return;
    try {
      while (next_ < count_) {
        if (command_ == nullptr) command_ = commands_.try_take(next_);
        if (state_ == nullptr) state_ = states_.try_take(next_);
        if (command_ == nullptr || state_ == nullptr) return;
        write_tick(*command_, *state_);
        command_ = nullptr;
        state_ = nullptr;
        ++next_;
      }
    } catch (const std::exception& e) {
      error_ = e.what();
    }
    active_ = false;
    done_.notify_all();
  }

  void write_tick(const quell_JointCommand& c, const quell_PlantState& s) {
    quell::shaper::JointSample reference;
    for (int i = 0; i < 3; ++i) {
      reference.position_rad[i] = c.position_rad[i];
      reference.velocity_rad_s[i] = c.velocity_rad_s[i];
      reference.acceleration_rad_s2[i] = c.acceleration_rad_s2[i];
    }
    const auto out =
        servo_->update(reference, Eigen::Vector3d(s.motor_angle_rad[0], s.motor_angle_rad[1], s.motor_angle_rad[2]),
                       Eigen::Vector3d(s.motor_rate_rad_s[0], s.motor_rate_rad_s[1], s.motor_rate_rad_s[2]));
    quell_JointTorque t{};
    t.robot = robot_;
    t.trial = s.trial;
    t.tick = next_;
    for (int i = 0; i < 3; ++i) t.motor_torque_Nm[i] = out.torque_Nm[i];
    torques_.write(t);
  }

  void deactivate() {
    const std::lock_guard lock(mutex_);
    active_ = false;
  }

  TickInput<quell_JointCommand>& commands_;
  TickInput<quell_PlantState>& states_;
  TickOutput<quell_JointTorque>& torques_;
  uint32_t robot_;
  std::mutex mutex_;  // the listener and the node's thread; held briefly by both
  std::condition_variable done_;
  bool active_ = false;  // the listener touches inputs, servo and output only while set
  quell::servo::Servo* servo_ = nullptr;
  uint32_t next_ = 0, count_ = 0;
  const quell_JointCommand* command_ = nullptr;  // taken for next_, waiting for its state
  const quell_PlantState* state_ = nullptr;      // taken for next_, waiting for its command
  std::optional<std::string> error_;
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
    quell::dds::Participant participant(options.domain, "servo");
    quell::lockstep::Session session(
        participant, quell::session_params(options, "servo", quell_INPUT_JOINT_COMMAND | quell_INPUT_PLANT_STATE));
    quell::dds::Topic<quell_JointCommand> command_topic(participant);
    quell::dds::Topic<quell_PlantState> state_topic(participant);
    quell::dds::Topic<quell_JointTorque> torque_topic(participant);
    TickInput<quell_JointCommand> command_in(session, command_topic);
    TickInput<quell_PlantState> state_in(session, state_topic);
    TickOutput<quell_JointTorque> torque_out(session, torque_topic, quell_INPUT_JOINT_TORQUE);
    TicksOnArrival ticks(command_in, state_in, torque_out, options.robot);
    return quell::serve_trials(session, [&](const quell_Trial& trial, uint32_t& tick) {
      auto robot = plant.robot;
      robot.payload_kg = trial.payload_kg;
      const quell::plant::RobotModel model(robot);
      quell::servo::Servo servo(gains, model, trial.dt_s);
      quell::enter_trial(session, trial, torque_out, command_in, state_in);
      ticks.run(session, servo, trial.tick_count, tick);
      quell_DropCounts dropped = command_in.dropped();
      quell::lockstep::accumulate(dropped, state_in.dropped());
      session.report(quell_STATUS_DONE, trial.number,
                     quell::lockstep::join_drop_notes(command_in.drop_note(), state_in.drop_note()), tick, dropped);
    });
  });
}
