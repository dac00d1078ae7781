// Writes bad samples into a running launch, as a broken or hostile participant on its domain
// would (issue #7, "topic data from outside"):
//   topic_injector --domain D [--robot R] --what acceleration|trial|stuck-reader|watch [--trial T]
//                  [--after-tick N] [--kill PID]
// acceleration: once the launch's Acceleration passes tick N, Acceleration samples that are
//   NaN, huge, out of time, stale, of another trial, beyond the trial and of another robot;
// trial: once past tick N, the next Trial with A1 = 1.7 (outside [0.5, 1]);
// stuck-reader: once past tick N, a keep-all PlantState reader with an 8-sample history that
//   never takes (a tool that stopped), in the default partition, as "stuck-tool", for 10 s;
// watch: once trial T (or a later one) is past tick N, sends SIGKILL to --kill's PID (the
//   test's chosen victim, at once, with no test-side polling in between) and says which trial
//   and tick it saw and its steady clock at the kill.
// Prints what it wrote and exits 0; 1 when it saw no Acceleration that far (--wait-s, 60 s)
// or DDS refused it an entity (DDS Security: no credentials, no permission).
#include <signal.h>
#include <CLI/CLI.hpp>

#include <chrono>
#include <iostream>
#include <limits>
#include <optional>
#include <thread>

#include "quell/dds/error.hpp"
#include "quell/dds/qos.hpp"
#include "quell/dds/waitset.hpp"
#include "quell/lockstep/session.hpp"

namespace {

using namespace std::chrono_literals;

struct Options {
  uint32_t domain = 0;
  uint32_t robot = 0;
  std::string what;
  uint32_t after_tick = 200;
  uint32_t trial = 0;  // the first trial to look at
  pid_t kill_pid = 0;
  int wait_s = 60;
};

// The (trial, tick) of the launch's newest Acceleration sample for the robot once past
// --after-tick of trial --trial or a later one, within --wait-s; nullopt (said on stderr) when the launch got not that
// far.
std::optional<std::pair<uint32_t, uint32_t>> await_start(quell::dds::Participant& participant,
                                                         const quell::dds::Topic<quell_Acceleration>& topic,
                                                         const Options& o) {
  // Keep-last, so that this watcher never holds the lockstep back.
  quell::dds::Qos qos = quell::dds::qos::for_reader(quell::dds::qos::lockstep_stream());
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, 8);
  quell::dds::Reader<quell_Acceleration> reader(participant, topic, qos);
  quell::dds::WaitSet waitset(participant);
  quell::dds::Entity condition(dds_create_readcondition(reader.handle(), DDS_ANY_STATE));
  waitset.attach(condition.handle(), 1);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(o.wait_s);
  std::optional<std::pair<uint32_t, uint32_t>> seen;
  while (!seen && std::chrono::steady_clock::now() < deadline) {
    waitset.wait_until(std::chrono::steady_clock::now() + 50ms);
    reader.take_each([&](const quell_Acceleration& a, const dds_sample_info_t& info) {
      if (info.valid_data && a.robot == o.robot && a.trial >= o.trial && a.tick >= o.after_tick)
        seen = {a.trial, a.tick};
    });
  }
  waitset.detach(condition.handle());
  if (!seen) {
    std::cerr << "topic_injector: saw no Acceleration past tick " << o.after_tick << " within " << o.wait_s << " s"
              << std::endl;
  }
  return seen;
}

int inject_acceleration(const Options& o, quell::dds::Participant& participant) {
  quell::dds::Topic<quell_Acceleration> topic(participant);
  quell::dds::Writer<quell_Acceleration> writer(
      participant, topic, quell::dds::qos::lockstep_writer(o.robot).identity("injector", o.robot));
  const auto at = await_start(participant, topic, o);
  if (!at) return 1;
  const auto [trial, tick] = *at;
  auto sample = [&](uint32_t robot, uint32_t tr, uint32_t t, double time_s, double f) {
    quell_Acceleration a{};
    a.robot = robot;
    a.trial = tr;
    a.tick = t;
    a.time_s = time_s;
    a.specific_force_S_m_s2[0] = f;
    a.specific_force_S_m_s2[2] = 9.81;
    writer.write(a);
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const uint32_t ahead = tick + 20;                // a tick the learner has not reached yet
  sample(o.robot, trial, ahead, 1.0, nan);         // invalid: not finite
  sample(o.robot, trial, ahead, 1.0, 1e9);         // invalid: beyond any accelerometer
  sample(o.robot, trial, ahead, -5.0, 0.0);        // invalid: before time began
  sample(o.robot, trial, 1, 0.001, 0.0);           // stale
  sample(o.robot, trial + 1000, ahead, 1.0, 0.0);  // another trial
  sample(o.robot, trial, 4000000000u, 1.0, 0.0);   // beyond the trial
  sample(o.robot + 1, trial, ahead, 1.0, 0.0);     // another robot
  std::cout << "topic_injector: wrote 7 bad Acceleration samples in trial " << trial << " at tick " << tick
            << std::endl;
  std::this_thread::sleep_for(500ms);  // delivered before the writer goes
  return 0;
}

int inject_trial(const Options& o, quell::dds::Participant& participant) {
  quell::dds::Topic<quell_Acceleration> accel_topic(participant);
  quell::dds::Topic<quell_Trial> trial_topic(participant);
  quell::dds::Reader<quell_Trial> trials(participant, trial_topic,
                                         quell::dds::qos::for_reader(quell::dds::qos::latched_state()));
  quell::dds::Writer<quell_Trial> writer(participant, trial_topic,
                                         quell::dds::qos::latched_state().identity("injector", o.robot));
  const auto at = await_start(participant, accel_topic, o);
  if (!at) return 1;
  // The learner's latched Trial may reach this reader later than the Acceleration stream did
  // (each endpoint is discovered on its own; on a loaded machine the Trial writer came last).
  std::optional<quell_Trial> current;
  const auto trial_deadline = std::chrono::steady_clock::now() + 5s;
  while (!current && std::chrono::steady_clock::now() < trial_deadline) {
    trials.take_each([&](const quell_Trial& t, const dds_sample_info_t& info) {
      if (info.valid_data && t.robot == o.robot) current = t;
    });
    if (!current) std::this_thread::sleep_for(5ms);
  }
  if (!current) {
    std::cerr << "topic_injector: saw Acceleration past tick " << o.after_tick << " but no Trial within 5 s"
              << std::endl;
    return 1;
  }
  quell_Trial bad = *current;
  // Far ahead: the learner may have published the next Trials meanwhile, and a number not
  // above a component's last one is ignored rather than checked.
  bad.number = current->number + 1000;
  bad.shaper[0].amplitude[0] = 1.7;
  bad.shaper[0].amplitude[1] = -0.7;
  bad.shaper[0].impulse_count = 2;
  bad.shaper[0].type = quell_SHAPER_LIST;
  bad.shaper[0].time_s[1] = 0.1;
  writer.write(bad);
  std::cout << "topic_injector: wrote Trial " << bad.number << " with A1 = 1.7 at tick " << at->second << std::endl;
  std::this_thread::sleep_for(1s);  // delivered before the writer goes
  return 0;
}

int watch(const Options& o, quell::dds::Participant& participant) {
  const quell::dds::Topic<quell_Acceleration> topic(participant);
  const auto at = await_start(participant, topic, o);
  if (!at) return 1;
  if (o.kill_pid > 0 && ::kill(o.kill_pid, SIGKILL) != 0) {
    std::cerr << "topic_injector: could not kill " << o.kill_pid << std::endl;
    return 1;
  }
  // The steady clock is CLOCK_MONOTONIC, one for the machine: the test times from the kill.
  const auto at_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
  std::cout << "topic_injector: trial " << at->first << " at tick " << at->second;
  if (o.kill_pid > 0) std::cout << ": killed " << o.kill_pid << " at " << at_ns << " ns";
  std::cout << std::endl;
  return 0;
}

constexpr auto kStuckFor = 10s;  // the plant's writer is held back 2 s, then the launch ends

int hold_a_stuck_reader(const Options& o, quell::dds::Participant& participant) {
  quell::dds::Topic<quell_Acceleration> accel_topic(participant);
  quell::dds::Topic<quell_PlantState> state_topic(participant);
  const auto at = await_start(participant, accel_topic, o);
  if (!at) return 1;
  // No other reader from here: once the full reader holds this process's receive thread, every
  // reader of it stops acknowledging, and another one would hold other writers back too.
  quell::dds::Qos qos = quell::dds::qos::for_reader(quell::dds::qos::lockstep_stream());
  dds_qset_resource_limits(qos.get(), 8, 1, 8);
  qos.identity("stuck-tool", o.robot);
  const quell::dds::Reader<quell_PlantState> stuck(participant, state_topic, qos);
  std::cout << "topic_injector: holding a PlantState reader that never takes from tick " << at->second << std::endl;
  std::this_thread::sleep_for(kStuckFor);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Writes bad samples into a running Quell launch (a test tool)"};
  Options o;
  app.add_option("--domain", o.domain)->required();
  app.add_option("--robot", o.robot);
  app.add_option("--what", o.what)
      ->required()
      ->check(CLI::IsMember({"acceleration", "trial", "stuck-reader", "watch"}));
  app.add_option("--after-tick", o.after_tick);
  app.add_option("--trial", o.trial, "the first trial whose ticks count");
  app.add_option("--kill", o.kill_pid, "watch: the process to SIGKILL once there")->check(CLI::PositiveNumber);
  app.add_option("--wait-s", o.wait_s, "how long to wait for the launch's Acceleration [s]");
  CLI11_PARSE(app, argc, argv);
  try {
    quell::dds::Participant participant(o.domain, "injector");
    if (o.what == "stuck-reader") return hold_a_stuck_reader(o, participant);
    if (o.what == "watch") return watch(o, participant);
    return o.what == "trial" ? inject_trial(o, participant) : inject_acceleration(o, participant);
  } catch (const std::exception& e) {
    std::cerr << "topic_injector: " << e.what() << std::endl;
    return 1;
  }
}
