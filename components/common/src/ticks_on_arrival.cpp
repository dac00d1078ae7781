#include "quell/lockstep/ticks_on_arrival.hpp"

#include "quell/dds/error.hpp"

namespace quell::lockstep {

namespace {
constexpr dds_attach_t kTrialEndedToken = 3;  // beside the session's Status (1) and Trial (2)

int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Session::Clock::now().time_since_epoch()).count();
}
}  // namespace

TicksOnArrival::TicksOnArrival(Session& session, const std::vector<dds_entity_t>& readers)
    : session_(session),
      readers_(readers),
      woken_(dds::check(dds_create_guardcondition(session.participant().handle()), "dds_create_guardcondition",
                        "trial end")) {
  session_.waitset().attach(woken_.handle(), kTrialEndedToken);
  dds_listener_t* listener = dds_create_listener(this);
  if (listener == nullptr) throw std::bad_alloc();
  dds_lset_data_available(listener, &TicksOnArrival::on_data_available);
  for (const dds_entity_t reader : readers_) {
    const dds_return_t rc = dds_set_listener(reader, listener);
    if (rc != DDS_RETCODE_OK) {
      dds_delete_listener(listener);
      dds::check(rc, "dds_set_listener", "tick input");
    }
  }
  dds_delete_listener(listener);  // the readers keep copies
}

TicksOnArrival::~TicksOnArrival() {
  // Waits for a callback in progress, so none runs on a destroyed object.
  for (const dds_entity_t reader : readers_) dds_set_listener(reader, nullptr);
  session_.waitset().detach(woken_.handle());
}

void TicksOnArrival::on_data_available(dds_entity_t /*reader*/, void* self) {
  auto* ticks = static_cast<TicksOnArrival*>(self);
  try {
    const std::lock_guard lock(ticks->mutex_);
    ticks->pump();
  } catch (...) {
    // Only the lock can throw here (pump catches what a tick throws); nothing may escape
    // into Cyclone's thread. The stall timeout then names what is missing.
  }
}

void TicksOnArrival::pump() {
  if (!armed_) return;
  try {
    bool progressed = false;
    while (*tick_ < count_ && (*try_tick_)(*tick_)) {
      ++*tick_;
      progressed = true;
    }
    if (progressed) last_progress_ns_.store(now_ns());
    if (*tick_ == count_) {
      armed_ = false;
      dds_set_guardcondition(woken_.handle(), true);
    }
  } catch (...) {
    failure_ = std::current_exception();
    armed_ = false;
    dds_set_guardcondition(woken_.handle(), true);
  }
}

void TicksOnArrival::run(uint32_t& tick, uint32_t count, const std::function<bool(uint32_t)>& try_tick,
                         const std::function<std::string(uint32_t)>& stall_message) {
  {
    const std::lock_guard lock(mutex_);
    tick_ = &tick;
    count_ = count;
    try_tick_ = &try_tick;
    failure_ = nullptr;
    last_progress_ns_.store(now_ns());
    armed_ = true;
    pump();  // what arrived before the listener was armed triggers no callback
  }
  // However run() ends, the listener leaves the trial alone from here on.
  struct Disarm {
    TicksOnArrival& self;
    ~Disarm() {
      const std::lock_guard lock(self.mutex_);
      self.armed_ = false;
      self.tick_ = nullptr;
      self.try_tick_ = nullptr;
      dds_set_guardcondition(self.woken_.handle(), false);
    }
  } disarm{*this};
  for (;;) {
    uint32_t at = 0;
    {
      const std::lock_guard lock(mutex_);
      if (failure_) std::rethrow_exception(failure_);
      if (tick == count) return;
      at = tick;
    }
    session_.service();
    const auto timeout = at == 0 ? session_.params().ready_timeout : session_.params().stall_timeout;
    const auto deadline =
        Session::Clock::time_point(std::chrono::nanoseconds(last_progress_ns_.load())) + timeout;
    if (Session::Clock::now() >= deadline) {
      const std::lock_guard lock(mutex_);
      if (tick == at && !failure_) {
        armed_ = false;
        throw dds::LockstepError(stall_message(at));
      }
      continue;  // a tick was done meanwhile
    }
    session_.wait_until(deadline);
  }
}

}  // namespace quell::lockstep
