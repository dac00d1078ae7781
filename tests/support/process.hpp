// Child processes for integration tests: spawned with a log file, waited for with a timeout,
// and killed by PID (only the processes the test started).
#pragma once

#include <sys/types.h>

#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace quell::test {

class Child {
 public:
  // Starts `argv` with the current environment plus `env`, stdout and stderr into `log_path`.
  Child(const std::vector<std::string>& argv, const std::map<std::string, std::string>& env, std::string log_path);
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  Child(Child&& other) noexcept;
  ~Child();  // SIGKILLs and reaps the child if it still runs

  // Exit code (128 + signal if killed by one), or nullopt if still running after `timeout`.
  std::optional<int> wait_for(std::chrono::milliseconds timeout);
  void signal(int signal_number) const;
  [[nodiscard]] pid_t pid() const noexcept { return pid_; }
  [[nodiscard]] bool running();
  [[nodiscard]] std::string log() const;
  // Waits until the log contains `text`; false after `timeout` or if the child ended first.
  bool wait_for_log(const std::string& text, std::chrono::milliseconds timeout);

 private:
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
  std::string log_path_;
};

// A unique DDS domain id and discovery tag for the running test, so that tests running in
// parallel never see each other: sets QUELL_DDS_TAG in this process's environment (children
// inherit it) and unsets CYCLONEDDS_URI (the built-in loopback configuration applies).
struct DdsIsolation {
  uint32_t domain;
  std::string tag;
};
DdsIsolation isolate_dds();

// Directory for the running test's logs and files (under the build tree), created empty.
std::string test_dir();

// Writes a launch configuration of a test's own (deploy/default.toml's keys) to `path`: its DDS
// domain, a residual window, the parameter files in `deploy_dir`, and `more` (TOML sections),
// with a 3 s stall timeout unless `more` sets stall_timeout_ms.
// It draws no report (--plots draws one).
void write_launch_config(const std::string& path, uint32_t domain, const std::string& deploy_dir,
                         double residual_window_s, const std::string& more = "");

// The direct children of `pid` (from /proc), and a process's name (its comm).
std::vector<pid_t> children_of(pid_t pid);
std::string name_of(pid_t pid);

// Path of a program built next to the test binary.
std::string built_program(const std::string& name);

// A file's bytes ("" when it cannot be read): to check that something refused left it alone.
std::string bytes_of(const std::string& path);

}  // namespace quell::test
