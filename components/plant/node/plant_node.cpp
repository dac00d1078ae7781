// quell-plant: the simulated robot as a DDS process. Per trial: starts at rest in the
// equilibrium of the trajectory's first point with the trial's payload, then per tick n
// publishes PlantState(n) (at once, and in the batched copy) and integrates over the tick with
// JointTorque(n) held.
//
//   quell-plant [--config deploy/plant.toml] [--domain D] [--robot R] [--stall-timeout-ms MS] ...
#include <cmath>
#include <iostream>

#include "quell/dds/error.hpp"
#include "quell/lockstep/session.hpp"
#include "quell/lockstep/tick_io.hpp"
#include "quell/node.hpp"
#include "quell/plant/config.hpp"
#include "quell/plant/simulation.hpp"

namespace {

using quell::plant::Vector3;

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

// What the plant needs of a Trial, checked: a bad one ends the run with a clear error rather
// than a simulation of nonsense.
std::string trial_problem(const quell_Trial& t) {
  if (!(t.dt_s > 0 && t.dt_s <= 0.1)) return "dt_s must be in (0, 0.1] s, got " + std::to_string(t.dt_s);
  if (t.tick_count == 0) return "tick_count must be positive";
  if (!(t.payload_kg >= 0 && t.payload_kg <= 500))
    return "payload_kg must be in [0, 500] kg, got " + std::to_string(t.payload_kg);
  if (t.point_count < 1 || t.point_count > quell_MAX_POINTS)
    return "point_count must be in [1, 8], got " + std::to_string(t.point_count);
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(t.points_rad[0][i])) return "points_rad[0][" + std::to_string(i) + "] is not finite";
  }
  return {};
}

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
    quell::dds::Participant participant(options.domain, "plant");
    quell::lockstep::Session session(participant, quell::session_params(options, "plant", quell_INPUT_JOINT_TORQUE));
    quell::dds::Topic<quell_JointTorque> torque_topic(participant);
    quell::dds::Topic<quell_PlantState> state_topic(participant);
    quell::lockstep::TickInput<quell_JointTorque> torque_in(session, torque_topic);
    quell::lockstep::TickOutput<quell_PlantState> state_out(session, state_topic, quell_INPUT_PLANT_STATE);
    // The same samples again, a batch of ticks per datagram, for the readers off the
    // plant-servo path (qos.hpp): they cost the plant and them one datagram per batch.
    quell::lockstep::TickOutput<quell_PlantState> state_batched(session, state_topic, quell_INPUT_PLANT_STATE_BATCHED,
                                                                quell::lockstep::Send::kInBatches,
                                                                quell::dds::qos::Partition::kRobotBatched);
    return quell::serve_trials(session, [&](const quell_Trial& trial, uint32_t& tick) {
      if (const auto problem = trial_problem(trial); !problem.empty()) {
        throw quell::dds::LockstepError("invalid Trial " + std::to_string(trial.number) + ": " + problem);
      }
      auto params = config.robot;
      params.payload_kg = trial.payload_kg;
      const Vector3 start(trial.points_rad[0][0], trial.points_rad[0][1], trial.points_rad[0][2]);
      quell::plant::PlantSimulation simulation(params, start, trial.dt_s, config.tolerances);
      quell::enter_trial(session, trial, state_out, torque_in);
      state_batched.start_trial(trial.tick_count);
      state_batched.await_readers(trial.number);
      for (; tick < trial.tick_count; ++tick) {
        const quell_PlantState state = to_message(simulation.sample(), options.robot, trial.number);
        state_out.write(state);  // first: the servo waits for it
        state_batched.write(state);
        const auto& torque = torque_in.await(tick);
        simulation.step(Vector3(torque.motor_torque_Nm[0], torque.motor_torque_Nm[1], torque.motor_torque_Nm[2]));
      }
      session.report(quell_STATUS_DONE, trial.number, torque_in.drop_note(), tick, torque_in.dropped());
    });
  });
}
