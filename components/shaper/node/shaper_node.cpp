// quell-shaper: the reference trajectory, shaped, as a DDS process. For TVIST, JointCommand(0)
// at the start, then JointCommand(n) once PlantState(n−1) has arrived (eq. 21 reads its
// angles), in that reader's listener: one tick ahead of the servo, off the plant-servo critical
// path. Other shapers' commands need no state: they run two batches of ticks ahead
// (kWakeBatch), paced by PlantState's batched copy, and send a batch at a time.
#include <optional>

#include "quell/dds/error.hpp"
#include "quell/lockstep/on_arrival.hpp"
#include "quell/lockstep/tick_io.hpp"
#include "quell/node.hpp"
#include "quell/plant/config.hpp"
#include "quell/servo/config.hpp"
#include "trial_shaper.hpp"

namespace {

quell_JointCommand to_message(const quell::motion::JointSample& r, uint32_t robot, uint32_t trial, uint32_t tick) {
  quell_JointCommand c{};
  c.robot = robot;
  c.trial = trial;
  c.tick = tick;
  for (int i = 0; i < 3; ++i) {
    c.position_rad[i] = r.position_rad[i];
    c.velocity_rad_s[i] = r.velocity_rad_s[i];
    c.acceleration_rad_s2[i] = r.acceleration_rad_s2[i];
  }
  return c;
}

// A TVIST trial's commands, each computed in the PlantState reader's data-available listener
// (lockstep::TicksOnArrival) as state n − 1 arrives, and written there at once: no hand-over to
// the node's thread, which the servo would wait for. A command that its readers hold back goes
// to the node's thread (WriteFrom::kListener).
class TvistCommands {
 public:
  TvistCommands(quell::lockstep::TicksOnArrival& on_arrival, quell::lockstep::TickInput<quell_PlantState>& states,
                const quell::lockstep::TickOutput<quell_JointCommand>& commands, quell::shaper::TrialShaper& shaper,
                uint32_t robot, uint32_t trial)
      : on_arrival_(on_arrival), states_(states), commands_(commands), shaper_(shaper), robot_(robot), trial_(trial) {}

  // Counts states taken: the trial is done when every state is.
  quell::lockstep::TicksOnArrival::Trial trial(uint32_t tick_count) {
    return {tick_count, [this, tick_count] { return advance(tick_count); },
            [this] { return held_back_.write_to(commands_); }, [this](uint32_t n) { return states_.timeout_for(n); },
            [this](uint32_t n) { return states_.timeout_message(n); }};
  }

 private:
  uint32_t advance(uint32_t tick_count) {
    while (taken_ < tick_count && !held_back_.holding()) {
      const quell_PlantState* s = states_.try_take(taken_);
      if (s == nullptr) break;
      const Eigen::Vector3d previous(s->link_angle_rad[0], s->link_angle_rad[1], s->link_angle_rad[2]);
      const uint32_t tick = ++taken_;
      if (tick >= tick_count) break;  // the last state: no command after it
      const quell_JointCommand c = to_message(shaper_.command(tick, previous), robot_, trial_, tick);
      if (!commands_.try_write(c)) {
        held_back_.hold(c);  // for the node's thread; the next state cannot come before the servo has it
        on_arrival_.wake();
      }
    }
    return taken_;
  }

  quell::lockstep::TicksOnArrival& on_arrival_;
  quell::lockstep::TickInput<quell_PlantState>& states_;
  const quell::lockstep::TickOutput<quell_JointCommand>& commands_;
  quell::shaper::TrialShaper& shaper_;
  uint32_t robot_, trial_;
  uint32_t taken_ = 0;
  quell::lockstep::HeldBack<quell_JointCommand> held_back_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"quell-shaper: trajectories and input shapers (none, ZV...3-hump EI, IST, TVIST, LIST, MLIST), on DDS"};
  quell::NodeOptions options;
  quell::add_node_options(app, options);
  std::string plant_config;
  app.add_option("--plant-config", plant_config, "the robot model of TVIST's frequency map (deploy/plant.toml)");
  std::string servo_config;
  app.add_option("--servo-config", servo_config, "the servo gains of TVIST's frequency map (deploy/servo.toml)");
  return quell::run_node("shaper", app, argc, argv, [&] {
    const quell::plant::PlantConfig plant = quell::plant::load_plant_config(plant_config);
    const quell::servo::ServoParams gains = quell::servo::load_servo_config(servo_config);
    quell::NodeSession node(options, "shaper", quell_INPUT_PLANT_STATE_BATCHED);
    auto& participant = node.participant;
    auto& session = node.session;
    quell::dds::Topic<quell_PlantState> state_topic(participant);
    quell::dds::Topic<quell_JointCommand> command_topic(participant);
    // Every trial takes PlantState's batched copy (qos.hpp), a batch of ticks per datagram.
    quell::lockstep::TickInput<quell_PlantState> batched_in(session, state_topic, quell::lockstep::Wake::kInBatches,
                                                            quell::dds::qos::Partition::kRobotBatched);
    // Only a TVIST trial reads the primary stream, each tick at once: its reader exists for
    // such trials alone, so that other trials are not sent a datagram per tick.
    std::optional<quell::lockstep::TickInput<quell_PlantState>> state_in;
    quell::lockstep::TickOutput<quell_JointCommand> command_out(
        session, command_topic, quell_INPUT_JOINT_COMMAND, quell::lockstep::Send::kInBatches,
        quell::dds::qos::Partition::kRobot, quell::lockstep::WriteFrom::kListener);
    return quell::serve_trials(session, [&](const quell_Trial& trial, uint32_t& tick) {
      quell::shaper::TrialShaper shaper(trial, plant.robot, gains);
      // TVIST's command n needs PlantState(n−1): one tick ahead, computed as each state
      // arrives (TvistCommands), each command sent at once. Any other command is a function of
      // the Trial alone; the states only pace the shaper, which wakes once per batch of states
      // and sends a batch of commands as one datagram. It runs two batches ahead, so that the
      // servo never waits for a batch: commands n..n+31 leave some 32 ticks before the servo
      // needs tick n.
      const bool tvist = shaper.time_varying();
      if (tvist && !state_in) state_in.emplace(session, state_topic);
      if (!tvist) state_in.reset();
      session.set_inputs(quell_INPUT_PLANT_STATE_BATCHED | (tvist ? quell_INPUT_PLANT_STATE : 0U));
      command_out.set_send(tvist ? quell::lockstep::Send::kEveryTick : quell::lockstep::Send::kInBatches);
      uint32_t paced = 0;  // states of the batched copy taken: ticks 0 .. paced−1
      if (tvist) {
        quell::enter_trial(session, trial, command_out, batched_in, *state_in);
        batched_in.pause_wakes();  // taken at the end
        state_in->pause_wakes();   // taken in the listener
        command_out.write(to_message(shaper.command(0, std::nullopt), options.robot, trial.number, 0));
        quell::lockstep::TicksOnArrival on_arrival({state_in->reader().handle()});
        TvistCommands commands(on_arrival, *state_in, command_out, shaper, options.robot, trial.number);
        const auto ticks_of_trial = commands.trial(trial.tick_count);
        on_arrival.run(session, ticks_of_trial, tick);  // tick: the states taken
      } else {
        quell::enter_trial(session, trial, command_out, batched_in);
        const uint32_t lead = 2 * quell::lockstep::kWakeBatch;
        for (; tick < trial.tick_count; ++tick) {
          if (tick >= lead) batched_in.await(paced++);
          command_out.write(to_message(shaper.command(tick, std::nullopt), options.robot, trial.number, tick));
        }
      }
      // The batched copy's last states too (a TVIST trial's all): nothing left for the next trial.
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
