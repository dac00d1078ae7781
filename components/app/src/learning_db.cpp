#include "quell/app/learning_db.hpp"

#include <bit>
#include <cstring>
#include <filesystem>
#include <memory>

#include "quell/app/output.hpp"

namespace quell::app {

using namespace campaign;  // the core this application runs

namespace {

constexpr int kApplicationId = 0x5155454C;  // "QUEL"
constexpr int kSchemaVersion = 3;           // 2: each run's record carries M_arm; 3: MLIST runs keep their samples
constexpr int kBusyTimeoutMs = 2000;

// A learner that reads its trials' signals again on a resume (the table's learns_from_samples), but for the final
// one's.
bool needs_samples(const RunRecord& r) {
  const ModeInfo* m = find_mode(r.mode);
  // MLIST's final run (its best shaper measured) is learned from by nothing.
  return m != nullptr && m->learns_from_samples && !(r.mlist && r.mlist->step == MlistStep::kBest);
}

std::string path_in(const std::string& dir) { return (std::filesystem::path(dir) / LearningDb::kFileName).string(); }

[[noreturn]] void fail(sqlite3* db, const std::string& path, const std::string& what) {
  const int code = db ? sqlite3_errcode(db) : SQLITE_ERROR;
  std::string reason = db ? sqlite3_errmsg(db) : "cannot open";
  if (code == SQLITE_BUSY || code == SQLITE_LOCKED)
    reason = "locked by another process (is a launch still running into this folder?)";
  if (code == SQLITE_NOTADB || code == SQLITE_CORRUPT) reason = "not a database, or corrupt (" + reason + ")";
  if (code == SQLITE_FULL) reason = "No space left on device (" + reason + "): the runs stored so far are kept";
  throw LearningDbError(path + ": " + what + ": " + reason);
}

struct Statement {
  Statement(sqlite3* db, const std::string& path, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &s, nullptr) != SQLITE_OK) fail(db, path, "cannot read");
  }
  ~Statement() { sqlite3_finalize(s); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  sqlite3* db_;
  sqlite3_stmt* s = nullptr;
};

int pragma_int(sqlite3* db, const std::string& path, const char* sql) {
  Statement st(db, path, sql);
  if (sqlite3_step(st.s) != SQLITE_ROW) fail(db, path, "cannot read");
  return sqlite3_column_int(st.s, 0);
}

std::string text_column(sqlite3_stmt* s, int column) {
  const unsigned char* t = sqlite3_column_text(s, column);
  return t ? reinterpret_cast<const char*>(t) : "";
}

sqlite3* open(const std::string& path, int flags, const std::string& what) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, flags, nullptr) != SQLITE_OK) {
    std::string reason = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw LearningDbError(path + ": " + what + ": " + reason);
  }
  sqlite3_busy_timeout(db, kBusyTimeoutMs);
  return db;
}

// Checks that `db` is a Quell learning database; its schema version. An older Quell's launch:
// its runs are not read, but a finished one may be replaced (its launch table is the same in
// every version); an unfinished one cannot be resumed (`older` says which, nullopt: this schema).
std::optional<StoredLaunch> older_schema(sqlite3* db, const std::string& path) {
  const int application = pragma_int(db, path, "PRAGMA application_id");
  if (application != kApplicationId) {
    throw LearningDbError(path + ": not a Quell learning database (application_id " + std::to_string(application) +
                          "); it was left untouched: choose another --out");
  }
  const int version = pragma_int(db, path, "PRAGMA user_version");
  if (version == kSchemaVersion) return std::nullopt;
  const std::string other_version = path + ": schema version " + std::to_string(version) +
                                    ", this Quell reads version " + std::to_string(kSchemaVersion) +
                                    "; it was left untouched: choose another --out";
  if (!(version > 0 && version < kSchemaVersion)) throw LearningDbError(other_version);
  if (sqlite3_exec(db, "SELECT key, value FROM launch LIMIT 0", nullptr, nullptr, nullptr) != SQLITE_OK)
    throw LearningDbError(other_version);
  Statement st(db, path, "SELECT value FROM launch WHERE key = 'state'");
  StoredLaunch out;
  out.finished = sqlite3_step(st.s) == SQLITE_ROW && text_column(st.s, 0) == "finished";
  if (!out.finished) throw LearningDbError(other_version + " (its launch is unfinished: only that version resumes it)");
  return out;
}

// The launch table: fingerprint, description, flags, state.
void read_launch_table(sqlite3* db, const std::string& path, StoredLaunch& out) {
  Statement st(db, path, "SELECT key, value FROM launch");
  int rc;
  while ((rc = sqlite3_step(st.s)) == SQLITE_ROW) {
    const std::string key = text_column(st.s, 0), value = text_column(st.s, 1);
    if (key == "fingerprint") out.fingerprint = value;
    if (key == "description") out.description = value;
    if (key == "flags") out.flags = value;
    if (key == "state") out.finished = value == "finished";
  }
  if (rc != SQLITE_DONE) fail(db, path, "cannot read");
  if (out.fingerprint.empty())
    throw LearningDbError(path + ": the launch table has no fingerprint: not written by Quell");
}

// A run's samples from its blob (a learner that reads the signals again needs them), checked
// against the run's own digest.
void read_samples(sqlite3_stmt* st, int column, const std::string& path, RunRecord& r) {
  const auto bytes = static_cast<std::size_t>(sqlite3_column_bytes(st, column));
  const void* blob = sqlite3_column_blob(st, column);
  if (bytes % sizeof(Vector3) != 0)
    throw LearningDbError(path + ": run " + std::to_string(r.index) + ": its samples are cut short");
  r.samples.resize(bytes / sizeof(Vector3));
  for (std::size_t n = 0; n < r.samples.size(); ++n)
    std::memcpy(r.samples[n].data(), static_cast<const char*>(blob) + n * sizeof(Vector3), sizeof(Vector3));
  if (accel_digest(r.samples) != r.accel_sha256) {
    throw LearningDbError(path + ": run " + std::to_string(r.index) +
                          ": its samples do not give its digest (the file was altered)");
  }
}

// Checks that `db` is a Quell learning database of this schema and reads it.
StoredLaunch read_launch(sqlite3* db, const std::string& path) {
  if (auto older = older_schema(db, path)) return *older;
  StoredLaunch out;
  read_launch_table(db, path, out);
  Statement st(db, path, "SELECT idx, record, samples FROM runs ORDER BY idx");
  int rc;
  while ((rc = sqlite3_step(st.s)) == SQLITE_ROW) {
    const auto idx = static_cast<uint32_t>(sqlite3_column_int64(st.s, 0));
    if (idx != out.runs.size()) {
      throw LearningDbError(path + ": run " + std::to_string(out.runs.size()) + " is missing (found run " +
                            std::to_string(idx) + ")");
    }
    try {
      out.runs.push_back(run_from_json(nlohmann::json::parse(text_column(st.s, 1))));
    } catch (const std::exception& e) {
      throw LearningDbError(path + ": run " + std::to_string(idx) + " cannot be read: " + e.what());
    }
    const bool blob = sqlite3_column_type(st.s, 2) == SQLITE_BLOB;
    if (needs_samples(out.runs.back()) && !blob) {
      throw LearningDbError(path + ": MLIST run " + std::to_string(idx) +
                            " has no samples: its learner cannot be replayed (the file was altered)");
    }
    if (blob) read_samples(st.s, 2, path, out.runs.back());
  }
  if (rc != SQLITE_DONE) fail(db, path, "cannot read");
  return out;
}

}  // namespace

std::optional<StoredLaunch> LearningDb::inspect(const std::string& dir) {
  const std::string path = path_in(dir);
  if (!std::filesystem::exists(path)) return std::nullopt;
  sqlite3* raw = open(path, SQLITE_OPEN_READONLY, "cannot open");
  std::unique_ptr<sqlite3, decltype(&sqlite3_close)> db(raw, &sqlite3_close);
  return read_launch(db.get(), path);
}

void LearningDb::remove(const std::string& dir) {
  const std::string path = path_in(dir);
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path + suffix);
}

LearningDb LearningDb::create(const std::string& dir, const std::string& fingerprint, const std::string& description,
                              const std::string& flags) {
  std::filesystem::create_directories(dir);
  const std::string path = path_in(dir);
  if (std::filesystem::exists(path)) throw LearningDbError(path + ": exists already (a new launch needs a fresh one)");
  LearningDb db(open(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, "cannot create"), path);
  db.exec("PRAGMA journal_mode=WAL");
  db.exec("PRAGMA synchronous=FULL");
  db.exec("BEGIN IMMEDIATE");
  db.exec(("PRAGMA application_id=" + std::to_string(kApplicationId)).c_str());
  db.exec(("PRAGMA user_version=" + std::to_string(kSchemaVersion)).c_str());
  db.exec("CREATE TABLE launch (key TEXT PRIMARY KEY, value TEXT NOT NULL)");
  db.exec(
      "CREATE TABLE runs (idx INTEGER PRIMARY KEY, mode TEXT NOT NULL, trial INTEGER NOT NULL, M REAL NOT NULL,"
      " M_axis1 REAL, M_axis2 REAL, M_axis3 REAL, A1_1 REAL, A1_2 REAL, A1_3 REAL, T2_1 REAL, T2_2 REAL, T2_3 REAL,"
      " phi1 REAL, phi2 REAL, phi3 REAL, rule1 TEXT, rule2 TEXT, rule3 TEXT, accel_sha256 TEXT NOT NULL,"
      " record TEXT NOT NULL, samples BLOB)");
  Statement st(db.db_, path, "INSERT INTO launch (key, value) VALUES (?1, ?2)");
  for (const auto& [key, value] : {std::pair<const char*, std::string>{"fingerprint", fingerprint},
                                   {"description", description},
                                   {"flags", flags},
                                   {"state", "running"}}) {
    sqlite3_bind_text(st.s, 1, key, -1, SQLITE_STATIC);
    sqlite3_bind_text(st.s, 2, value.c_str(), -1, SQLITE_TRANSIENT);
    if (sqlite3_step(st.s) != SQLITE_DONE) fail(db.db_, path, "cannot write");
    sqlite3_reset(st.s);
  }
  db.exec("COMMIT");
  return db;
}

LearningDb LearningDb::resume(const std::string& dir, const std::string& fingerprint) {
  const std::string path = path_in(dir);
  if (!std::filesystem::exists(path)) throw LearningDbError(path + ": there is no launch to resume in " + dir);
  auto stored = inspect(dir);
  if (stored->finished) {  // inspect() returns an older schema's launch only when finished
    throw LearningDbError(path + ": holds no unfinished launch of this Quell to resume; it was left untouched");
  }
  if (stored->fingerprint != fingerprint) {
    throw LearningDbError(path +
                          ": from another configuration, or from a Quell whose runs differ (the fingerprints differ); "
                          "it was left untouched");
  }
  LearningDb db(open(path, SQLITE_OPEN_READWRITE, "cannot open"), path);
  db.exec("PRAGMA synchronous=FULL");
  db.stored_runs_ = std::move(stored->runs);
  return db;
}

LearningDb::LearningDb(LearningDb&& other) noexcept
    : db_(other.db_), path_(std::move(other.path_)), stored_runs_(std::move(other.stored_runs_)) {
  other.db_ = nullptr;
}

LearningDb::~LearningDb() { sqlite3_close(db_); }

void LearningDb::exec(const char* sql) {
  char* message = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &message) != SQLITE_OK) {
    sqlite3_free(message);  // the same text as sqlite3_errmsg, which fail() gives
    fail(db_, path_, "cannot write");
  }
}

void LearningDb::append(const RunRecord& r, bool with_samples) {
  exec("BEGIN IMMEDIATE");
  try {
    Statement st(
        db_, path_,
        "INSERT OR REPLACE INTO runs VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16,"
        " ?17, ?18, ?19, ?20, ?21, ?22)");
    sqlite3_bind_int64(st.s, 1, r.index);
    sqlite3_bind_text(st.s, 2, r.mode.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_int64(st.s, 3, r.trial);
    sqlite3_bind_double(st.s, 4, r.M);
    for (int i = 0; i < 3; ++i) {
      sqlite3_bind_double(st.s, 5 + i, r.M_axis[i]);
      const ShaperRecord sh = record_of(r.shaper[i]);
      if (sh.A.size() == 2 && sh.T.size() == 2) {
        sqlite3_bind_double(st.s, 8 + i, sh.A[0]);
        sqlite3_bind_double(st.s, 11 + i, sh.T[1]);
      }
      if (r.phi) sqlite3_bind_double(st.s, 14 + i, (*r.phi)[i]);
      if (r.rule) sqlite3_bind_text(st.s, 17 + i, rule_name((*r.rule)[i]), -1, SQLITE_STATIC);
    }
    sqlite3_bind_text(st.s, 20, r.accel_sha256.c_str(), -1, SQLITE_TRANSIENT);
    const std::string record = run_to_json(r).dump();
    sqlite3_bind_text(st.s, 21, record.c_str(), -1, SQLITE_TRANSIENT);
    // The samples as the digest reads them: IEEE doubles, little-endian, ax ay az per tick.
    static_assert(std::endian::native == std::endian::little && sizeof(Vector3) == 3 * sizeof(double));
    if (needs_samples(r) && r.samples.empty())
      throw LearningDbError(path_ + ": MLIST run " + std::to_string(r.index) + " came without its samples");
    if (needs_samples(r) || (with_samples && !r.samples.empty())) {
      sqlite3_bind_blob64(st.s, 22, r.samples.data(), r.samples.size() * sizeof(Vector3), SQLITE_TRANSIENT);
    }
    if (sqlite3_step(st.s) != SQLITE_DONE) fail(db_, path_, "cannot write run " + std::to_string(r.index));
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  exec("COMMIT");
}

void LearningDb::finish() { exec("UPDATE launch SET value = 'finished' WHERE key = 'state'"); }

}  // namespace quell::app
