// quell-accel: the tip accelerometer emulator as a DDS process. PlantState(n) (the batched copy) in,
// Acceleration(n) out; the noise seeded from the Trial's seed and the robot.
#include "quell/accel/config.hpp"
#include "quell/dds/error.hpp"
#include "quell/lockstep/tick_io.hpp"
#include "quell/node.hpp"

int main(int argc, char** argv) {
  CLI::App app{"quell-accel: tip accelerometer emulator (noise, bias, quantisation), on DDS"};
  quell::NodeOptions options;
  quell::add_node_options(app, options);
  std::string config_path;
  app.add_option("--config", config_path, "the sensor's parameters (deploy/accel.toml); default: built-in");
  return quell::run_node("accel", app, argc, argv, [&] {
    // Bad configuration: refused before anything starts (exit 2).
    const quell::accel::AccelParams params = quell::accel::load_accel_config(config_path);
    quell::NodeSession node(options, "accel", quell_INPUT_PLANT_STATE_BATCHED);
    auto& participant = node.participant;
    auto& session = node.session;
    quell::dds::Topic<quell_PlantState> state_topic(participant);
    quell::dds::Topic<quell_Acceleration> accel_topic(participant);
    // Off the plant-servo path: reads PlantState's batched copy, is woken once per batch of
    // ticks, and sends each batch as one datagram (tick_io.hpp, qos.hpp).
    quell::lockstep::TickInput<quell_PlantState> state_in(session, state_topic, quell::lockstep::Wake::kInBatches,
                                                          quell::dds::qos::Partition::kRobotBatched);
    quell::lockstep::TickOutput<quell_Acceleration> accel_out(session, accel_topic, quell_INPUT_ACCELERATION,
                                                              quell::lockstep::Send::kInBatches);
    return quell::serve_trials(session, [&](const quell_Trial& trial, uint32_t& tick) {
      quell::accel::Accelerometer sensor(params, quell::accel::Accelerometer::trial_seed(trial.seed, trial.robot),
                                         trial.dt_s);
      quell::enter_trial(session, trial, accel_out, state_in);
      for (; tick < trial.tick_count; ++tick) {
        const auto& s = state_in.await(tick);
        const auto y = sensor.measure(Eigen::Vector3d(s.a_WTip_W_m_s2[0], s.a_WTip_W_m_s2[1], s.a_WTip_W_m_s2[2]),
                                      s.link_angle_rad[0]);
        quell_Acceleration a{};
        a.robot = options.robot;
        a.trial = trial.number;
        a.tick = tick;
        a.time_s = s.time_s;
        for (int i = 0; i < 3; ++i) a.specific_force_S_m_s2[i] = y[i];
        accel_out.write(a);
      }
      session.report(quell_STATUS_DONE, trial.number, state_in.drop_note(), tick, state_in.dropped());
    });
  });
}
