#include "report.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <iostream>
#include <vector>

#include "spawn.hpp"

extern char** environ;

namespace quell::launcher {

int draw_report(const std::string& out_dir) {
  std::string script = QUELL_REPORT_SCRIPT;
  std::vector<char*> args{script.data(), const_cast<char*>(out_dir.c_str()), nullptr};
  pid_t pid = 0;
  const UnblockedSignals attr;
  const int rc = posix_spawn(&pid, script.c_str(), nullptr, attr.get(), args.data(), environ);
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
