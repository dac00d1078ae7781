// posix_spawn attributes for the launcher's children: an empty signal mask. The launcher blocks
// SIGINT and SIGTERM for its signal thread (dds::ShutdownGuard); the components and the report
// take those signals themselves.
#pragma once

#include <spawn.h>

#include <csignal>

namespace quell::launcher {

class UnblockedSignals {
 public:
  UnblockedSignals() {
    posix_spawnattr_init(&attr_);
    sigset_t none;
    sigemptyset(&none);
    posix_spawnattr_setsigmask(&attr_, &none);
    posix_spawnattr_setflags(&attr_, POSIX_SPAWN_SETSIGMASK);
  }
  UnblockedSignals(const UnblockedSignals&) = delete;
  UnblockedSignals& operator=(const UnblockedSignals&) = delete;
  ~UnblockedSignals() { posix_spawnattr_destroy(&attr_); }
  [[nodiscard]] const posix_spawnattr_t* get() const noexcept { return &attr_; }

 private:
  posix_spawnattr_t attr_{};
};

}  // namespace quell::launcher
