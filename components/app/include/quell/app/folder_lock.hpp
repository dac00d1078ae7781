// One launch per output folder, one quell-learn call per state: two writing runs and learning.db
// into one folder would interleave them (SQLite serialises each transaction, not a whole launch).
#pragma once

#include <string>

namespace quell::app {

// Holds an exclusive flock(2) on DIR/.quell-launch.lock for its life, the file saying who holds
// it ("pid N, quell-learn"); the kernel drops the lock when the process ends however it ends,
// so nothing stale blocks a later call.
class FolderLock {
 public:
  // Creates DIR if needed. Throws ConfigError naming the holder when DIR is in use; FLAG names
  // the folder in messages ("--out", "--resume", "--state"), HOLDER this program.
  FolderLock(const std::string& dir, const std::string& flag, const std::string& holder);
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock();

  // For a folder made only to be refused in: removes the lock file, then DIR and each folder
  // above it up to TOP (the outermost one the caller made), each only if empty; the lock is
  // released.
  void remove_made_folders(const std::string& top);

  static constexpr const char* kFileName = ".quell-launch.lock";

 private:
  void release();
  std::string dir_;
  int fd_ = -1;
};

}  // namespace quell::app
