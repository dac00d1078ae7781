#include "report.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <iostream>
#include <vector>

extern char** environ;

namespace quell::launcher {

int draw_report(const std::string& out_dir) {
  std::string script = QUELL_REPORT_SCRIPT;
  std::vector<char*> args{script.data(), const_cast<char*>(out_dir.c_str()), nullptr};
  pid_t pid = 0;
  // The launcher blocks SIGINT and SIGTERM for its signal thread; the report takes them itself.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
  const int rc = posix_spawn(&pid, script.c_str(), nullptr, &attr, args.data(), environ);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) {
    std::cerr << "quell-launch: cannot start " << script << ": " << std::strerror(rc) << "\n";
    return 1;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      std::cerr << "quell-launch: lost " << script << ": " << std::strerror(errno) << "\n";
      return 1;
    }
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  std::cerr << "quell-launch: " << script << " ended by signal " << WTERMSIG(status) << "\n";
  return 1;
}

}  // namespace quell::launcher
