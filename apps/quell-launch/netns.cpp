#include "netns.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

extern char** environ;

namespace quell::launcher {

namespace {

constexpr const char* kIp = "/usr/sbin/ip";

// Runs `ip args...` and returns its exit code; its output goes to `output`.
int run_ip(const std::vector<std::string>& args, std::string& output) {
  char path[] = "/tmp/quell-ip-XXXXXX";
  const int fd = mkstemp(path);
  if (fd < 0) throw std::runtime_error(std::string("cannot create a temporary file: ") + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fd, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fd, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::vector<std::string> argv{kIp};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> raw;
  for (auto& a : argv) raw.push_back(a.data());
  raw.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, kIp, &actions, nullptr, raw.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fd);
  int status = 0;
  if (rc == 0) {
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
  }
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  output = text.str();
  std::filesystem::remove(path);
  if (rc != 0) throw std::runtime_error(std::string("cannot run ") + kIp + ": " + std::strerror(rc));
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

void ip(const std::vector<std::string>& args) {
  std::string output;
  if (run_ip(args, output) != 0) {
    std::string command = "ip";
    for (const auto& a : args) command += " " + a;
    while (!output.empty() && output.back() == '\n') output.pop_back();
    throw std::runtime_error("--deployment netns: '" + command + "' failed: " + output);
  }
}

}  // namespace

std::string netns_unavailable() {
  if (geteuid() != 0)
    return "--deployment netns needs root (it creates network namespaces); run as root, or use processes";
  if (access(kIp, X_OK) != 0) return std::string("--deployment netns needs iproute2 (") + kIp + " is missing)";
  return {};
}

NetnsTopology::NetnsTopology(std::string prefix) : prefix_(std::move(prefix)), bridge_(prefix_ + "-br") {
  if (prefix_.empty() || prefix_.size() > 10) throw std::invalid_argument("netns prefix must have 1-10 characters");
  try {
    ip({"netns", "add", bridge_});
    created_.push_back(bridge_);
    ip({"-n", bridge_, "link", "set", "lo", "up"});
    ip({"-n", bridge_, "link", "add", "br0", "type", "bridge"});
    ip({"-n", bridge_, "link", "set", "br0", "up"});
    for (int i = 0; i < kHosts; ++i) {
      const std::string host = prefix_ + "-" + static_cast<char>('a' + i);
      hosts_[static_cast<std::size_t>(i)] = host;
      ip({"netns", "add", host});
      created_.push_back(host);
      ip({"-n", host, "link", "set", "lo", "up"});
      // Both ends are born inside the namespaces: the machine's own never sees them.
      const std::string port = "port" + std::to_string(i);
      ip({"-n", bridge_, "link", "add", port, "type", "veth", "peer", "name", kInterface, "netns", host});
      ip({"-n", bridge_, "link", "set", port, "master", "br0", "up"});
      ip({"-n", host, "addr", "add", address(i) + "/24", "dev", kInterface});
      ip({"-n", host, "link", "set", kInterface, "up"});
    }
  } catch (...) {
    remove_all();
    throw;
  }
}

NetnsTopology::~NetnsTopology() { remove_all(); }

void NetnsTopology::remove_all() noexcept {
  for (auto it = created_.rbegin(); it != created_.rend(); ++it) {
    std::string output;
    try {
      if (run_ip({"netns", "del", *it}, output) != 0)
        std::fprintf(stderr, "quell-launch: could not remove network namespace %s: %s", it->c_str(), output.c_str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "quell-launch: could not remove network namespace %s: %s\n", it->c_str(), e.what());
    }
  }
  created_.clear();
}

std::vector<std::string> NetnsTopology::inside(int index, const std::vector<std::string>& argv) const {
  std::vector<std::string> out{kIp, "netns", "exec", host(index)};
  out.insert(out.end(), argv.begin(), argv.end());
  return out;
}

std::vector<std::string> NetnsTopology::existing(const std::string& prefix) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/run/netns", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) == 0) names.push_back(name);
  }
  return names;
}

}  // namespace quell::launcher
