// One launch per output folder: two launches writing runs and learning.db into one folder
// would interleave their trials (SQLite serialises each transaction, not a whole launch).
#pragma once

#include <string>

namespace quell::launcher {

// Holds an exclusive flock(2) on DIR/.quell-launch.lock (holding this process's pid) for its
// life; the kernel drops it when the process ends however it ends, so nothing stale remains.
class FolderLock {
 public:
  // Creates DIR if needed. Throws ConfigError naming the holder's pid when DIR is in use.
  explicit FolderLock(const std::string& dir);
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock();

  static constexpr const char* kFileName = ".quell-launch.lock";

 private:
  int fd_ = -1;
};

}  // namespace quell::launcher
