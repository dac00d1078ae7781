// One launch per output folder, one quell-learn call per state: two writing runs and learning.db
// into one folder would interleave them (SQLite serialises each transaction, not a whole launch).
#pragma once

#include <string>

namespace quell::launcher {

// Holds an exclusive flock(2) on DIR/.quell-launch.lock (holding this process's pid) for its
// life; the kernel drops it when the process ends however it ends, so nothing stale remains.
class FolderLock {
 public:
  // Creates DIR if needed. Throws ConfigError naming the holder's pid when DIR is in use;
  // FLAG names the folder in messages ("--out", "--state"), USER what holds it ("launch").
  explicit FolderLock(const std::string& dir, const std::string& flag = "--out", const std::string& user = "launch");
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock();

  static constexpr const char* kFileName = ".quell-launch.lock";

 private:
  int fd_ = -1;
};

}  // namespace quell::launcher
