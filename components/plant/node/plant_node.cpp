// quell-plant: the simulated robot as a DDS process. Per trial: starts at rest in the
// equilibrium of the trajectory's first point with the trial's payload, then per tick n
// publishes PlantState(n) (at once, and in the batched copy) and integrates over the tick with
// JointTorque(n) held.
//
// Each step runs in JointTorque's data-available listener, in Cyclone's receive thread, as the
// torque arrives (lockstep/on_arrival.hpp): no hand-over to a node thread on the plant-servo
// path (docs/performance.md has what that saves per tick). PlantState is written
// there without waiting (WriteFrom::kListener): a state that readers hold back goes to the
// node's thread, which waits for them as any writer would.
//
//   quell-plant [--config deploy/plant.toml] [--domain D] [--robot R] [--stall-timeout-ms MS] ...
#include <cmath>
#include <iostream>
#include <mutex>
#include <vector>

#include "quell/dds/error.hpp"
#include "quell/lockstep/on_arrival.hpp"
#include "quell/lockstep/session.hpp"
#include "quell/lockstep/tick_io.hpp"
#include "quell/node.hpp"
#include "quell/plant/config.hpp"
#include "quell/plant/simulation.hpp"

namespace {

using quell::robot::Vector3;

template <std::size_t N>
void copy(const Vector3& v, double (&out)[N]) {
  static_assert(N == 3);
  for (int i = 0; i < 3; ++i) out[i] = v[i];
}

quell_PlantState to_message(const quell::plant::PlantSample& s, uint32_t robot, uint32_t trial) {
  quell_PlantState m{};
  m.robot = robot;
  m.trial = trial;
  m.tick = s.tick;
  m.time_s = s.time_s;
  copy(s.motor_angle_rad, m.motor_angle_rad);
  copy(s.motor_rate_rad_s, m.motor_rate_rad_s);
  copy(s.link_angle_rad, m.link_angle_rad);
  copy(s.link_rate_rad_s, m.link_rate_rad_s);
  copy(s.link_accel_rad_s2, m.link_accel_rad_s2);
  copy(s.p_WTip_W_m, m.p_WTip_W_m);
  copy(s.a_WTip_W_m_s2, m.a_WTip_W_m_s2);
  return m;
}

// One trial's ticks, integrated as each JointTorque arrives (lockstep::TicksOnArrival): tick n's
// torque in, the step over the tick, PlantState(n + 1) out at once. Its batched copy may wait
// (its readers take 32 ticks at a time, and one that is stopped holds the writer back): that
// write is left to the node's thread, so the listener never waits on DDS. Up to kCopyBacklog
// copies wait for that thread; beyond, the listener leaves the ticks to it too, which keeps the
// copy's back-pressure on the lockstep as when the thread did everything.
class PlantTicks {
 public:
  static constexpr std::size_t kCopyBacklog = std::size_t{4} * quell::lockstep::kWakeBatch;

  PlantTicks(quell::lockstep::TicksOnArrival& on_arrival, quell::lockstep::TickInput<quell_JointTorque>& torques,
             const quell::lockstep::TickOutput<quell_PlantState>& states,
             const quell::lockstep::TickOutput<quell_PlantState>& copies, quell::plant::PlantSimulation& simulation,
             uint32_t robot, uint32_t trial)
      : on_arrival_(on_arrival),
        torques_(torques),
        states_(states),
        copies_(copies),
        simulation_(simulation),
        robot_(robot),
        trial_(trial) {}

  quell::lockstep::TicksOnArrival::Trial trial(uint32_t tick_count) {
    return {tick_count, [this, tick_count] { return advance(tick_count); }, [this] { return write_copies(); },
            [this](uint32_t n) { return torques_.timeout_for(n); },
            [this](uint32_t n) { return torques_.timeout_message(n); }};
  }

  // Tick 0's state, before any torque: on the node's thread.
  void write_first_state() {
    const quell_PlantState state = to_message(simulation_.sample(), robot_, trial_);
    states_.write(state);  // first: the servo waits for it
    copies_.write(state);
  }

 private:
  uint32_t advance(uint32_t tick_count) {
    while (next_ < tick_count) {
      {
        const std::lock_guard lock(backlog_mutex_);
        if (held_back_.holding() || backlog_.size() >= kCopyBacklog) {
          on_arrival_.wake();
          break;
        }
      }
      const quell_JointTorque* torque = torques_.try_take(next_);
      if (torque == nullptr) break;
      simulation_.step(Vector3(torque->motor_torque_Nm[0], torque->motor_torque_Nm[1], torque->motor_torque_Nm[2]));
      if (++next_ == tick_count) {
        on_arrival_.wake();
        break;
      }
      const quell_PlantState state = to_message(simulation_.sample(), robot_, trial_);
      const bool sent = states_.try_write(state);
      const std::lock_guard lock(backlog_mutex_);
      backlog_.push_back(state);
      if (!sent) {
        held_back_.hold(state);  // the node's thread writes it; the next torque cannot come before
        on_arrival_.wake();
        break;
      }
      if ((state.tick + 1) % quell::lockstep::kWakeBatch == 0) on_arrival_.wake();
    }
    return next_;
  }

  // On the node's thread: a state its readers held back, then the copies waiting, in tick
  // order (the only writer of the copy).
  bool write_copies() {
    const bool wrote_held_back = held_back_.write_to(states_);
    std::vector<quell_PlantState> batch;
    {
      const std::lock_guard lock(backlog_mutex_);
      batch.swap(backlog_);
    }
    for (const auto& state : batch) copies_.write(state);
    return wrote_held_back || !batch.empty();
  }

  quell::lockstep::TicksOnArrival& on_arrival_;
  quell::lockstep::TickInput<quell_JointTorque>& torques_;
  const quell::lockstep::TickOutput<quell_PlantState>& states_;
  const quell::lockstep::TickOutput<quell_PlantState>& copies_;
  quell::plant::PlantSimulation& simulation_;
  uint32_t robot_, trial_;
  uint32_t next_ = 0;
  std::mutex backlog_mutex_;  // the listener (under TicksOnArrival's lock) and the node's thread
  std::vector<quell_PlantState> backlog_;
  quell::lockstep::HeldBack<quell_PlantState> held_back_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"quell-plant: the simulated 3-axis flexible-joint robot (CVODE) on DDS"};
  quell::NodeOptions options;
  quell::add_node_options(app, options);
  std::string config_path;
  app.add_option("--config", config_path, "plant parameters (TOML, deploy/plant.toml); default: built-in");
  return quell::run_node("plant", app, argc, argv, [&] {
    // Bad configuration: refused before anything starts (exit 2).
    const quell::plant::PlantConfig config = quell::plant::load_plant_config(config_path);
    quell::NodeSession node(options, "plant", quell_INPUT_JOINT_TORQUE);
    auto& participant = node.participant;
    auto& session = node.session;
    quell::dds::Topic<quell_JointTorque> torque_topic(participant);
    quell::dds::Topic<quell_PlantState> state_topic(participant);
    quell::lockstep::TickInput<quell_JointTorque> torque_in(session, torque_topic);
    quell::lockstep::TickOutput<quell_PlantState> state_out(
        session, state_topic, quell_INPUT_PLANT_STATE, quell::lockstep::Send::kEveryTick,
        quell::dds::qos::Partition::kRobot, quell::lockstep::WriteFrom::kListener);
    // The same samples again, a batch of ticks per datagram, for the readers off the
    // plant-servo path (qos.hpp): they cost the plant and them one datagram per batch.
    quell::lockstep::TickOutput<quell_PlantState> state_batched(session, state_topic, quell_INPUT_PLANT_STATE_BATCHED,
                                                                quell::lockstep::Send::kInBatches,
                                                                quell::dds::qos::Partition::kRobotBatched);
    quell::lockstep::TicksOnArrival on_arrival({torque_in.reader().handle()});
    return quell::serve_trials(session, [&](const quell_Trial& trial, uint32_t& tick) {
      const auto params = config.robot.with_payload(trial.payload_kg);
      const Vector3 start(trial.points_rad[0][0], trial.points_rad[0][1], trial.points_rad[0][2]);
      quell::plant::PlantSimulation simulation(params, start, trial.dt_s, config.tolerances);
      quell::enter_trial(session, trial, state_out, torque_in);
      state_batched.start_trial(trial.tick_count);
      state_batched.await_readers(trial.number);
      torque_in.pause_wakes();  // taken in the listener
      PlantTicks ticks(on_arrival, torque_in, state_out, state_batched, simulation, options.robot, trial.number);
      ticks.write_first_state();
      const auto ticks_of_trial = ticks.trial(trial.tick_count);
      on_arrival.run(session, ticks_of_trial, tick);
      session.report(quell_STATUS_DONE, trial.number, torque_in.drop_note(), tick, torque_in.dropped());
    });
  });
}
