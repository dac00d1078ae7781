// quell_fastdds_accel: an Eclipse Fast DDS program that plays Quell's accelerometer, as a
// real sensor's driver on another vendor's DDS would, in a launch started with
// `--external accel`. It follows the trial handshake of docs/architecture.md "The deterministic cycle
// handshake" (components/dds: Session, TickInput, TickOutput, enter_trial) on its own:
//
//   Trial k (latched) ──▶ PlantState reader matched to the plant ──▶ Status READY k
//   learner's Status RUNNING k, every component it lists reported k
//   ──▶ the Acceleration readers of every listed component whose Status.inputs has
//       INPUT_ACCELERATION (the learner) matched
//   ──▶ per tick n: PlantState(n) in, Acceleration(n) out ──▶ Status DONE k
//   learner's FINISHED ──▶ Status FINISHED, exit 0
//
// The sample is the accelerometer's model (components/accel/include/quell/accel/accelerometer.hpp) without its
// noise, bias and quantisation: the specific force at the tip in the sensor frame S, which
// turns with the swing axis:
//   f_W = a_WTip_W − g_W,  g_W = (0, 0, −9.80665 m/s²),  f_S = R_z(θ1)ᵀ f_W.
// Exit 0 after the learner's FINISHED, 1 on a failure (reported as Status ERROR first, naming
// the tick), 2 on a bad command line, 130 on SIGINT/SIGTERM.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstring>
#include <iostream>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "AccelerationPubSubTypes.h"
#include "PlantStatePubSubTypes.h"
#include "StatusPubSubTypes.h"
#include "TrialPubSubTypes.h"
#include "fastdds_peer.hpp"
#include "quell/identity_tag.hpp"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
namespace qf = quell::fastdds;
namespace fdds = eprosima::fastdds::dds;

constexpr const char* kProgram = "quell_fastdds_accel";
constexpr const char* kComponent = "accel";
constexpr double kStandardGravity = 9.80665;  // [m/s²], as components/accel

struct Stopped : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Options {
  uint32_t domain = 0;
  uint32_t robot = 0;
  uint32_t participant_id = 100;
  std::string coordinator = "learner";
  int stall_timeout_ms = 1000;
  int ready_timeout_ms = 60000;
};

// What the Status topic says of one peer of our robot.
struct PeerStatus {
  uint32_t trial = 0;
  quell::StatusState state = quell::STATUS_READY;
  uint32_t inputs = 0;
  std::string text;
};

bool finite(const std::array<double, 3>& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

bool valid(quell::PlantState& s) {
  return std::isfinite(s.time_s()) && finite(s.motor_angle_rad()) && finite(s.motor_rate_rad_s()) &&
         finite(s.link_angle_rad()) && finite(s.link_rate_rad_s()) && finite(s.link_accel_rad_s2()) &&
         finite(s.p_WTip_W_m()) && finite(s.a_WTip_W_m_s2());
}

// f_S = R_z(θ1)ᵀ (a_WTip_W − g_W), as quell::accel::Accelerometer::measure without noise.
std::array<double, 3> specific_force_S(const std::array<double, 3>& a_WTip_W, double theta1_rad) {
  const double fx = a_WTip_W[0], fy = a_WTip_W[1], fz = a_WTip_W[2] + kStandardGravity;
  const double c = std::cos(theta1_rad), s = std::sin(theta1_rad);
  return {c * fx + s * fy, -s * fx + c * fy, fz};
}

class Accel {
 public:
  explicit Accel(const Options& o)
      : o_(o),
        me_{kComponent, o.robot},
        peer_(o.domain, kComponent, o.participant_id),
        trial_topic_(peer_.topic("Trial", new quell::TrialPubSubType())),
        status_topic_(peer_.topic("Status", new quell::StatusPubSubType())),
        state_topic_(peer_.topic("PlantState", new quell::PlantStatePubSubType())),
        accel_topic_(peer_.topic("Acceleration", new quell::AccelerationPubSubType())),
        status_writer_(peer_.writer(status_topic_, qf::latched_writer_qos(me_, lease()))),
        status_reader_(peer_.reader(status_topic_, qf::latched_reader_qos(me_))),
        trial_reader_(peer_.reader(trial_topic_, qf::latched_reader_qos(me_))),
        state_reader_(peer_.reader(state_topic_, qf::stream_reader_qos(me_))),
        accel_writer_(peer_.stream_writer(accel_topic_, qf::stream_writer_qos(me_, lease()), o_.robot)) {}

  // The component's life: every Trial until the coordinator's FINISHED.
  int run() {
    uint32_t trial_number = 0;
    uint32_t tick = 0;
    try {
      while (auto trial = await_trial()) {
        trial_number = trial->number();
        tick = 0;
        run_trial(*trial, tick);
      }
      report(quell::STATUS_FINISHED, trial_number);
      flush_status();
      std::cout << kProgram << ": " << o_.coordinator << " finished; done" << std::endl;
      return 0;
    } catch (const std::exception& e) {
      report(quell::STATUS_ERROR, trial_number, "tick " + std::to_string(tick) + ": " + e.what());
      flush_status();
      std::cerr << kProgram << ": trial " << trial_number << " tick " << tick << ": " << e.what() << std::endl;
      return dynamic_cast<const Stopped*>(&e) != nullptr ? 130 : 1;
    }
  }

 private:
  // Quell's nodes' liveliness lease for a stall timeout (components/dds/src/node.cpp).
  [[nodiscard]] std::chrono::milliseconds lease() const {
    return std::chrono::milliseconds(o_.stall_timeout_ms * 2 / 5);
  }

  void report(quell::StatusState state, uint32_t trial, const std::string& text = {}, uint32_t ticks_done = 0) {
    quell::Status s;
    s.robot(o_.robot);
    s.component(kComponent);
    s.trial(trial);
    s.state(state);
    s.inputs(quell::INPUT_PLANT_STATE);
    s.ticks_done(ticks_done);
    s.dropped(dropped_);
    s.text(text.substr(0, 255));
    last_status_ = s;  // before the write: a failed one is what the restatement retries
    last_status_at_ = Clock::now();
    if (!status_writer_->write(&s)) throw std::runtime_error("Fast DDS: writing Status failed");
  }

  // As Quell's Session does: the last Status again every half lease, for a Cyclone peer to
  // revive our writer after its lease ran out in a pause (Cyclone revives on data only).
  void restate_status() {
    if (!last_status_ || Clock::now() - last_status_at_ < lease() / 2) return;
    (void)status_writer_->write(&*last_status_);  // only speeds a revival up: a failure is report()'s to meet
    last_status_at_ = Clock::now();
  }

  // Our last Status reaches every reader before this process leaves.
  void flush_status() { status_writer_->wait_for_acknowledgments(qf::duration(1s)); }

  // Reads the Status topic; a peer's ERROR ends our trial too, naming it.
  void service() {
    if (const int s = qf::stop_requested(); s != 0) throw Stopped(std::string("stopped by ") + strsignal(s));
    restate_status();
    quell::Status s;
    fdds::SampleInfo info;
    while (status_reader_->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || s.robot() != o_.robot || s.component().to_string() == kComponent) continue;
      peers_[s.component().to_string()] = PeerStatus{s.trial(), s.state(), s.inputs(), s.text().to_string()};
      if (s.state() == quell::STATUS_ERROR) {
        throw std::runtime_error(s.component().to_string() + " failed in trial " + std::to_string(s.trial()) + ": " +
                                 s.text().to_string());
      }
    }
  }

  const PeerStatus* find(const std::string& name) const {
    const auto it = peers_.find(name);
    return it == peers_.end() ? nullptr : &it->second;
  }

  // Polls `done()` (servicing Status) until it holds; throws `what()` after the ready timeout.
  template <class Done, class What>
  void await(Done&& done, What&& what) {
    const auto deadline = Clock::now() + std::chrono::milliseconds(o_.ready_timeout_ms);
    for (;;) {
      service();
      if (done()) return;
      if (Clock::now() >= deadline) throw std::runtime_error(what());
      status_reader_->wait_for_unread_message(qf::duration(5ms));
    }
  }

  // The next Trial for our robot, or nullopt once the coordinator has FINISHED.
  std::optional<quell::Trial> await_trial() {
    std::optional<quell::Trial> next;
    await(
        [&] {
          quell::Trial t;
          fdds::SampleInfo info;
          while (trial_reader_->take_next_sample(&t, &info) == ReturnCode_t::RETCODE_OK) {
            if (info.valid_data && t.robot() == o_.robot && (!last_trial_ || t.number() > *last_trial_)) next = t;
          }
          const auto* coordinator = find(o_.coordinator);
          return next || (coordinator != nullptr && coordinator->state == quell::STATUS_FINISHED);
        },
        [&] { return "no Trial for robot " + std::to_string(o_.robot) + " from " + o_.coordinator + " in time"; });
    if (next) last_trial_ = next->number();
    return next;
  }

  // `component` of our robot is among `ids`.
  bool matched(const std::vector<qf::Identity>& ids, const std::string& component) const {
    for (const auto& id : ids) {
      if (id.component == component && id.robot == o_.robot) return true;
    }
    return false;
  }

  void enter_trial(const quell::Trial& trial) {
    const uint32_t k = trial.number();
    // Our input matched before READY (a writer of our robot, or a tool's without a tag): it
    // writes tick 0 only after RUNNING, which needs our READY.
    await(
        [&] {
          for (const auto& id : peer_.matched(state_reader_)) {
            if (id.robot == o_.robot || id.component.empty()) return true;
          }
          return false;
        },
        [&] { return "no PlantState writer of robot " + std::to_string(o_.robot) + " matched"; });
    dropped_ = quell::DropCounts();
    report(quell::STATUS_READY, k);
    std::vector<std::string> listed;
    await(
        [&] {
          const auto* c = find(o_.coordinator);
          if (c == nullptr || c->trial != k) return false;
          if (c->state == quell::STATUS_FINISHED)
            throw std::runtime_error(o_.coordinator + " finished before trial " + std::to_string(k));
          if (c->state != quell::STATUS_RUNNING) return false;
          listed = quell::split_names(c->text);
          for (const auto& name : listed) {
            const auto* p = find(name);
            if (name != kComponent && (p == nullptr || p->trial != k)) return false;
          }
          return true;
        },
        [&] { return "trial " + std::to_string(k) + " was not started by " + o_.coordinator; });
    // Our output's readers matched: volatile samples written before would be lost to them.
    listed.push_back(o_.coordinator);
    std::vector<std::string> readers;
    for (const auto& name : listed) {
      const auto* p = find(name);
      if (p != nullptr && (p->inputs & quell::INPUT_ACCELERATION) != 0) readers.push_back(name);
    }
    await(
        [&] {
          const auto ids = peer_.matched(accel_writer_);
          for (const auto& name : readers) {
            if (!matched(ids, name)) return false;
          }
          return true;
        },
        [&] { return "Acceleration readers did not match in time"; });
  }

  void run_trial(const quell::Trial& trial, uint32_t& tick) {
    const uint32_t k = trial.number();
    enter_trial(trial);
    std::cout << kProgram << ": trial " << k << " (" << trial.mode().to_string() << ", " << trial.tick_count()
              << " ticks) started" << std::endl;
    quell::PlantState s;
    fdds::SampleInfo info;
    while (tick < trial.tick_count()) {
      const auto deadline =
          Clock::now() + std::chrono::milliseconds(tick == 0 ? o_.ready_timeout_ms : o_.stall_timeout_ms);
      bool accepted = false;
      while (!accepted) {
        if (state_reader_->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
          if (info.valid_data) accepted = classify(s, k, trial.tick_count(), tick);
          continue;
        }
        service();
        if (Clock::now() >= deadline) {
          throw std::runtime_error("no PlantState for tick " + std::to_string(tick) + " of trial " + std::to_string(k) +
                                   ": the plant stalled or died");
        }
        state_reader_->wait_for_unread_message(qf::duration(10ms));
      }
      quell::Acceleration a;
      a.robot(o_.robot);
      a.trial(k);
      a.tick(tick);
      a.time_s(s.time_s());
      a.specific_force_S_m_s2(specific_force_S(s.a_WTip_W_m_s2(), s.link_angle_rad()[0]));
      if (!accel_writer_->write(&a)) {
        throw std::runtime_error("writing Acceleration tick " + std::to_string(tick) +
                                 " blocked: a reader stopped taking samples");
      }
      ++tick;
      if (tick % 256 == 0) service();  // a peer's failure ends the trial promptly
    }
    report(quell::STATUS_DONE, k, {}, tick);
    std::cout << kProgram << ": trial " << k << " done" << std::endl;
  }

  // TickSequence's rule, in its order (robot, validity, trial, range, tick): the next tick
  // is accepted; others are dropped and counted; a newer one is a gap, an error.
  bool classify(quell::PlantState& s, uint32_t trial, uint32_t tick_count, uint32_t next) {
    uint32_t* drop = nullptr;
    if (s.robot() != o_.robot) {
      drop = &dropped_.foreign();
    } else if (!valid(s)) {
      drop = &dropped_.invalid();
    } else if (s.trial() != trial) {
      drop = &dropped_.wrong_trial();
    } else if (s.tick() >= tick_count) {
      drop = &dropped_.out_of_range();
    } else if (s.tick() == next) {
      return true;
    } else if (next > 0 && s.tick() == next - 1) {
      drop = &dropped_.duplicate();
    } else if (s.tick() < next) {
      drop = &dropped_.stale();
    } else {
      throw std::runtime_error("PlantState: expected tick " + std::to_string(next) + " of trial " +
                               std::to_string(trial) + ", got " + std::to_string(s.tick()) + " (" +
                               std::to_string(s.tick() - next) + " missing)");
    }
    ++*drop;
    return false;
  }

  Options o_;
  qf::Identity me_;
  qf::Peer peer_;
  fdds::Topic* trial_topic_;
  fdds::Topic* status_topic_;
  fdds::Topic* state_topic_;
  fdds::Topic* accel_topic_;
  fdds::DataWriter* status_writer_;
  fdds::DataReader* status_reader_;
  fdds::DataReader* trial_reader_;
  fdds::DataReader* state_reader_;
  fdds::DataWriter* accel_writer_;
  std::map<std::string, PeerStatus> peers_;
  std::optional<uint32_t> last_trial_;
  std::optional<quell::Status> last_status_;
  Clock::time_point last_status_at_{};
  quell::DropCounts dropped_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"quell_fastdds_accel: Quell's accelerometer played by an Eclipse Fast DDS program"};
  Options o;
  app.add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 230));
  app.add_option("--robot", o.robot, "robot id (the topics' key)");
  app.add_option("--participant-id", o.participant_id, "Fast DDS participant id (its ports), unique on the host")
      ->check(CLI::Range(qf::kMinParticipantId, qf::kMaxParticipantId - 1));
  app.add_option("--coordinator", o.coordinator, "component that runs the trials");
  app.add_option("--stall-timeout-ms", o.stall_timeout_ms,
                 "no PlantState this long within a trial is an error; the liveliness lease is 2/5 of it "
                 "(the launch's dds.stall_timeout_ms) [ms]")
      ->check(CLI::Range(500, 600000));
  app.add_option("--ready-timeout-ms", o.ready_timeout_ms, "wait for trials, peers and matches [ms]")
      ->check(CLI::Range(1000, 3600000));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  qf::install_stop_signals();
  try {
    Accel accel(o);
    std::cout << kProgram << ": waiting for trials on domain " << o.domain << ", robot " << o.robot << std::endl;
    return accel.run();
  } catch (const std::exception& e) {
    std::cerr << kProgram << ": " << e.what() << std::endl;
    return 1;
  }
}
