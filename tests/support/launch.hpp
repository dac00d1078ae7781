// A launch run to its end by an integration test: its exit code, summary.json and log.
#pragma once

#include <chrono>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace quell::test {

struct LaunchResult {
  int exit_code;           // -1 when it did not end within the timeout (it is then killed)
  nlohmann::json summary;  // OUT/summary.json, null when the launch wrote none
  std::string log;
};

// Runs `argv` (the launcher and its arguments), its output into `log_path`, for at most
// `timeout`; reads `out`/summary.json if it is there.
LaunchResult run_launch(const std::vector<std::string>& argv, const std::string& out, const std::string& log_path,
                        std::chrono::seconds timeout = std::chrono::seconds(300));

// The direct child of `parent` named `name`, or -1.
pid_t child_named(pid_t parent, const std::string& name);

}  // namespace quell::test
