// posix_spawn attributes for the launcher's children: an empty signal mask. The launcher blocks
// SIGINT and SIGTERM for its signal thread (dds::ShutdownGuard); the components and the report
// take those signals themselves. A component runs in a process group of its own: a Ctrl-C at
// the terminal reaches the launcher alone, which stops the learner first and then the others,
// so that no component reads a peer's stop as a failure.
#pragma once

#include <spawn.h>

#include <csignal>

namespace quell::launcher {

class UnblockedSignals {
 public:
  explicit UnblockedSignals(bool own_group = false) {
    posix_spawnattr_init(&attr_);
    sigset_t none;
    sigemptyset(&none);
    posix_spawnattr_setsigmask(&attr_, &none);
    short flags = POSIX_SPAWN_SETSIGMASK;
    if (own_group) {
      posix_spawnattr_setpgroup(&attr_, 0);
      flags |= POSIX_SPAWN_SETPGROUP;
    }
    posix_spawnattr_setflags(&attr_, flags);
  }
  UnblockedSignals(const UnblockedSignals&) = delete;
  UnblockedSignals& operator=(const UnblockedSignals&) = delete;
  ~UnblockedSignals() { posix_spawnattr_destroy(&attr_); }
  [[nodiscard]] const posix_spawnattr_t* get() const noexcept { return &attr_; }

 private:
  posix_spawnattr_t attr_{};
};

}  // namespace quell::launcher
