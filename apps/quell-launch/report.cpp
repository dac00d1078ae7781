#include "report.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <signal.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <iostream>
#include <thread>
#include <vector>

#include "quell/app/resources.hpp"
#include "quell/dds/waitset.hpp"
#include "spawn.hpp"

extern char** environ;

namespace quell::launcher {

std::string report_script() { return app::command_file(QUELL_REPORT_SCRIPT, "quell-report"); }

int draw_report(const std::string& out_dir) {
  std::string script;
  try {
    script = report_script();
  } catch (const std::exception& e) {
    std::cerr << "quell-launch: " << e.what() << "\n";
    return 1;
  }
  std::vector<char*> args{script.data(), const_cast<char*>(out_dir.c_str()), nullptr};
  pid_t pid = 0;
  const UnblockedSignals attr;
  const int rc = posix_spawn(&pid, script.c_str(), nullptr, attr.get(), args.data(), environ);
  if (rc != 0) {
    std::cerr << "quell-launch: cannot start " << script << ": " << std::strerror(rc) << "\n";
    return 1;
  }
  // Polled, not blocked in: a SIGINT or SIGTERM to the launcher (its signal thread) stops the
  // report too, and the launcher then ends with 130.
  int status = 0;
  bool forwarded = false;
  for (;;) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0 && errno != EINTR) {
      std::cerr << "quell-launch: lost " << script << ": " << std::strerror(errno) << "\n";
      return 1;
    }
    if (const int signal_number = dds::ShutdownGuard::requested(); signal_number != 0 && !forwarded) {
      kill(pid, signal_number);
      forwarded = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // (A Ctrl-C reaches the report itself too: it may end before the launcher passes it on.)
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return 0;  // drawn, whatever came after
  if (forwarded || dds::ShutdownGuard::requested() != 0) return kReportStopped;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  std::cerr << "quell-launch: " << script << " ended by signal " << WTERMSIG(status) << "\n";
  return 1;
}

}  // namespace quell::launcher
