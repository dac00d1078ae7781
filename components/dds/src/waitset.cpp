#include "quell/dds/waitset.hpp"

#include <pthread.h>

#include <algorithm>
#include <csignal>
#include <ctime>
#include <mutex>
#include <thread>

namespace quell::dds {

namespace {

std::atomic<int> g_requested{0};

struct GuardRegistry {
  std::mutex mutex;
  std::vector<dds_entity_t> guards;
};
GuardRegistry& guards() {
  static GuardRegistry instance;
  return instance;
}

void trigger_all() {
  std::lock_guard lock(guards().mutex);
  for (const auto guard : guards().guards) dds_set_guardcondition(guard, true);
}

}  // namespace

void ShutdownGuard::install(bool take_sigint) {
  static std::once_flag once;
  std::call_once(once, [take_sigint] {
    sigset_t set;
    sigemptyset(&set);
    if (take_sigint) {
      sigaddset(&set, SIGINT);
    } else {
      std::signal(SIGINT, SIG_IGN);
    }
    sigaddset(&set, SIGTERM);
    if (pthread_sigmask(SIG_BLOCK, &set, nullptr) != 0) throw std::runtime_error("pthread_sigmask failed");
    std::thread([set] {
      for (;;) {
        int signal_number = 0;
        if (sigwait(&set, &signal_number) == 0) request(signal_number);
      }
    }).detach();
  });
}

int ShutdownGuard::requested() noexcept { return g_requested.load(); }

void ShutdownGuard::request(int signal_number) {
  int expected = 0;
  g_requested.compare_exchange_strong(expected, signal_number);
  trigger_all();
}

void ShutdownGuard::clear() noexcept {
  g_requested.store(0);
  std::lock_guard lock(guards().mutex);
  for (const auto guard : guards().guards) dds_set_guardcondition(guard, false);
}

void ShutdownGuard::attach(dds_entity_t guard_condition) {
  std::lock_guard lock(guards().mutex);
  guards().guards.push_back(guard_condition);
  if (g_requested.load() != 0) dds_set_guardcondition(guard_condition, true);
}

void ShutdownGuard::detach(dds_entity_t guard_condition) {
  std::lock_guard lock(guards().mutex);
  std::erase(guards().guards, guard_condition);
}

WaitSet::WaitSet(const Participant& participant)
    : waitset_(check(dds_create_waitset(participant.handle()), "dds_create_waitset", participant.component())),
      shutdown_(check(dds_create_guardcondition(participant.handle()), "dds_create_guardcondition",
                      participant.component())) {
  check(dds_waitset_attach(waitset_.handle(), shutdown_.handle(), static_cast<dds_attach_t>(shutdown_.handle())),
        "dds_waitset_attach", "shutdown guard");
  ShutdownGuard::attach(shutdown_.handle());
}

WaitSet::~WaitSet() { ShutdownGuard::detach(shutdown_.handle()); }

void WaitSet::attach(dds_entity_t entity, dds_attach_t token) {
  check(dds_waitset_attach(waitset_.handle(), entity, token), "dds_waitset_attach", "entity " + std::to_string(entity));
}

void WaitSet::detach(dds_entity_t entity) { dds_waitset_detach(waitset_.handle(), entity); }

const std::vector<dds_attach_t>& WaitSet::wait_until(Clock::time_point deadline) {
  if (const int signal_number = ShutdownGuard::requested(); signal_number != 0) throw ShutdownRequested(signal_number);
  const auto remaining = std::max(Clock::duration::zero(), deadline - Clock::now());
  constexpr size_t kMaxTriggered = 16;
  triggered_.resize(kMaxTriggered);
  const dds_return_t n =
      check(dds_waitset_wait(
                waitset_.handle(), triggered_.data(), triggered_.size(),
                static_cast<dds_duration_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(remaining).count())),
            "dds_waitset_wait", "waitset");
  triggered_.resize(std::min(static_cast<size_t>(n), kMaxTriggered));
  if (const int signal_number = ShutdownGuard::requested(); signal_number != 0) throw ShutdownRequested(signal_number);
  return triggered_;
}

}  // namespace quell::dds
