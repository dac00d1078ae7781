// A process of the lockstep tests: one role of a distributed ping-pong over the real Quell
// topics and handshake (PlantState ⇄ JointTorque, Trial, Status). See pingpong_model.hpp.
//
//   lockstep_peer coordinator --domain D --trials K --ticks N --components plant,servo
//   lockstep_peer plant|servo --domain D [--jitter SEED] [--duplicate-every M] [--misstamp-tick T]
//   lockstep_peer injector --domain D        (writes bad JointTorque samples mid-run)
//   lockstep_peer monitor --domain D --name NAME --wake batches|every
//                                            (reads PlantState off the critical path; DONE text:
//                                             digest of the states, then "waits N")
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <thread>

#include "pingpong_model.hpp"
#include "quell/dds/error.hpp"
#include "quell/dds/waitset.hpp"
#include "quell/lockstep/session.hpp"
#include "quell/lockstep/tick_io.hpp"
#include "quell/lockstep/validate.hpp"
#include "quell/node.hpp"

namespace {

using namespace std::chrono_literals;
using quell::lockstep::Session;

struct Options {
  std::string role;
  uint32_t domain = 0;
  uint32_t robot = 0;
  uint32_t trials = 1;
  uint32_t ticks = 1000;
  uint64_t seed = 1;
  std::string components = "plant,servo";
  uint64_t jitter = 0;
  uint32_t duplicate_every = 0;
  int64_t misstamp_tick = -1;
  int ready_timeout_ms = 20000;
  std::string name = "monitor";
  std::string wake = "every";
};

void log_line(const std::string& text) { std::cout << text << std::endl; }

int run_coordinator(const Options& o) {
  quell::dds::Participant participant(o.domain, "coordinator");
  Session session(participant, {.robot = o.robot,
                                .component = "coordinator",
                                .coordinator = "coordinator",
                                .ready_timeout = std::chrono::milliseconds(o.ready_timeout_ms)});
  quell::lockstep::TrialPublisher trials(participant);
  const auto components = quell::lockstep::split(o.components);
  uint32_t k = 0;
  try {
    for (; k < o.trials; ++k) {
      quell_Trial trial = quell::lockstep::hold_trial(o.robot, k, o.ticks, 1e-3);
      trial.seed = o.seed + k;
      trials.publish(trial);
      session.await_all(quell_STATUS_READY, k, components, std::chrono::milliseconds(o.ready_timeout_ms));
      session.report(quell_STATUS_RUNNING, k, quell::lockstep::join(components));
      log_line("trial " + std::to_string(k) + " started");
      session.await_all(quell_STATUS_DONE, k, components, 600s);
      for (const auto& name : components) {
        const auto* peer = session.peers().find(name);
        log_line("trial " + std::to_string(k) + " " + name + " " + peer->text + " ticks " +
                 std::to_string(peer->ticks_done) + " dropped " + quell::lockstep::drop_text(peer->dropped));
      }
    }
    session.report(quell_STATUS_FINISHED, k ? k - 1 : 0);
    return 0;
  } catch (const quell::dds::LockstepError& e) {
    session.report(quell_STATUS_ERROR, k, e.what());
    std::cerr << "coordinator: " << e.what() << std::endl;
    return 1;
  }
}

// The servo half sleeps now and then, as a loaded machine would.
struct Jitter {
  explicit Jitter(uint64_t seed) : enabled(seed != 0), rng(seed) {}
  void maybe_sleep() {
    if (!enabled) return;
    const double p = uniform(rng);
    if (p < 0.005) {
      std::this_thread::sleep_for(std::chrono::microseconds(static_cast<int>(3000 * uniform(rng))));
    } else if (p < 0.05) {
      std::this_thread::sleep_for(std::chrono::microseconds(static_cast<int>(100 * uniform(rng))));
    }
  }
  bool enabled;
  std::mt19937_64 rng;
  std::uniform_real_distribution<double> uniform{0.0, 1.0};
};

int run_half(const Options& o) {
  const bool is_plant = o.role == "plant";
  quell::dds::Participant participant(o.domain, o.role);
  Session session(participant,
                  {.robot = o.robot,
                   .component = o.role,
                   .coordinator = "coordinator",
                   .inputs = is_plant ? uint32_t{quell_INPUT_JOINT_TORQUE} : uint32_t{quell_INPUT_PLANT_STATE},
                   .ready_timeout = std::chrono::milliseconds(o.ready_timeout_ms)});
  quell::dds::Topic<quell_PlantState> state_topic(participant);
  quell::dds::Topic<quell_JointTorque> torque_topic(participant);
  std::optional<quell::lockstep::TickInput<quell_JointTorque>> torque_in;
  std::optional<quell::lockstep::TickOutput<quell_PlantState>> state_out;
  std::optional<quell::lockstep::TickInput<quell_PlantState>> state_in;
  std::optional<quell::lockstep::TickOutput<quell_JointTorque>> torque_out;
  if (is_plant) {
    torque_in.emplace(session, torque_topic);
    state_out.emplace(session, state_topic, quell_INPUT_PLANT_STATE);
  } else {
    state_in.emplace(session, state_topic);
    torque_out.emplace(session, torque_topic, quell_INPUT_JOINT_TORQUE);
  }
  Jitter jitter(o.jitter);
  // The nodes' own loop (quell/node.hpp): what ends a trial early is reported as ERROR, naming
  // the tick; the peer then exits 1 (130 when a signal stopped it).
  return quell::serve_trials(session, [&](const quell_Trial& trial, uint32_t& tick) {
    if (is_plant) {
      quell::enter_trial(session, trial, *state_out, *torque_in);
    } else {
      quell::enter_trial(session, trial, *torque_out, *state_in);
    }
    log_line(o.role + ": trial " + std::to_string(trial.number) + " started");
    quell::Sha256 digest;
    auto state = quell::test::pingpong_initial(trial.seed);
    for (; !is_plant && tick < trial.tick_count; ++tick) {
      const uint32_t n = tick;
      const auto& in = state_in->await(n);
      jitter.maybe_sleep();
      quell_JointTorque out{};
      out.robot = o.robot;
      out.trial = trial.number;
      out.tick = static_cast<int64_t>(n) == o.misstamp_tick ? n + 1 : n;
      quell::test::pingpong_servo(in.link_angle_rad, n, out.motor_torque_Nm);
      digest.update(in.link_angle_rad);
      digest.update(out.motor_torque_Nm);
      torque_out->write(out);
      if (o.duplicate_every != 0 && n % o.duplicate_every == 0) torque_out->write(out);
    }
    for (; is_plant && tick < trial.tick_count; ++tick) {
      quell_PlantState out{};
      out.robot = o.robot;
      out.trial = trial.number;
      out.tick = static_cast<int64_t>(tick) == o.misstamp_tick ? tick + 1 : tick;
      out.time_s = tick * trial.dt_s;
      std::copy(std::begin(state.x), std::end(state.x), out.link_angle_rad);
      state_out->write(out);
      const auto& in = torque_in->await(tick);
      digest.update(state.x);
      digest.update(in.motor_torque_Nm);
      quell::test::pingpong_plant(state, in.motor_torque_Nm);
    }
    const auto& dropped = is_plant ? torque_in->dropped() : state_in->dropped();
    log_line(o.role + ": trial " + std::to_string(trial.number) + " dropped " + quell::lockstep::drop_text(dropped));
    session.report(quell_STATUS_DONE, trial.number, digest.hex(), tick, dropped);
  });
}

// A consumer of PlantState that nobody waits for, as the accelerometer is: digests every
// state's link angles and reports how often it blocked.
int run_monitor(const Options& o) {
  quell::dds::Participant participant(o.domain, o.name);
  Session session(participant, {.robot = o.robot,
                                .component = o.name,
                                .coordinator = "coordinator",
                                .inputs = uint32_t{quell_INPUT_PLANT_STATE},
                                .ready_timeout = std::chrono::milliseconds(o.ready_timeout_ms)});
  quell::dds::Topic<quell_PlantState> state_topic(participant);
  quell::lockstep::TickInput<quell_PlantState> state_in(
      session, state_topic,
      o.wake == "batches" ? quell::lockstep::Wake::kInBatches : quell::lockstep::Wake::kEverySample);
  try {
    // serve_trials reports what ends a trial as ERROR itself; the peer then exits 1.
    return quell::serve_trials(session, [&](const quell_Trial& trial, uint32_t& tick) {
      state_in.await_matched();
      state_in.start_trial(trial.number, trial.tick_count);
      session.report(quell_STATUS_READY, trial.number);
      session.await_start(trial.number);
      const uint64_t waits_before = state_in.waits();
      quell::Sha256 digest;
      for (; tick < trial.tick_count; ++tick) digest.update(state_in.await(tick).link_angle_rad);
      session.report(quell_STATUS_DONE, trial.number,
                     digest.hex() + " waits " + std::to_string(state_in.waits() - waits_before), tick,
                     state_in.dropped());
    });
  } catch (const quell::dds::LockstepError& e) {
    std::cerr << o.name << ": " << e.what() << std::endl;
    return 1;
  }
}

// Writes bad JointTorque samples for robot 0 once the run is past tick 200: 3 NaN (stamped
// in the future), 2 of another trial, 2 beyond the trial's length, 2 stale.
int run_injector(const Options& o) {
  quell::dds::Participant participant(o.domain, "injector");
  quell::dds::Topic<quell_PlantState> state_topic(participant);
  quell::dds::Topic<quell_JointTorque> torque_topic(participant);
  // A reader that is not drained holds every sample of the run: it goes as soon as it has
  // seen what it waits for.
  std::optional<quell::dds::Reader<quell_PlantState>> states;
  states.emplace(participant, state_topic, quell::dds::qos::lockstep_reader(0));
  quell::dds::Writer<quell_JointTorque> writer(participant, torque_topic, quell::dds::qos::lockstep_writer(0));
  quell::dds::WaitSet waitset(participant);
  std::optional<quell::dds::Entity> condition;
  condition.emplace(dds_create_readcondition(states->handle(), DDS_ANY_STATE));
  waitset.attach(condition->handle(), 1);
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  uint32_t seen = 0;
  uint32_t trial = 0;
  while (seen < 200) {
    if (std::chrono::steady_clock::now() > deadline) {
      std::cerr << "injector: the run never passed tick 200" << std::endl;
      return 1;
    }
    waitset.wait_until(std::chrono::steady_clock::now() + 100ms);
    states->take_each([&](const quell_PlantState& s, const dds_sample_info_t& info) {
      if (info.valid_data && s.tick > seen) {
        seen = s.tick;
        trial = s.trial;
      }
    });
  }
  waitset.detach(condition->handle());
  condition.reset();
  states.reset();
  auto sample = [&](uint32_t tr, uint32_t tick, double value) {
    quell_JointTorque t{};
    t.robot = o.robot;
    t.trial = tr;
    t.tick = tick;
    t.motor_torque_Nm[0] = t.motor_torque_Nm[1] = t.motor_torque_Nm[2] = value;
    writer.write(t);
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < 3; ++i) sample(trial, seen + 50 + i, nan);
  for (int i = 0; i < 2; ++i) sample(trial + 7, seen + 1, 0.1);
  for (int i = 0; i < 2; ++i) sample(trial, 4000000000u, 0.1);
  for (int i = 0; i < 2; ++i) sample(trial, 5, 0.1);
  log_line("injector: wrote 9 bad samples at tick " + std::to_string(seen));
  std::this_thread::sleep_for(500ms);  // let them be delivered before the writer goes
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  quell::dds::ShutdownGuard::install();
  CLI::App app{"Quell lockstep test peer"};
  Options o;
  app.add_option("role", o.role)
      ->required()
      ->check(CLI::IsMember({"coordinator", "plant", "servo", "injector", "monitor"}));
  app.add_option("--domain", o.domain)->required();
  app.add_option("--robot", o.robot);
  app.add_option("--trials", o.trials);
  app.add_option("--ticks", o.ticks);
  app.add_option("--seed", o.seed);
  app.add_option("--components", o.components);
  app.add_option("--jitter", o.jitter, "seed of random sleeps (0: none)");
  app.add_option("--duplicate-every", o.duplicate_every);
  app.add_option("--misstamp-tick", o.misstamp_tick);
  app.add_option("--ready-timeout-ms", o.ready_timeout_ms);
  app.add_option("--name", o.name, "the monitor's component name");
  app.add_option("--wake", o.wake, "how the monitor is woken")->check(CLI::IsMember({"batches", "every"}));
  CLI11_PARSE(app, argc, argv);
  try {
    if (o.role == "coordinator") return run_coordinator(o);
    if (o.role == "injector") return run_injector(o);
    if (o.role == "monitor") return run_monitor(o);
    return run_half(o);
  } catch (const quell::dds::ShutdownRequested& e) {
    std::cerr << o.role << ": " << e.what() << std::endl;
    return 130;
  } catch (const std::exception& e) {
    std::cerr << o.role << ": " << e.what() << std::endl;
    return 1;
  }
}
