// quell-shaper: the reference trajectory, shaped, as a DDS process. For TVIST, JointCommand(0)
// at the start, then JointCommand(n) once PlantState(n−1) has arrived (eq. 21 reads its angles):
// one tick ahead of the servo, off the plant-servo critical path. Other shapers' commands need
// no state: they run two batches of ticks ahead (kWakeBatch), paced by PlantState's batched
// copy, and send a batch at a time.
#include <optional>

#include "quell/dds/error.hpp"
#include "quell/lockstep/tick_io.hpp"
#include "quell/node.hpp"
#include "quell/plant/config.hpp"
#include "quell/servo/config.hpp"
#include "quell/shaper/trial_shaper.hpp"

int main(int argc, char** argv) {
  CLI::App app{"quell-shaper: trajectories and input shapers (none, ZV...3-hump EI, IST, TVIST, LIST), on DDS"};
  quell::NodeOptions options;
  quell::add_node_options(app, options);
  std::string plant_config;
  app.add_option("--plant-config", plant_config, "the robot model of TVIST's frequency map (deploy/plant.toml)");
  std::string servo_config;
  app.add_option("--servo-config", servo_config, "the servo gains of TVIST's frequency map (deploy/servo.toml)");
  return quell::run_node("shaper", app, argc, argv, [&] {
    const quell::plant::PlantConfig plant = quell::plant::load_plant_config(plant_config);
    const quell::servo::ServoParams gains = quell::servo::load_servo_config(servo_config);
    quell::dds::Participant participant(options.domain, "shaper");
    quell::lockstep::Session session(participant,
                                     quell::session_params(options, "shaper", quell_INPUT_PLANT_STATE_BATCHED));
    quell::dds::Topic<quell_PlantState> state_topic(participant);
    quell::dds::Topic<quell_JointCommand> command_topic(participant);
    // Every trial takes PlantState's batched copy (qos.hpp), a batch of ticks per datagram.
    quell::lockstep::TickInput<quell_PlantState> batched_in(session, state_topic, quell::lockstep::Wake::kInBatches,
                                                            quell::dds::qos::Partition::kRobotBatched);
    // Only a TVIST trial reads the primary stream, each tick at once: its reader exists for
    // such trials alone, so that other trials are not sent a datagram per tick.
    std::optional<quell::lockstep::TickInput<quell_PlantState>> state_in;
    quell::lockstep::TickOutput<quell_JointCommand> command_out(session, command_topic, quell_INPUT_JOINT_COMMAND,
                                                                quell::lockstep::Send::kInBatches);
    return quell::serve_trials(session, [&](const quell_Trial& trial, uint32_t& tick) {
      quell::shaper::TrialShaper shaper(trial, plant.robot, gains);
      // TVIST's command n needs PlantState(n−1): one tick ahead, woken by every state, each
      // command sent at once. Any other command is a function of the Trial alone; the states
      // only pace the shaper, which wakes once per batch of states and sends a batch of
      // commands as one datagram. It runs two batches ahead, so that the servo never waits
      // for a batch: commands n..n+31 leave some 32 ticks before the servo needs tick n.
      const bool tvist = shaper.time_varying();
      if (tvist && !state_in) state_in.emplace(session, state_topic);
      if (!tvist) state_in.reset();
      session.set_inputs(quell_INPUT_PLANT_STATE_BATCHED | (tvist ? quell_INPUT_PLANT_STATE : 0U));
      command_out.set_send(tvist ? quell::lockstep::Send::kEveryTick : quell::lockstep::Send::kInBatches);
      if (tvist) {
        quell::enter_trial(session, trial, command_out, batched_in, *state_in);
        batched_in.pause_wakes();  // taken at the end
      } else {
        quell::enter_trial(session, trial, command_out, batched_in);
      }
      const uint32_t lead = tvist ? 1 : 2 * quell::lockstep::kWakeBatch;
      std::optional<Eigen::Vector3d> previous;  // TVIST: PlantState(tick−1)'s link angles
      uint32_t paced = 0;                       // states taken: ticks 0 .. paced−1
      for (; tick < trial.tick_count; ++tick) {
        if (tick >= lead) {
          if (tvist) {
            const auto& s = state_in->await(paced++);
            previous = Eigen::Vector3d(s.link_angle_rad[0], s.link_angle_rad[1], s.link_angle_rad[2]);
          } else {
            batched_in.await(paced++);
          }
        }
        const quell::shaper::JointSample r = shaper.command(tick, previous);
        quell_JointCommand c{};
        c.robot = options.robot;
        c.trial = trial.number;
        c.tick = tick;
        for (int i = 0; i < 3; ++i) {
          c.position_rad[i] = r.position_rad[i];
          c.velocity_rad_s[i] = r.velocity_rad_s[i];
          c.acceleration_rad_s2[i] = r.acceleration_rad_s2[i];
        }
        command_out.write(c);
      }
      // The last states too, of every stream read: nothing left over for the next trial.
      if (tvist) {
        while (paced < trial.tick_count) state_in->await(paced++);
        paced = 0;
      }
      while (paced < trial.tick_count) batched_in.await(paced++);
      quell_DropCounts dropped = batched_in.dropped();
      std::string note = batched_in.drop_note();
      if (tvist) {
        quell::lockstep::accumulate(dropped, state_in->dropped());
        note = quell::lockstep::join_drop_notes(note, state_in->drop_note());
      }
      session.report(quell_STATUS_DONE, trial.number, note, tick, dropped);
    });
  });
}
