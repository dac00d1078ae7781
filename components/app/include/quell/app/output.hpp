// The output files of a launch (docs/architecture.md "Outputs of a launch"): summary.json and
// runs/NNN-MODE.csv.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "quell/campaign/campaign.hpp"
#include "quell/shaper/shaper_file.hpp"

namespace quell::app {

struct CampaignResult {
  std::optional<double> M_none, M_ist, M_tvist, M_list, M_mlist;
  uint32_t list_trials = 0, mlist_trials = 0;
  std::optional<uint32_t> mlist_trials_to_10pct;  // MLIST's trials until within 10 % of its final M
  std::optional<double> mlist_duration_s;         // the final MLIST shaper's last impulse time
  std::optional<double> mlist_settling_s;         // its final trial's settling_s
  std::optional<std::string> best_fixed;          // the mode of the lowest M among the fixed shapers
  std::optional<double> M_best_fixed;
};
CampaignResult result_of(const std::vector<campaign::RunRecord>& runs);

// The last run of each mode but the baseline, in the launch's order: each mode's final shaper.
std::vector<const campaign::RunRecord*> final_runs(const std::vector<campaign::RunRecord>& runs);
// The launch's best shaper as shaper.toml holds it: the final run of lowest M among the modes
// whose shaper is a fixed sequence of impulses (not the baseline, not TVIST, whose T2 varies
// along the move); none before such a run.
std::optional<shaper::ShaperFile> best_shaper(const std::vector<campaign::RunRecord>& runs);

// A run as summary.json and learning.db hold it (no samples); doubles round-trip exactly.
nlohmann::json run_to_json(const campaign::RunRecord& run);
campaign::RunRecord run_from_json(const nlohmann::json& json);  // throws nlohmann::json::exception

// summary.json's text: exactly json::dump(2) of {config, identified, result, runs}, written one
// run at a time (no tree or string of the whole).
void write_summary_json(std::ostream& out, const nlohmann::json& config, const nlohmann::json& identified,
                        const nlohmann::json& result, const std::vector<campaign::RunRecord>& runs);
// Writes DIR/summary.json, and DIR/shaper.toml once there is a best shaper (each atomically: a
// temporary file renamed into place). `finished`: every run of the launch is in (result.finished).
void write_summary(const std::string& dir, const campaign::CampaignConfig& config, const campaign::Campaign& campaign,
                   const std::vector<campaign::RunRecord>& runs, bool finished);
// The same with the config block given, and shaper.toml only `with_shaper_file` (quell-learn's
// state writes its own config, and its shaper files itself).
void write_summary(const std::string& dir, const nlohmann::json& config, const campaign::Campaign& campaign,
                   const std::vector<campaign::RunRecord>& runs, bool finished, bool with_shaper_file);
// The line printed per run, and the final table (stdout): the modes identified, then the
// decision table.
void print_run(const campaign::RunRecord& run);
void print_table(const std::vector<campaign::RunRecord>& runs, const campaign::Campaign& campaign,
                 const std::string& out_dir);
// The decision table: each mode's final run (the baseline first) with its M, M over M_none,
// the vibration it takes away, the delay its shaper adds and its trials; then the recommended
// shaper and where shaper.toml holds it.
void print_decision(const std::vector<campaign::RunRecord>& runs, const std::string& out_dir);
// The delay a run's shaper adds to the move: its latest impulse over the axes (nullopt for
// TVIST, whose second impulse's time varies along the move).
std::optional<double> added_delay_s(const campaign::RunRecord& run);

// A run's CSV text: header t,ax,ay,az, one row per raw sample [m/s²], each value exact.
std::string run_csv(const std::vector<campaign::Vector3>& samples, double dt_s);
// Writes DIR/runs/NNN-MODE.csv (run_csv of the run's samples).
void write_run_csv(const std::string& dir, const campaign::RunRecord& run, double dt_s);
// Where write_run_csv puts a run's CSV: DIR/runs/NNN-MODE.csv.
std::filesystem::path run_csv_path(const std::string& dir, const campaign::RunRecord& run);

}  // namespace quell::app
