// The report: quell-report (deploy/report) draws PNG plots and report.md from a launch's outputs; the
// launcher draws it after every launch; bad folders are refused with a clear message.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include <csignal>

#include "process.hpp"

namespace quell::test {
namespace {

using namespace std::chrono_literals;

const char* const kFigures[] = {"fig-compare.png",  "fig-list-trials.png",  "fig-m-per-trial.png",
                                "fig-spectrum.png", "fig-mlist-shaper.png", "fig-delay.png"};

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Width and height from a PNG's IHDR, or {0, 0} when the file is no PNG.
std::pair<uint32_t, uint32_t> png_size(const std::string& path) {
  const std::string b = read_file(path);
  if (b.size() < 24 || b.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0 || b.compare(12, 4, "IHDR") != 0) return {0, 0};
  auto be32 = [&](std::size_t at) {
    uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(b[at + i]);
    return v;
  };
  return {be32(16), be32(20)};
}

std::string format(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4f", v);
  return text;
}

class Report : public ::testing::Test {
 protected:
  DdsIsolation iso = isolate_dds();
  std::string dir = test_dir();

  std::pair<int, std::string> report(const std::vector<std::string>& args, const std::string& name) {
    std::vector<std::string> argv{QUELL_REPORT_BIN};
    argv.insert(argv.end(), args.begin(), args.end());
    Child child(argv, {}, dir + "/" + name + ".log");
    return {child.wait_for(120s).value_or(-1), child.log()};
  }
};

TEST_F(Report, EveryLaunchDrawsItsPlotsAndReportAndDeployReportRedrawsThem) {
  write_launch_config(dir + "/launch.toml", iso.domain, QUELL_DEPLOY_DIR, 0.8);
  const std::string out = dir + "/out";
  Child launch({QUELL_LAUNCH_BIN, "--config", dir + "/launch.toml", "--out", out, "--deployment", "single", "--trials",
                "4", "--plots"},
               {}, dir + "/launch.log");
  ASSERT_EQ(launch.wait_for(300s), 0) << launch.log();
  EXPECT_NE(launch.log().find("report: " + out + "/report.md"), std::string::npos) << launch.log();

  const auto summary = nlohmann::json::parse(std::ifstream(out + "/summary.json"));
  const std::string md = read_file(out + "/report.md");
  for (const char* figure : kFigures) {
    const auto [w, h] = png_size(out + "/" + figure);
    EXPECT_GE(w, 600u) << figure << " is no PNG of a plot's size";
    EXPECT_GE(h, 300u) << figure;
    EXPECT_NE(md.find(std::string("](") + figure + ")"), std::string::npos) << "report.md embeds " << figure;
  }
  // The decision table first, with the recommended shaper and its file; every mode's M and
  // every run's M as summary.json has them.
  const auto decision = md.find("## Decision"), identified = md.find("## Identified");
  ASSERT_NE(decision, std::string::npos) << md;
  EXPECT_LT(decision, identified) << md;
  EXPECT_NE(md.find("**Recommended: " + summary["result"]["recommended"].get<std::string>() + "**"), std::string::npos)
      << md;
  EXPECT_NE(md.find("`" + out + "/shaper.toml`"), std::string::npos) << md;
  EXPECT_TRUE(summary["result"]["finished"].get<bool>());
  EXPECT_EQ(md.find("Unfinished"), std::string::npos) << md;
  for (const char* key : {"M_none", "M_ist", "M_tvist", "M_list", "M_mlist", "M_best_fixed"})
    EXPECT_NE(md.find("| " + format(summary["result"][key].get<double>()) + " |"), std::string::npos) << key << "\n"
                                                                                                      << md;
  for (const auto& run : summary["runs"]) {
    EXPECT_NE(md.find("| " + std::to_string(run["index"].get<int>()) + " | " + run["mode"].get<std::string>() + " | " +
                      format(run["M"].get<double>()) + " |"),
              std::string::npos)
        << "run " << run["index"];
  }

  // Every clipped update says so, as the launcher's run lines do (this launch has some).
  std::size_t clipped = 0, said = 0;
  for (const auto& run : summary["runs"]) {
    if (!run.contains("clipped")) continue;
    for (const auto& c : run["clipped"]) clipped += c.get<bool>() ? 1 : 0;
  }
  for (auto at = md.find("(clipped)"); at != std::string::npos; at = md.find("(clipped)", at + 1)) ++said;
  EXPECT_GT(clipped, 0u) << "the launch no longer clips an update: choose one that does";
  EXPECT_EQ(said, clipped) << md;

  // The report command redraws from the outputs alone.
  for (const char* figure : kFigures) std::filesystem::remove(out + "/" + figure);
  std::filesystem::remove(out + "/report.md");
  const auto [code, log] = report({out}, "redraw");
  ASSERT_EQ(code, 0) << log;
  for (const char* figure : kFigures) EXPECT_GE(png_size(out + "/" + figure).first, 600u) << figure;
  EXPECT_EQ(read_file(out + "/report.md"), md) << "the same outputs give the same report";

  // An unfinished launch's report says so, with how to continue it.
  auto unfinished = summary;
  unfinished["result"]["finished"] = false;
  std::ofstream(out + "/summary.json") << unfinished.dump(2);
  const auto [code_u, log_u] = report({out}, "unfinished");
  ASSERT_EQ(code_u, 0) << log_u;
  EXPECT_NE(read_file(out + "/report.md")
                .find("**Unfinished launch**: " + std::to_string(summary["runs"].size()) + " runs so far"),
            std::string::npos);
  EXPECT_NE(read_file(out + "/report.md").find("`quell-launch --resume " + out + "` continues it"), std::string::npos);
  std::ofstream(out + "/summary.json") << summary.dump(2);

  // A Ctrl-C while it draws: one line, exit 130, no traceback; the figures drawn are kept.
  std::filesystem::remove(out + "/fig-compare.png");
  Child stopped({QUELL_REPORT_BIN, out}, {}, dir + "/stopped.log");
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (!std::filesystem::exists(out + "/fig-compare.png") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(5ms);
  stopped.signal(SIGINT);
  ASSERT_EQ(stopped.wait_for(60s).value_or(-1), 130) << stopped.log();
  EXPECT_NE(stopped.log().find("quell-report: stopped by SIGINT"), std::string::npos) << stopped.log();
  EXPECT_EQ(stopped.log().find("Traceback"), std::string::npos) << stopped.log();
  EXPECT_GE(png_size(out + "/fig-compare.png").first, 600u);
  for (const auto& entry : std::filesystem::directory_iterator(out))
    EXPECT_NE(entry.path().extension(), ".tmp") << entry.path() << " left behind by the stopped report";
}

TEST_F(Report, AFolderThatIsNoLaunchOutputIsRefusedByName) {
  const auto [usage_code, usage] = report({}, "usage");
  EXPECT_EQ(usage_code, 2);
  EXPECT_NE(usage.find("usage: quell-report DIR"), std::string::npos) << usage;

  const std::string empty = dir + "/empty";
  std::filesystem::create_directories(empty);
  const auto [code, log] = report({empty}, "empty");
  EXPECT_EQ(code, 2);
  EXPECT_NE(log.find("holds no summary.json"), std::string::npos) << log;
  EXPECT_TRUE(std::filesystem::is_empty(empty)) << "nothing written";

  const std::string broken = dir + "/broken";
  std::filesystem::create_directories(broken);
  std::ofstream(broken + "/summary.json") << "{\"config\": ";
  const auto [code2, log2] = report({broken}, "broken");
  EXPECT_EQ(code2, 2);
  EXPECT_NE(log2.find("cannot be read as JSON"), std::string::npos) << log2;

  // A launch whose CSV has gone: named, and no report.md half written.
  write_launch_config(dir + "/launch.toml", iso.domain, QUELL_DEPLOY_DIR, 0.8);
  const std::string out = dir + "/out";
  Child launch(
      {QUELL_LAUNCH_BIN, "--config", dir + "/launch.toml", "--out", out, "--deployment", "single", "--mode", "none,zv"},
      {}, dir + "/launch.log");
  ASSERT_EQ(launch.wait_for(300s), 0) << launch.log();
  EXPECT_FALSE(std::filesystem::exists(out + "/report.md")) << "report.plots = false draws nothing";
  std::filesystem::remove(out + "/runs/001-zv.csv");
  const auto [code3, log3] = report({out}, "missing");
  EXPECT_EQ(code3, 2);
  EXPECT_NE(log3.find("runs/001-zv.csv is missing"), std::string::npos) << log3;
  EXPECT_FALSE(std::filesystem::exists(out + "/report.md"));
}

}  // namespace
}  // namespace quell::test
