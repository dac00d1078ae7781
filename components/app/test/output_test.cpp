#include "quell/app/output.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace quell::app {
namespace {

using namespace campaign;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  return cells;
}

TEST(RunCsv, EverySampleReadsBackToTheSameDouble) {
  const auto dir = std::filesystem::temp_directory_path() / ("quell-output-test-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  RunRecord run;
  run.index = 7;
  run.mode = "zvd";
  run.samples = {{0.0718260498046875, -0.033518823242187495, 9.8928412597656248},
                 {1.0 / 3.0, -2.0 / 7.0, 1e-300},
                 {std::numeric_limits<double>::denorm_min(), -0.0, 123456789.125},
                 {std::nextafter(9.81, 10.0), -std::numeric_limits<double>::max(), 0.1}};
  write_run_csv(dir.string(), run, 1e-3);
  std::ifstream csv(dir / "runs" / "007-zvd.csv");
  ASSERT_TRUE(csv) << "runs/NNN-MODE.csv";
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "t,ax,ay,az");
  for (std::size_t n = 0; n < run.samples.size(); ++n) {
    ASSERT_TRUE(std::getline(csv, line)) << "row " << n;
    const auto cells = split(line);
    ASSERT_EQ(cells.size(), 4u) << line;
    char t[16];
    std::snprintf(t, sizeof t, "%.6f", static_cast<double>(n) * 1e-3);
    EXPECT_EQ(cells[0], t) << "t with 6 decimals";
    for (int i = 0; i < 3; ++i) {
      const double back = std::strtod(cells[1 + i].c_str(), nullptr);
      EXPECT_EQ(std::signbit(back), std::signbit(run.samples[n][i])) << cells[1 + i];
      EXPECT_EQ(back, run.samples[n][i]) << "row " << n << " column " << i << ": " << cells[1 + i];
    }
  }
  EXPECT_FALSE(std::getline(csv, line)) << "one row per sample";
  std::filesystem::remove_all(dir);
}

// summary.json is written a run at a time: its text must be what the whole tree's dump(2) is.
TEST(SummaryJson, IsTheWholeTreesDumpWrittenARunAtATime) {
  const nlohmann::json config = {{"trajectory", "2"}, {"payload_kg", 120.0}, {"modes", {"none", "list"}}};
  const nlohmann::json identified = {nullptr, {{"frequency_hz", 5.7}, {"damping_ratio", 0.05}}, nullptr};
  const nlohmann::json result = {{"M_none", 2.5}, {"M_list", nullptr}, {"list_trials", 3}};
  for (const std::size_t count : {0, 1, 3}) {
    std::vector<RunRecord> runs;
    for (std::size_t k = 0; k < count; ++k) {
      RunRecord r;
      r.index = static_cast<uint32_t>(k);
      r.mode = k == 0 ? "none" : "list";
      r.M = 0.1 * static_cast<double>(k + 1);
      r.accel_sha256 = "ab\"c\nd";  // escapes stay on their line
      r.shaper[1] = Shaper::of(ShaperType::kList, {{0.55, 0.0}, {0.45, 0.087}});
      runs.push_back(r);
    }
    nlohmann::json all_runs = nlohmann::json::array();
    for (const auto& r : runs) all_runs.push_back(run_to_json(r));
    const nlohmann::json whole = {
        {"config", config}, {"identified", identified}, {"result", result}, {"runs", all_runs}};
    std::ostringstream streamed;
    write_summary_json(streamed, config, identified, result, runs);
    EXPECT_EQ(streamed.str(), whole.dump(2) + "\n") << count << " runs";
  }
}

// A run reads back from its JSON (learning.db's record) exactly, MLIST's fields included; the
// result block names the best fixed shaper and MLIST's trials, delay and settling.
TEST(RunJson, AnMlistRunRoundTripsAndTheResultSummarisesIt) {
  std::vector<RunRecord> runs(5);
  const char* modes[] = {"none", "zvd", "3hump_ei", "mlist", "mlist"};
  const double Ms[] = {2.0, 0.5, 0.4, 0.25, 0.2};
  for (std::size_t k = 0; k < runs.size(); ++k) {
    runs[k].index = static_cast<uint32_t>(k);
    runs[k].mode = modes[k];
    runs[k].M = Ms[k];
    runs[k].settling_s = 0.1 * static_cast<double>(k);
  }
  for (std::size_t k : {3U, 4U}) {
    for (int i : {1, 2}) {
      runs[k].shaper[i] = Shaper::of(
          ShaperType::kMlist, {{0.3, 0.0}, {0.1 + 1e-17, 0.006}, {0.6 - 1e-17, 0.348 + 0.01 * static_cast<double>(k)}});
    }
  }
  runs[3].mlist = MlistRecord{MlistStep::kFit, 0.1234567890123, std::nullopt};
  runs[4].mlist = MlistRecord{MlistStep::kBest, 0.21, 0.0625};
  for (const auto& r : runs) {
    const RunRecord back = run_from_json(nlohmann::json::parse(run_to_json(r).dump()));
    EXPECT_EQ(run_to_json(back), run_to_json(r));
    EXPECT_EQ(back.settling_s, r.settling_s);
    ASSERT_EQ(back.mlist.has_value(), r.mlist.has_value());
    if (r.mlist) {
      EXPECT_EQ(back.mlist->step, r.mlist->step);
      EXPECT_EQ(back.mlist->predicted_M, r.mlist->predicted_M);
      EXPECT_EQ(back.mlist->trust_radius, r.mlist->trust_radius);
    }
  }
  const CampaignResult res = result_of(runs);
  EXPECT_EQ(res.M_mlist, 0.2);
  EXPECT_EQ(res.mlist_trials, 2U);
  EXPECT_EQ(res.mlist_trials_to_10pct, 2U);  // 0.25 > 1.1 × 0.2
  EXPECT_EQ(res.mlist_duration_s, 0.348 + 0.04);
  EXPECT_EQ(res.mlist_settling_s, 0.4);
  EXPECT_EQ(res.best_fixed, "3hump_ei");
  EXPECT_EQ(res.M_best_fixed, 0.4);
}

// shaper.toml's shaper: each mode's last run is its final one; the lowest M among them wins,
// TVIST excepted (its T2 varies along the move, no fixed impulses hold it), and the baseline is
// never one.
TEST(BestShaper, TheLowestFinalRunOfAFixedSequence) {
  auto run = [](const std::string& mode, double M, double a1) {
    RunRecord r;
    r.mode = mode;
    r.M = M;
    for (auto& a : r.shaper) a = Shaper::of(shaper_type_of(mode), {{a1, 0.0}, {1 - a1, 0.1}});
    return r;
  };
  std::vector<RunRecord> runs{run("none", 1.0, 1.0), run("tvist", 0.05, 0.6), run("zv", 0.3, 0.55),
                              run("list", 0.1, 0.7), run("list", 0.2, 0.75)};
  EXPECT_FALSE(best_shaper({runs[0], runs[1]})) << "neither the baseline nor TVIST";
  ASSERT_EQ(final_runs(runs).size(), 3u);
  EXPECT_EQ(final_runs(runs)[2], &runs[4]) << "LIST's final trial is its last run";
  auto best = best_shaper(runs);
  ASSERT_TRUE(best);
  EXPECT_EQ(best->mode, "list") << "0.2 (LIST's final run), not 0.1 (an earlier trial)";
  EXPECT_EQ(best->M_m_s, 0.2);
  EXPECT_EQ(best->M_over_M_none, 0.2);
  EXPECT_EQ(best->axes[1][0].amplitude, 0.75);
  runs.push_back(run("zvd", 0.15, 0.5));
  EXPECT_EQ(best_shaper(runs)->mode, "zvd");
}

}  // namespace
}  // namespace quell::app
