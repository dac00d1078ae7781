#include "launch.hpp"

#include <filesystem>
#include <fstream>

#include "process.hpp"

namespace quell::test {

LaunchResult run_launch(const std::vector<std::string>& argv, const std::string& out, const std::string& log_path,
                        std::chrono::seconds timeout) {
  Child child(argv, {}, log_path);
  const auto code = child.wait_for(timeout);
  LaunchResult r{code.value_or(-1), nullptr, child.log()};
  if (std::filesystem::exists(out + "/summary.json"))
    r.summary = nlohmann::json::parse(std::ifstream(out + "/summary.json"));
  return r;
}

pid_t child_named(pid_t parent, const std::string& name) {
  for (pid_t c : children_of(parent)) {
    if (name_of(c) == name) return c;
  }
  return -1;
}

}  // namespace quell::test
