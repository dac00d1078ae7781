#include "quell/lockstep/on_arrival.hpp"

#include "quell/dds/error.hpp"
#include "quell/dds/waitset.hpp"

namespace quell::lockstep {

TicksOnArrival::TicksOnArrival(std::initializer_list<dds_entity_t> readers) : readers_(readers) {
  dds_listener_t* listener = dds_create_listener(this);
  dds_lset_data_available(listener, &TicksOnArrival::on_data);
  for (const dds_entity_t reader : readers_) {
    const dds_return_t rc = dds_set_listener(reader, listener);
    if (rc < 0) {
      for (const dds_entity_t r : readers_) dds_set_listener(r, nullptr);
      dds_delete_listener(listener);
      dds::check(rc, "dds_set_listener", "a tick input");
    }
  }
  dds_delete_listener(listener);
}

TicksOnArrival::~TicksOnArrival() {
  deactivate();
  for (const dds_entity_t reader : readers_) dds_set_listener(reader, nullptr);
}

void TicksOnArrival::on_data(dds_entity_t /*reader*/, void* arg) {
  auto* self = static_cast<TicksOnArrival*>(arg);
  const std::lock_guard lock(self->mutex_);
  self->advance_or_fail();
}

void TicksOnArrival::advance_or_fail() {
  if (!active_) return;
  try {
    next_ = trial_->advance();
    if (next_ < trial_->tick_count) return;
  } catch (const std::exception& e) {
    error_ = e.what();
  }
  active_ = false;
  wakeup_.notify_all();
}

void TicksOnArrival::wake() {
  woken_ = true;
  wakeup_.notify_all();
}

void TicksOnArrival::deactivate() {
  const std::lock_guard lock(mutex_);
  active_ = false;
  trial_ = nullptr;
}

void TicksOnArrival::run(Session& session, const Trial& trial, uint32_t& tick) {
  {
    const std::lock_guard lock(mutex_);
    trial_ = &trial;
    next_ = 0;
    woken_ = false;
    error_.reset();
    active_ = trial.tick_count > 0;
    advance_or_fail();  // what arrived before
  }
  struct Deactivate {
    TicksOnArrival& self;
    ~Deactivate() { self.deactivate(); }
  } guard{*this};
  uint32_t progress = 0;
  auto since = std::chrono::steady_clock::now();
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      wakeup_.wait_for(lock, kServicePeriod, [&] { return !active_ || woken_; });
      woken_ = false;
    }
    if (trial.on_thread && trial.on_thread()) since = std::chrono::steady_clock::now();
    {
      const std::lock_guard lock(mutex_);
      advance_or_fail();  // what the listener left to this thread (the plant's deferred ticks)
      tick = next_;
      if (error_) throw dds::LockstepError(*error_);
      if (!active_) break;  // the last tick is done
      const auto now = std::chrono::steady_clock::now();
      if (next_ != progress) {
        progress = next_;
        since = now;
      } else if (now - since >= trial.timeout_for(next_)) {
        throw dds::LockstepError(trial.timeout_message(next_));
      }
    }
    // What a waitset would say: a signal, a peer's fault or a new Status.
    if (const int signal_number = dds::ShutdownGuard::requested(); signal_number != 0) {
      throw dds::ShutdownRequested(signal_number);
    }
    session.service();
  }
  if (trial.on_thread) trial.on_thread();  // what the last ticks handed over
}

}  // namespace quell::lockstep
