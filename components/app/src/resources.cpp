#include "quell/app/resources.hpp"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace quell::app {

namespace {

namespace fs = std::filesystem;

fs::path executable_dir() {
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  if (error) throw std::runtime_error("cannot read /proc/self/exe: " + error.message());
  return exe.parent_path();
}

// A path that cannot be resolved (a build tree another user's folder hides) is inside nothing.
bool inside(const fs::path& path, const fs::path& dir) {
  std::error_code error;
  const fs::path p = fs::weakly_canonical(path, error);
  if (error || p.empty()) return false;
  const fs::path d = fs::weakly_canonical(dir, error);
  if (error || d.empty()) return false;
  const auto [end, _] = std::mismatch(d.begin(), d.end(), p.begin(), p.end());
  return end == d.end();
}

// WHERE: the folder an installed command looks in, as the install lays it out.
std::string existing(const fs::path& path, const char* what, const char* where) {
  std::error_code error;
  if (!fs::exists(path, error)) {
    throw std::runtime_error(std::string(what) + " " + path.string() + " is missing (" +
                             (installed() ? "this command runs as installed, " + std::string(where) +
                                                ": an incomplete install, or a build tree moved from " QUELL_BUILD_ROOT
                                                "?"
                                          : std::string("this command runs from the build tree " QUELL_BUILD_ROOT)) +
                             ")");
  }
  return path.string();
}

}  // namespace

bool installed() {
  // The folders the build puts its executables in; an install may lie elsewhere inside the
  // build tree (tests/install/check installs into it).
  static const bool value = [] {
    const fs::path exe = executable_dir(), root = QUELL_BUILD_ROOT;
    return !inside(exe, root / "deploy") && !inside(exe, root / "components") && !inside(exe, root / "tests");
  }();
  return value;
}

std::string deploy_file(const std::string& name) {
  const fs::path dir = installed() ? executable_dir() / QUELL_INSTALL_DATA_FROM_BIN : fs::path(QUELL_DEPLOY_DIR);
  return existing((dir / name).lexically_normal(), "the launch's file",
                  "its files in " QUELL_INSTALL_DATA_FROM_BIN " from its own folder");
}

std::string command_file(const std::string& build_path, const std::string& installed_name) {
  return existing(installed() ? executable_dir() / installed_name : fs::path(build_path), "the command",
                  "its commands beside it");
}

std::string node_file(const std::string& build_path) {
  const fs::path installed_path = executable_dir() / QUELL_INSTALL_NODES_FROM_BIN / fs::path(build_path).filename();
  return existing(installed() ? installed_path.lexically_normal() : fs::path(build_path), "the node",
                  "its nodes in " QUELL_INSTALL_NODES_FROM_BIN " from its own folder");
}

}  // namespace quell::app
