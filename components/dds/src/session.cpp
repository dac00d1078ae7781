#include "quell/lockstep/session.hpp"

#include <algorithm>

#include "quell/dds/error.hpp"
#include "quell/lockstep/validate.hpp"

namespace quell::lockstep {

namespace {
constexpr dds_attach_t kStatusToken = 1;
constexpr dds_attach_t kTrialToken = 2;

std::string seconds_text(std::chrono::milliseconds d) {
  return std::to_string(static_cast<double>(d.count()) / 1000.0).substr(0, 4) + " s";
}
}  // namespace

Session::Session(dds::Participant& participant, SessionParams params)
    : participant_(participant),
      params_(std::move(params)),
      peers_(params_.component, params_.coordinator, params_.stall_timeout - params_.liveliness_lease),
      status_topic_(participant),
      trial_topic_(participant),
      status_writer_(participant, status_topic_,
                     dds::qos::latched_state(params_.liveliness_lease).identity(params_.component, params_.robot)),
      status_reader_(participant, status_topic_,
                     dds::qos::for_reader(dds::qos::latched_state()).identity(params_.component, params_.robot)),
      trial_reader_(participant, trial_topic_,
                    dds::qos::for_reader(dds::qos::latched_state()).identity(params_.component, params_.robot)),
      trial_condition_(dds::check(dds_create_readcondition(trial_reader_.handle(), DDS_ANY_STATE),
                                  "dds_create_readcondition", "Trial")),
      waitset_(participant) {
  if (params_.stall_timeout <= params_.liveliness_lease) {
    throw std::invalid_argument("stall timeout (" + std::to_string(params_.stall_timeout.count()) +
                                " ms) must exceed the liveliness lease (" +
                                std::to_string(params_.liveliness_lease.count()) + " ms)");
  }
  dds::check(dds_set_status_mask(status_reader_.handle(), DDS_DATA_AVAILABLE_STATUS | DDS_LIVELINESS_CHANGED_STATUS |
                                                              DDS_SUBSCRIPTION_MATCHED_STATUS),
             "dds_set_status_mask", "Status reader");
  waitset_.attach(status_reader_.handle(), kStatusToken);
  waitset_.attach(trial_condition_.handle(), kTrialToken);
  restater_ = std::jthread([this](const std::stop_token& stop) { restate_statuses(stop); });
}

Session::~Session() {
  // restater_, the last member, is stopped and joined first of all the members.
  waitset_.detach(status_reader_.handle());
  waitset_.detach(trial_condition_.handle());
}

void Session::report(quell_StatusState state, uint32_t trial, const std::string& text, uint32_t ticks_done,
                     const quell_DropCounts& dropped) {
  quell_Status status{};
  status.robot = params_.robot;
  copy_text(status.component, params_.component);
  status.trial = trial;
  status.state = state;
  status.inputs = params_.inputs;
  status.ticks_done = ticks_done;
  status.dropped = dropped;
  copy_text(status.text, text);
  // Under the lock: the restating thread never writes an older Status after this one. Kept
  // before the write, so that a write that fails (an ERROR that timed out) is retried by the
  // restatement rather than an older state restated.
  std::lock_guard lock(status_mutex_);
  last_status_ = status;
  status_writer_.write(status);
}

void Session::restate_statuses(const std::stop_token& stop) {
  // Every half lease, and never in a busy loop (a lease below 20 ms is no config's).
  const auto period = std::max<std::chrono::milliseconds>(params_.liveliness_lease / 2, 10ms);
  std::unique_lock lock(status_mutex_);
  while (!stop.stop_requested()) {
    restate_timer_.wait_for(lock, stop, period, [] { return false; });
    if (stop.stop_requested()) return;
    try {
      if (last_status_) status_writer_.write(*last_status_);
    } catch (const dds::DdsError&) {
      // The restatement only speeds a revival up; a failed write is the next report()'s to meet.
    }
  }
}

void Session::service() {
  const auto now = Clock::now();
  // A Trial is checked as it arrives, also within a trial (the read condition is cheap to ask).
  if (dds_triggered(trial_condition_.handle()) > 0) drain_trials();
  status_reader_.take_each([&](const quell_Status& status, const dds_sample_info_t& info) {
    if (info.valid_data) {
      if (status.robot == params_.robot) peers_.on_status(status, info.publication_handle);
    } else if (info.instance_state == DDS_NOT_ALIVE_NO_WRITERS_INSTANCE_STATE) {
      peers_.on_writer_left(info.publication_handle, now);
    }
  });
  // Cyclone reports the last writer whose liveliness or match changed; we read the status on
  // every change, so a burst of changes of several writers between two reads can hide all
  // but the last. A loss hidden so is still caught by the input timeout; a return hidden so
  // would be taken for a death, hence the absolute count below.
  dds_liveliness_changed_status_t liveliness{};
  dds::check(dds_get_liveliness_changed_status(status_reader_.handle(), &liveliness),
             "dds_get_liveliness_changed_status", "Status reader");
  if (liveliness.not_alive_count_change > 0) {
    peers_.on_liveliness(liveliness.last_publication_handle, false, now);
  } else if (liveliness.alive_count_change > 0) {
    peers_.on_liveliness(liveliness.last_publication_handle, true, now);
  }
  // The counts are absolute: with no writer not alive, every peer is alive, whichever
  // returns the burst hid (many processes on few cores make leases flap).
  if (liveliness.not_alive_count == 0) peers_.all_alive();
  dds_subscription_matched_status_t matched{};
  dds::check(dds_get_subscription_matched_status(status_reader_.handle(), &matched),
             "dds_get_subscription_matched_status", "Status reader");
  if (matched.current_count_change < 0) peers_.on_writer_left(matched.last_publication_handle, now);
  if (auto fault = peers_.fault(now)) throw dds::LockstepError(*fault);
}

void Session::wait_until(Clock::time_point deadline) {
  if (const auto peer_deadline = peers_.next_deadline()) deadline = std::min(deadline, *peer_deadline);
  waitset_.wait_until(deadline);
  service();
}

void Session::drain_trials() {
  std::optional<std::string> rejected;
  // The coordinator writes the Trials; its peers are the ones to check them (its own come
  // from a configuration checked before anything started).
  const bool coordinator = params_.component == params_.coordinator;
  trial_reader_.take_each([&](const quell_Trial& trial, const dds_sample_info_t& info) {
    if (coordinator || !info.valid_data || trial.robot != params_.robot) return;
    if (last_trial_ && trial.number <= *last_trial_) return;
    if (auto reason = invalid_reason(trial)) {
      // Fail safe: a Trial no component could run means the coordinator is broken or someone
      // else writes Trials; either way this run must not go on driving the robot.
      if (!rejected)
        rejected = "Trial " + std::to_string(trial.number) + " from " + writer_name(info) + " rejected: " + *reason;
      return;
    }
    pending_trial_ = trial;
  });
  if (rejected) throw dds::LockstepError(*rejected);
}

std::string Session::writer_name(const dds_sample_info_t& info) const {
  dds_builtintopic_endpoint_t* endpoint =
      dds_get_matched_publication_data(trial_reader_.handle(), info.publication_handle);
  if (endpoint == nullptr) return "a writer that has left";
  const auto id = dds::identity_of(endpoint->qos);
  dds_builtintopic_free_endpoint(endpoint);
  return id.component.empty() ? "an unnamed writer" : id.component;
}

std::optional<quell_Trial> Session::await_trial() {
  const auto deadline = Clock::now() + params_.ready_timeout;
  for (;;) {
    drain_trials();
    if (pending_trial_) {
      auto trial = *pending_trial_;
      pending_trial_.reset();
      last_trial_ = trial.number;
      return trial;
    }
    service();
    if (peers_.coordinator_finished()) return std::nullopt;
    if (Clock::now() >= deadline) {
      throw dds::LockstepError("no " + std::string(last_trial_ ? "further " : "") + "Trial for robot " +
                               std::to_string(params_.robot) + " from " + params_.coordinator + " within " +
                               seconds_text(params_.ready_timeout));
    }
    wait_until(deadline);
  }
}

std::vector<std::string> Session::trial_components(uint32_t trial) const {
  const auto* coordinator = peers_.find(params_.coordinator);
  if (coordinator == nullptr || coordinator->trial != trial || coordinator->state == quell_STATUS_READY) return {};
  return split(coordinator->text);
}

void Session::await_start(uint32_t trial) {
  const auto deadline = Clock::now() + params_.ready_timeout;
  for (;;) {
    service();
    const auto* coordinator = peers_.find(params_.coordinator);
    if (coordinator != nullptr && coordinator->trial == trial && coordinator->state == quell_STATUS_RUNNING) {
      const auto listed = split(coordinator->text);
      const bool all_reported = std::all_of(listed.begin(), listed.end(), [&](const std::string& name) {
        if (name == params_.component) return true;
        const auto* peer = peers_.find(name);
        return peer != nullptr && peer->trial == trial;
      });
      if (all_reported) return;
    }
    if (coordinator != nullptr && coordinator->state == quell_STATUS_FINISHED) {
      throw dds::LockstepError(params_.coordinator + " finished before starting trial " + std::to_string(trial));
    }
    if (Clock::now() >= deadline) {
      throw dds::LockstepError("trial " + std::to_string(trial) + " was not started by " + params_.coordinator +
                               " within " + seconds_text(params_.ready_timeout));
    }
    wait_until(deadline);
  }
}

void Session::await_all(quell_StatusState state, uint32_t trial, const std::vector<std::string>& components,
                        std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    service();
    std::vector<std::string> missing;
    for (const auto& name : components) {
      const auto* peer = peers_.find(name);
      const bool reached = peer != nullptr && peer->trial == trial &&
                           (peer->state == state || (state == quell_STATUS_READY && peer->state == quell_STATUS_DONE));
      if (!reached) missing.push_back(name);
    }
    if (missing.empty()) return;
    if (Clock::now() >= deadline) {
      throw dds::LockstepError(std::string("no ") + to_string(state) + " for trial " + std::to_string(trial) +
                               " from " + join(missing) + " within " + seconds_text(timeout));
    }
    wait_until(deadline);
  }
}

TrialPublisher::TrialPublisher(dds::Participant& participant)
    : topic_(participant), writer_(participant, topic_, dds::qos::latched_state().identity(participant.component())) {}

}  // namespace quell::lockstep
