#include "quell/app/launch_run.hpp"

#include <cstdio>

#include "quell/app/learning_db.hpp"
#include "quell/app/output.hpp"

namespace quell::app {

using namespace campaign;  // the core this application runs

namespace {
// Run `trial.index` of an interrupted launch is stored: it is replayed, not executed (the
// baseline, run 0, is always executed: φ needs its signals).
bool is_stored(const Trial& trial, const std::vector<RunRecord>& history) {
  return trial.index > 0 && trial.index < history.size();
}

// The run of `trial`: the stored one of an interrupted launch (replayed), or executed. The
// baseline is always executed (φ needs its samples) and must reproduce its stored digest.
RunRecord run_one(Campaign& campaign, const Trial& trial, const TrialExecutor& execute,
                  const std::vector<RunRecord>& history) {
  if (is_stored(trial, history)) {
    try {
      return campaign.replay(history[trial.index]);
    } catch (const StoredRunRefused& e) {
      throw std::runtime_error(std::string("learning.db: ") + e.what());
    }
  }
  RunRecord r = campaign.observe(execute(trial));
  if (r.index == 0 && !history.empty() && history[0].accel_sha256 != r.accel_sha256) {
    throw std::runtime_error("learning.db: the baseline no longer gives the stored digest (" +
                             history[0].accel_sha256.substr(0, 16) + "..., now " + r.accel_sha256.substr(0, 16) +
                             "...): the plant, servo or accelerometer changed since the interrupted launch");
  }
  return r;
}
}  // namespace

std::vector<RunRecord> run_launch(const LaunchConfig& config, Campaign& campaign, const TrialExecutor& execute,
                                  const std::function<void(const RunRecord&)>& published) {
  LearningDb db = config.resume
                      ? LearningDb::resume(config.out_dir, config.fingerprint)
                      : LearningDb::create(config.out_dir, config.fingerprint, config.description, config.flags_json);
  const std::vector<RunRecord>& history = db.stored_runs();
  if (config.resume) std::printf("resuming %s: %zu runs stored\n", config.out_dir.c_str(), history.size());
  // summary.json holds no samples, and runs keeps none once a run's CSV is written: a long
  // launch's memory stays flat (docs/performance.md).
  std::vector<RunRecord> runs;
  while (const auto trial = campaign.next()) {
    const bool replayed = is_stored(*trial, history);
    RunRecord r = run_one(campaign, *trial, execute, history);
    if (!replayed) {
      write_run_csv(config.out_dir, r, config.campaign.dt_s);
      db.append(r);  // the commit point: a run is complete once stored
    }
    if (replayed) std::printf("(stored) ");
    print_run(r);
    // Not clear(): that keeps the buffer, 24 B per tick of every run for the whole launch.
    std::vector<Vector3>().swap(r.samples);
    runs.push_back(std::move(r));
    write_summary(config.out_dir, config.campaign, campaign, runs, false);
    if (published) published(runs.back());
  }
  db.finish();
  write_summary(config.out_dir, config.campaign, campaign, runs, true);
  print_table(runs, campaign, config.out_dir);
  return runs;
}

}  // namespace quell::app
