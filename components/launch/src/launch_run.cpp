#include "quell/launch/launch_run.hpp"

#include <cstdio>

#include "quell/launch/learning_db.hpp"
#include "quell/launch/output.hpp"

namespace quell::launch {

std::vector<RunRecord> run_launch(const LaunchConfig& config, Campaign& campaign, const TrialExecutor& execute,
                                  const std::function<void(const RunRecord&)>& published) {
  LearningDb db = config.resume
                      ? LearningDb::resume(config.out_dir, config.fingerprint)
                      : LearningDb::create(config.out_dir, config.fingerprint, config.description, config.flags_json);
  const std::vector<RunRecord>& history = db.stored_runs();
  if (config.resume) std::printf("resuming %s: %zu runs stored\n", config.out_dir.c_str(), history.size());
  std::vector<RunRecord> so_far;
  const auto runs = campaign.run(
      execute,
      [&](const RunRecord& r, bool replayed) {
        if (!replayed) {
          write_run_csv(config.out_dir, r, config.campaign.dt_s);
          db.append(r);  // the commit point: a run is complete once stored
        }
        if (replayed) std::printf("(stored) ");
        print_run(r);
        // summary.json holds no samples. Not clear(): that keeps the buffer, 24 B per tick of
        // every run for the whole launch.
        RunRecord kept = r;
        std::vector<Vector3>().swap(kept.samples);
        so_far.push_back(std::move(kept));
        write_summary(config.out_dir, config.campaign, campaign, so_far);
        if (published) published(r);
      },
      history);
  write_summary(config.out_dir, config.campaign, campaign, runs);
  db.finish();
  print_table(runs, campaign);
  return runs;
}

}  // namespace quell::launch
