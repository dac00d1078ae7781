#include "interop.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace quell::test {

bool in_private_network() {
  // test_main moved this process, not its parent (ctest, a shell), into a namespace of its
  // own. (PID 1's namespace may not be readable in a container.)
  std::error_code e1, e2;
  const auto self = std::filesystem::read_symlink("/proc/self/ns/net", e1);
  const auto parent = std::filesystem::read_symlink("/proc/" + std::to_string(getppid()) + "/ns/net", e2);
  return !e1 && !e2 && self != parent;
}

std::string untagged_loopback_config(const std::string& dir) {
  const std::string source = std::string(QUELL_DEPLOY_DIR) + "/cyclonedds-loopback.xml";
  std::ifstream in(source);
  if (!in) throw std::runtime_error("cannot read " + source);
  std::stringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  const auto begin = xml.find("<Tag>");
  const auto end = xml.find("</Tag>", begin);
  if (begin != std::string::npos && end != std::string::npos)
    xml.erase(begin, end + std::string("</Tag>").size() - begin);
  const std::string path = dir + "/cyclonedds-untagged.xml";
  std::ofstream(path) << xml;
  return "file://" + path;
}

std::vector<std::string> InteropTest::launch_argv(const std::string& out, const std::vector<std::string>& args) {
  const std::string config = dir + "/launch.toml";
  write_launch_config(config, iso.domain, QUELL_DEPLOY_DIR, 0.8,
                      "stall_timeout_ms = " + std::to_string(kStallTimeoutMs) + "\n");
  std::vector<std::string> argv{QUELL_LAUNCH_BIN, "--config", config, "--out", out};
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

LaunchResult InteropTest::finish(Child& launcher, const std::string& out, std::chrono::milliseconds timeout) {
  LaunchResult r;
  r.exit_code = launcher.wait_for(timeout).value_or(-1);
  r.out = out;
  r.log = launcher.log();
  if (std::filesystem::exists(out + "/summary.json"))
    r.summary = nlohmann::json::parse(std::ifstream(out + "/summary.json"));
  return r;
}

LaunchResult InteropTest::launch(const std::string& name, const std::vector<std::string>& args,
                                 const std::map<std::string, std::string>& env) {
  const std::string out = dir + "/" + name;
  Child launcher(launch_argv(out, args), env, out + ".log");
  return finish(launcher, out);
}

std::map<std::string, std::string> InteropTest::digests(const nlohmann::json& summary) {
  std::map<std::string, std::string> d;
  for (const auto& run : summary["runs"])
    d[std::to_string(run["index"].get<int>()) + " " + run["mode"].get<std::string>()] = run["accel_sha256"];
  return d;
}

}  // namespace quell::test
