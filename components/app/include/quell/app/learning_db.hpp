// learning.db (docs/architecture.md "Outputs of a launch", docs/learning.md "learning.db"): every trial of a launch as
// it completes, in SQLite (WAL, synchronous FULL, one transaction per trial), so that a launch stopped at any point
// (kill -9 included) loses no completed trial and `--resume DIR` continues it.
//
//   launch(key, value)   fingerprint, description (what the fingerprint covers, one line per
//                        item), flags (the launch's command line as JSON), state running|finished
//   runs(idx, mode, trial, M, M_axis1..3, A1_1..3, T2_1..3, phi1..3, rule1..3, accel_sha256,
//        record, samples)  one row per run; `record` is the run as JSON (exact doubles), the
//                        columns are for people and tools that query it; `samples` holds an
//                        MLIST run's raw Acceleration (its learner reads every trial's signal
//                        again on a resume), IEEE doubles little-endian, ax ay az per tick
//
// PRAGMA application_id marks the file as Quell's and user_version its schema; anything else
// is refused with a clear error, and a file that is refused is never written.
#pragma once

#include <sqlite3.h>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "quell/campaign/campaign.hpp"

namespace quell::app {

class LearningDbError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct StoredLaunch {
  std::string fingerprint, description, flags;
  bool finished = false;
  std::vector<campaign::RunRecord> runs;  // in index order, with samples for MLIST runs only
};

class LearningDb {
 public:
  static constexpr const char* kFileName = "learning.db";

  // Reads DIR/learning.db without writing it; nullopt when there is none. Throws
  // LearningDbError when it is not Quell's, corrupt, locked, or of another schema, except a
  // finished launch of an older schema: that is returned finished, without its runs, so that
  // a new launch may replace it.
  static std::optional<StoredLaunch> inspect(const std::string& dir);
  // Deletes DIR/learning.db and its -wal, -shm files (a finished launch's, being replaced).
  static void remove(const std::string& dir);
  // A new launch's database; DIR/learning.db must not exist.
  static LearningDb create(const std::string& dir, const std::string& fingerprint, const std::string& description,
                           const std::string& flags);
  // An unfinished launch's database, to continue it: its fingerprint must be `fingerprint`.
  // Its runs, read on the way, are stored_runs().
  static LearningDb resume(const std::string& dir, const std::string& fingerprint);

  LearningDb(LearningDb&& other) noexcept;
  LearningDb& operator=(LearningDb&&) = delete;
  LearningDb(const LearningDb&) = delete;
  ~LearningDb();

  // Stores one run in one transaction (a run stored already is replaced by the same run), with
  // its samples when MLIST's learner needs them again or `with_samples` (quell-learn keeps
  // every recording: it has no plant to run the baseline again).
  void append(const campaign::RunRecord& run, bool with_samples = false);
  // Marks the launch finished: a new launch into DIR may then replace it.
  void finish();

  // The runs stored when the database was opened with resume() (none after create()).
  [[nodiscard]] const std::vector<campaign::RunRecord>& stored_runs() const noexcept { return stored_runs_; }

 private:
  explicit LearningDb(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}
  void exec(const char* sql);
  sqlite3* db_;
  std::string path_;
  std::vector<campaign::RunRecord> stored_runs_;
};

}  // namespace quell::app
