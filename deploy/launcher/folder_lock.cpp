#include "folder_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "quell/config.hpp"

namespace quell::launcher {

FolderLock::FolderLock(const std::string& dir, const std::string& flag, const std::string& user) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw ConfigError(flag + " " + dir + ": cannot create the folder: " + error.message());
  const std::string path = (std::filesystem::path(dir) / kFileName).string();
  // Close-on-exec: the components must not inherit the lock and hold it past the launcher.
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw ConfigError(flag + " " + dir + ": cannot write into the folder: " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int why = errno;
    char holder[32] = {};
    const auto n = ::pread(fd_, holder, sizeof holder - 1, 0);
    ::close(fd_);
    fd_ = -1;
    if (why == EWOULDBLOCK) {
      throw ConfigError(flag + " " + dir + " is in use by another " + user + " (pid " +
                        (n > 0 ? std::string(holder, static_cast<std::size_t>(n)) : std::string("unknown")) +
                        "): wait for it to end" + (flag == "--out" ? ", or choose another --out" : "") +
                        "; nothing was changed");
    }
    throw ConfigError(flag + " " + dir + ": cannot lock " + path + ": " + std::strerror(why));
  }
  const std::string pid = std::to_string(::getpid());
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    // The lock holds without the pid; only the message of a second launch is poorer.
  }
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace quell::launcher
