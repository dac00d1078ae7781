#include "processes.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include "netns.hpp"
#include "quell/app/learning_db.hpp"
#include "quell/app/resolved_launch.hpp"
#include "quell/app/resources.hpp"
#include "quell/dds/waitset.hpp"
#include "quell/node.hpp"
#include "spawn.hpp"

extern char** environ;

namespace quell::launcher {

namespace {

using namespace std::chrono_literals;

struct Component {
  Component(std::string n, std::vector<std::string> a, std::string l)
      : name(std::move(n)), argv(std::move(a)), log(std::move(l)) {}
  std::string name;
  std::vector<std::string> argv;
  std::string log;               // empty: stdout and stderr are the launcher's
  std::vector<std::string> env;  // NAME=VALUE over the launcher's environment
  pid_t pid = -1;
  std::optional<int> exit_code;
};

void spawn(Component& c) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (!c.log.empty()) {
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, c.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  }
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  const UnblockedSignals attr;
  std::vector<char*> args;
  for (auto& a : c.argv) args.push_back(a.data());
  args.push_back(nullptr);
  std::vector<char*> envp;
  for (auto& e : c.env) envp.push_back(e.data());
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string_view entry(*e);
    const bool replaced = std::any_of(c.env.begin(), c.env.end(), [&](const std::string& mine) {
      return entry.substr(0, entry.find('=') + 1) == std::string_view(mine).substr(0, mine.find('=') + 1);
    });
    if (!replaced) envp.push_back(*e);
  }
  envp.push_back(nullptr);
  const int rc = posix_spawn(&c.pid, args[0], &actions, attr.get(), args.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + c.name + " (" + c.argv[0] + "): " + std::strerror(rc));
}

// A component never started (pid <= 0: its spawn failed) counts as ended: nothing to signal or
// wait for (kill(-1) would signal every process of the user).
bool reap(Component& c) {
  if (c.pid <= 0) {
    if (!c.exit_code) c.exit_code = 127;  // as a shell says of a command it could not start
    return true;
  }
  if (c.exit_code) return true;
  int status = 0;
  if (waitpid(c.pid, &status, WNOHANG) == c.pid)
    c.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return c.exit_code.has_value();
}

std::string how_it_ended(int code) {
  if (code > 128) {
    const char* name = sigabbrev_np(code - 128);
    return "was killed by " + (name != nullptr ? "SIG" + std::string(name) : "signal " + std::to_string(code - 128));
  }
  return "failed (exit " + std::to_string(code) + ")";
}

std::string tail(const std::string& path, int lines) {
  std::ifstream in(path);
  std::vector<std::string> all;
  for (std::string line; std::getline(in, line);) all.push_back(line);
  std::string out;
  for (std::size_t i = all.size() > static_cast<std::size_t>(lines) ? all.size() - lines : 0; i < all.size(); ++i) {
    out += "    " + all[i] + "\n";
  }
  return out;
}

// Stops every component still running: SIGTERM, then SIGKILL after `grace`.
// The learner (the last) first, for up to half the grace: it ends the trial under way as
// stopped, not as a peer's failure; then the others.
void stop_all(std::vector<Component>& components, std::chrono::milliseconds grace) {
  const auto deadline = std::chrono::steady_clock::now() + grace;
  Component& learner = components.back();
  if (!reap(learner)) {
    kill(learner.pid, SIGTERM);
    const auto learner_deadline = std::chrono::steady_clock::now() + grace / 2;
    while (!reap(learner) && std::chrono::steady_clock::now() < learner_deadline) std::this_thread::sleep_for(10ms);
  }
  for (auto& c : components) {
    if (!reap(c)) kill(c.pid, SIGTERM);
  }
  for (;;) {
    bool all = true;
    for (auto& c : components) all = reap(c) && all;
    if (all) return;
    if (std::chrono::steady_clock::now() >= deadline) break;
    std::this_thread::sleep_for(10ms);
  }
  for (auto& c : components) {
    if (!reap(c)) {
      kill(c.pid, SIGKILL);
      int status = 0;
      waitpid(c.pid, &status, 0);
      c.exit_code = 137;
    }
  }
}

// Runs deploy/security/make-credentials into `dir` for `domain`: "" or why it failed.
std::string make_credentials(const std::string& dir, uint32_t domain, const std::string& log) {
  Component maker("make-credentials",
                  {app::deploy_file("security/make-credentials"), "--force", dir, std::to_string(domain)}, log);
  try {
    spawn(maker);
  } catch (const std::exception& e) {
    return e.what();
  }
  int status = 0;
  if (waitpid(maker.pid, &status, 0) != maker.pid) return "make-credentials: " + std::string(std::strerror(errno));
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return {};
  return "make-credentials failed (" + how_it_ended(WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status)) +
         "):\n" + tail(log, 6);
}

// A component that dies after the learner committed the launch's end (a kill during the
// teardown) still fails the launch, but its outputs are whole: say so, so that nobody
// reaches for --resume, which refuses a finished launch.
void say_if_outputs_complete(const std::string& out_dir) {
  try {
    const auto stored = app::LearningDb::inspect(out_dir);
    if (stored && stored->finished)
      std::cerr << "quell-launch: the launch had finished before (all " << stored->runs.size()
                << " runs stored): the outputs in " << out_dir << " are complete; there is nothing to resume\n";
  } catch (const app::LearningDbError&) {
    // Not readable: the learner's own error, already printed, says why.
  }
}

// The five processes with their command lines and logs (the learner's output is the launch's).
std::vector<Component> components_of(const app::LaunchConfig& config, const std::filesystem::path& logs) {
  const std::vector<std::string> node{
      "--domain",           std::to_string(config.domain),          "--robot", std::to_string(config.campaign.robot),
      "--stall-timeout-ms", std::to_string(config.stall_timeout_ms)};
  auto with = [&](std::vector<std::string> a, const std::vector<std::string>& more) {
    a.insert(a.end(), node.begin(), node.end());
    a.insert(a.end(), more.begin(), more.end());
    return a;
  };
  auto file_flags = [](std::initializer_list<std::pair<const char*, std::string>> files) {
    std::vector<std::string> out;
    for (const auto& [name, path] : files) {
      if (!path.empty()) out.insert(out.end(), {name, path});
    }
    return out;
  };
  return {
      {"plant", with({app::node_file(QUELL_PLANT_BIN)}, file_flags({{"--config", config.plant_config}})),
       (logs / "plant.log").string()},
      {"servo",
       with({app::node_file(QUELL_SERVO_BIN)},
            file_flags({{"--plant-config", config.plant_config}, {"--config", config.servo_config}})),
       (logs / "servo.log").string()},
      {"shaper",
       with({app::node_file(QUELL_SHAPER_BIN)},
            file_flags({{"--plant-config", config.plant_config}, {"--servo-config", config.servo_config}})),
       (logs / "shaper.log").string()},
      {"accel", with({app::node_file(QUELL_ACCEL_BIN)}, file_flags({{"--config", config.accel_config}})),
       (logs / "accel.log").string()},
      // The launch as resolved here, handed over once: the learner resolves nothing again.
      {"learner", with({app::node_file(QUELL_LEARNER_BIN)}, {"--launch", (logs / "launch.json").string()}), ""},
  };
}

// Every node the launcher starts ignores the terminal's Ctrl-C (QUELL_SUPERVISED, node.cpp):
// the launcher takes it and stops them, the learner first.
void supervise_signals(std::vector<Component>& components) {
  for (auto& c : components) c.env.push_back("QUELL_SUPERVISED=1");
}

// --deployment netns: the plant on host a, servo and shaper on b, accelerometer and learner on
// c, over deploy/cyclonedds-multihost.xml. The namespaces go when `network` does, after every
// process has ended. An exit code when they cannot be made, else nothing.
std::optional<int> place_on_hosts(std::vector<Component>& components, std::optional<NetnsTopology>& network) {
  if (const auto why = netns_unavailable(); !why.empty()) {
    std::cerr << "quell-launch: " << why << "\n";
    return kExitBadInput;
  }
  try {
    network.emplace("q" + std::to_string(getpid()));
  } catch (const std::exception& e) {
    std::cerr << "quell-launch: " << e.what() << "\n";
    return kExitFailure;
  }
  setenv("CYCLONEDDS_URI", ("file://" + app::deploy_file("cyclonedds-multihost.xml")).c_str(), 1);
  setenv("QUELL_DDS_INTERFACE", NetnsTopology::kInterface, 1);
  const std::map<std::string, int> host_of{{"plant", 0}, {"servo", 1}, {"shaper", 1}, {"accel", 2}, {"learner", 2}};
  for (auto& c : components) {
    const int h = host_of.at(c.name);
    c.argv = network->inside(h, c.argv);
    std::printf("quell: %s on %s (%s)\n", c.name.c_str(), network->host(h).c_str(), NetnsTopology::address(h).c_str());
  }
  return std::nullopt;
}

// --secure: credentials made for this launch (deploy/security/make-credentials), the security
// configuration layered over the network's, one identity per process. An exit code when the
// credentials cannot be made, else nothing.
std::optional<int> secure(std::vector<Component>& components, const app::LaunchConfig& config,
                          const std::filesystem::path& logs) {
  const std::string credentials = std::filesystem::absolute(std::filesystem::path(config.out_dir) / "security");
  if (const auto why = make_credentials(credentials, config.domain, (logs / "credentials.log").string());
      !why.empty()) {
    std::cerr << "quell-launch: --secure: " << why << "\n";
    return kExitFailure;
  }
  const char* network_uri = std::getenv("CYCLONEDDS_URI");
  const std::string base = network_uri != nullptr && *network_uri != '\0'
                               ? std::string(network_uri)
                               : "file://" + app::deploy_file("cyclonedds-loopback.xml");
  setenv("CYCLONEDDS_URI", (base + ",file://" + app::deploy_file("cyclonedds-security.xml")).c_str(), 1);
  setenv("QUELL_SECURITY_DIR", credentials.c_str(), 1);
  for (auto& c : components) c.env.push_back("QUELL_DDS_IDENTITY=" + c.name);
  std::printf("quell: DDS Security on: credentials of this launch in %s (keys 0600)\n", credentials.c_str());
  return std::nullopt;
}

// Watches the started processes until the learner has finished and the others have ended (0),
// one of them fails (1: every process stopped), or a signal asks to stop (130).
int supervise(std::vector<Component>& components, const app::LaunchConfig& config) {
  Component& learner = components.back();
  for (;;) {
    if (const int signal_number = dds::ShutdownGuard::requested(); signal_number != 0) {
      stop_all(components, 3000ms);
      std::cerr << stopped_text(signal_number, config.out_dir) << "\n";
      return kExitStopped;
    }
    for (auto& c : components) {
      if (!reap(c) || *c.exit_code == 0) continue;
      const std::string last = c.log.empty() ? "" : tail(c.log, 6);
      std::cerr << "quell-launch: " << c.name << " " << how_it_ended(*c.exit_code)
                << (last.empty() ? "\n" : "; the end of its log:\n" + last);
      stop_all(components, 3000ms);
      say_if_outputs_complete(config.out_dir);
      return kExitFailure;
    }
    if (learner.exit_code && *learner.exit_code == 0) {
      // The learner finished and said so on Status: the others end by themselves.
      const auto deadline = std::chrono::steady_clock::now() + 5s;
      bool all = false;
      while (!(all = std::all_of(components.begin(), components.end(), [](Component& c) { return reap(c); })) &&
             std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(10ms);
      }
      for (auto& c : components) {
        if (c.exit_code && *c.exit_code != 0) {
          std::cerr << "quell-launch: " << c.name << " " << how_it_ended(*c.exit_code) << " at the end:\n"
                    << tail(c.log, 6);
          say_if_outputs_complete(config.out_dir);
          return kExitFailure;
        }
      }
      if (!all) {
        std::cerr << "quell-launch: components did not end after the learner finished; stopped them\n";
        stop_all(components, 2000ms);
        return kExitFailure;
      }
      return kExitOk;
    }
    std::this_thread::sleep_for(10ms);
  }
}

}  // namespace

std::string stopped_text(int signal_number, const std::string& out_dir) {
  const char* name = sigabbrev_np(signal_number);
  const std::string head =
      "quell-launch: stopped by " + (name != nullptr ? "SIG" + std::string(name) : std::to_string(signal_number));
  std::optional<app::StoredLaunch> launch;
  try {
    launch = app::LearningDb::inspect(out_dir);
  } catch (const app::LearningDbError& e) {
    return head + ": " + e.what();
  }
  if (!launch) return head + " before its first run: nothing was kept (run the launch again)";
  const std::size_t stored = launch->runs.size();
  if (launch->finished) return head + " after its last run: the launch is complete in " + out_dir;
  const std::string kept = stored == 0   ? "no run was complete"
                           : stored == 1 ? "run 0 and learning.db are kept"
                                         : "runs 0 to " + std::to_string(stored - 1) + " and learning.db are kept";
  return head + " in run " + std::to_string(stored) + ": " + kept + " (--resume " + out_dir + " continues)";
}

int run_processes(const app::LaunchConfig& config) {
  dds::ShutdownGuard::install();
  const std::filesystem::path logs = std::filesystem::path(config.out_dir) / "logs";
  std::filesystem::create_directories(logs);
  // Concurrent launches on one machine must not meet: a discovery tag of this launch's own.
  if (std::getenv("QUELL_DDS_TAG") == nullptr)
    setenv("QUELL_DDS_TAG", ("quell-launch-" + std::to_string(getpid())).c_str(), 1);
  app::write_resolved_launch((logs / "launch.json").string(), config);
  std::vector<Component> components = components_of(config, logs);
  supervise_signals(components);
  std::optional<NetnsTopology> network;
  if (config.campaign.deployment == "netns") {
    if (const auto code = place_on_hosts(components, network)) return *code;
  }
  if (config.secure) {
    if (const auto code = secure(components, config, logs)) return *code;
  }
  // Components played from outside (a real sensor, another vendor's DDS program) are not
  // started; the learner's handshake waits for them as for any other.
  for (const auto& name : config.external) {
    std::erase_if(components, [&](const Component& c) { return c.name == name; });
    std::printf("quell: %s is external: not started; the learner waits for it on domain %u, robot %u\n", name.c_str(),
                config.domain, config.campaign.robot);
  }
  std::fflush(stdout);
  try {
    for (auto& c : components) spawn(c);
  } catch (const std::exception& e) {
    std::cerr << "quell-launch: " << e.what() << "\n";
    stop_all(components, 2000ms);
    return kExitFailure;
  }
  return supervise(components, config);
}

}  // namespace quell::launcher
