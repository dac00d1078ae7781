#include "quell/app/folder_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "quell/config.hpp"

namespace quell::app {

namespace {

// Whether FD is still the file at PATH: a holder that removed its lock file (a refused call
// cleaning up) leaves a later opener holding a lock on a file nobody else can find.
bool is_file_at(int fd, const std::string& path) {
  struct stat held {};
  struct stat named {};
  return ::fstat(fd, &held) == 0 && ::stat(path.c_str(), &named) == 0 && held.st_dev == named.st_dev &&
         held.st_ino == named.st_ino;
}

}  // namespace

FolderLock::FolderLock(const std::string& dir, const std::string& flag, const std::string& holder) : dir_(dir) {
  const std::string path = (std::filesystem::path(dir) / kFileName).string();
  std::string vanished = "it is removed again and again";  // why the last attempt failed
  for (int attempt = 0; attempt < 8 && fd_ < 0; ++attempt) {
    // A folder that vanishes between these steps (a refused call removing what it made) is
    // made again.
    std::error_code error;
    std::filesystem::create_directories(dir, error);
    if (error == std::errc::no_such_file_or_directory) {
      vanished = error.message();
      continue;
    }
    if (error) throw ConfigError(flag + " " + dir + ": cannot create the folder: " + error.message());
    // Close-on-exec: the components must not inherit the lock and hold it past the launcher.
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0 && errno == ENOENT) {
      vanished = std::strerror(errno);
      continue;
    }
    if (fd < 0) throw ConfigError(flag + " " + dir + ": cannot write into the folder: " + std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int why = errno;
      char text[64] = {};
      const auto n = ::pread(fd, text, sizeof text - 1, 0);
      ::close(fd);
      if (why == EWOULDBLOCK) {
        const std::string who = n > 0 ? " (" + std::string(text, static_cast<std::size_t>(n)) + ")" : std::string();
        throw ConfigError(flag + " " + dir + " is in use" + who + ": wait for it to end" +
                          (flag == "--out" ? ", or choose another --out" : "") + "; nothing was changed");
      }
      throw ConfigError(flag + " " + dir + ": cannot lock " + path + ": " + std::strerror(why));
    }
    if (is_file_at(fd, path)) {
      fd_ = fd;
    } else {
      vanished = "it is removed again and again";
      ::close(fd);  // removed while we waited for it: lock the one now there
    }
  }
  if (fd_ < 0) throw ConfigError(flag + " " + dir + ": cannot lock " + path + ": " + vanished);
  // A holder killed by a signal leaves its text: a later holder that writes none (flock(1)) is
  // then named by it. Quell's own holders always write theirs.
  const std::string who = "pid " + std::to_string(::getpid()) + ", " + holder;
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, who.data(), who.size(), 0) != static_cast<ssize_t>(who.size())) {
    // The lock holds without the text; only a second caller's message is poorer.
  }
}

void FolderLock::release() {
  if (fd_ < 0) return;
  // Emptied first: a later holder that writes nothing is not named by this one's pid.
  if (::ftruncate(fd_, 0) != 0) {
  }
  ::close(fd_);
  fd_ = -1;
}

void FolderLock::remove_made_folders(const std::string& top) {
  const auto folder_path = [](const std::string& p) {
    std::error_code ignored;
    auto path = std::filesystem::absolute(p, ignored).lexically_normal();
    return path.has_filename() ? path : path.parent_path();  // "a/b/" is a/b
  };
  std::error_code error;
  std::filesystem::remove(std::filesystem::path(dir_) / kFileName, error);
  // Non-recursive: a folder that holds anything (another caller's lock file) stays.
  const auto outermost = folder_path(top);
  const auto under_outermost = [&](const std::filesystem::path& folder) {
    const auto [end, _] = std::mismatch(outermost.begin(), outermost.end(), folder.begin(), folder.end());
    return end == outermost.end();
  };
  for (auto folder = folder_path(dir_); under_outermost(folder); folder = folder.parent_path()) {
    if (!std::filesystem::remove(folder, error) || folder == outermost) break;
  }
  release();
}

FolderLock::~FolderLock() { release(); }

}  // namespace quell::app
