// quell-learn on a machine of the user's (no Quell robot): the sensor's axes as the machine's,
// learned from recordings of a machine this test simulates, at a low and a high sample rate.
#include "quell/app/offline.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "process.hpp"
#include "quell/config.hpp"

namespace quell::app {
namespace {

using namespace campaign;

constexpr double kMotionEnd = 1.0, kRecord = 3.0;

// A linear machine: each impulse of the command's shaper starts a copy of the move's ringing,
// a 4 Hz mode on the sensor's x axis and a 9 Hz one on y (each axis its own, as a gantry's).
// The machine's acceleration at time t of the recording (m/s²).
std::array<double, 3> machine_at(double time_s, const shaper::ShaperFile& shaper) {
  std::array<double, 3> a{0, 0, 9.80665};
  for (int axis = 0; axis < 2; ++axis) {
    const double f = axis == 0 ? 4.0 : 9.0, zeta = axis == 0 ? 0.03 : 0.05, w = 2 * std::numbers::pi * f;
    for (const auto& impulse : shaper.axes[axis]) {
      const double t = time_s - kMotionEnd - impulse.time_s;
      if (t >= 0) a[axis] += impulse.amplitude * std::exp(-zeta * w * t) * std::sin(w * std::sqrt(1 - zeta * zeta) * t);
    }
  }
  return a;
}

std::string record(const std::string& path, double rate_hz, const shaper::ShaperFile& shaper) {
  std::ofstream out(path);
  out << "t,ax,ay,az\n";
  const double dt = 1 / rate_hz;
  const auto n = static_cast<int>(kRecord * rate_hz) + 1;
  for (int k = 0; k < n; ++k) {
    const auto a = machine_at(k * dt, shaper);
    char line[128];
    std::snprintf(line, sizeof line, "%.6f,%.17g,%.17g,%.17g\n", k * dt, a[0], a[1], a[2]);
    out << line;
  }
  return path;
}

// The same move as Klipper's raw accelerometer file writes it: #time,accel_x,accel_y,accel_z,
// mm/s² to six decimals, its clock's time (here from 1234.5 s) at about 3200 Hz, each sample's
// time off its even place by up to a fifth of a period; a gap of 20 ms where asked.
constexpr double kKlipperStart = 1234.5;
std::string record_klipper(const std::string& path, const shaper::ShaperFile& shaper, bool gap = false) {
  std::ofstream out(path);
  out << "#time,accel_x,accel_y,accel_z\n";
  const double rate_hz = 3199.7;
  uint32_t lcg = 12345;
  for (int k = 0; k < static_cast<int>(kRecord * rate_hz); ++k) {
    lcg = lcg * 1664525u + 1013904223u;
    const double jitter = (static_cast<double>(lcg >> 8) / (1u << 24) - 0.5) * 0.4 / rate_hz;
    const double t = k / rate_hz + (k > 0 ? jitter : 0.0);
    if (gap && t > 2.0 && t < 2.02) continue;
    const auto a = machine_at(t, shaper);
    char line[128];
    std::snprintf(line, sizeof line, "%.6f,%.6f,%.6f,%.6f\n", kKlipperStart + t, 1e3 * a[0], 1e3 * a[1], 1e3 * a[2]);
    out << line;
  }
  return path;
}

shaper::ShaperFile unshaped() {
  shaper::ShaperFile f;
  for (auto& a : f.axes) a = {{1.0, 0.0}};
  return f;
}

// Learns to the end; returns the final M over the baseline's.
double learn(const std::string& mode, double rate_hz, int trials) {
  const std::string state = test::test_dir() + "/state-" + mode + std::to_string(static_cast<int>(rate_hz));
  std::filesystem::remove_all(state);
  OfflineRequest req;
  req.mode = mode;
  req.trials = trials;
  req.motion_end_s = kMotionEnd;
  req.recording = record(state + "-0.csv", rate_hz, unshaped());
  auto step = learn_step(state, req, QUELL_DEFAULT_CONFIG);
  EXPECT_TRUE(step.identified[0] && step.identified[1]) << "both sensor axes ring";
  for (int k = 1; !step.finished; ++k) {
    EXPECT_LE(k, trials) << "the budget holds the final trial";
    if (k > trials) break;
    const std::string applied = state + "-applied.toml";
    std::ofstream(applied) << shaper::shaper_file_text(step.shaper);
    OfflineRequest next;
    next.recording = record(state + "-" + std::to_string(k) + ".csv", rate_hz, step.shaper);
    next.applied = applied;
    step = learn_step(state, next, QUELL_DEFAULT_CONFIG);
  }
  // What deploy/report draws the state from, as a launch's folder holds it.
  const auto summary = nlohmann::json::parse(std::ifstream(state + "/summary.json"));
  EXPECT_EQ(summary["config"]["tool"], "quell-learn");
  EXPECT_TRUE(summary["config"]["machine"].get<bool>());
  EXPECT_TRUE(summary["result"]["finished"].get<bool>());
  EXPECT_EQ(summary["runs"].size(), step.recordings);
  EXPECT_TRUE(std::filesystem::exists(state + "/runs/000-none.csv"));
  EXPECT_TRUE(std::filesystem::exists(state + "/runs/" + std::string(step.recordings - 1 < 10 ? "00" : "0") +
                                      std::to_string(step.recordings - 1) + "-" + mode + ".csv"));
  return step.last.M / step.M_none;
}

TEST(Offline, AMachineOfTheUsersIsLearnedAtTwoHundredAndAThousandHertz) {
  for (const double rate : {200.0, 1000.0}) {
    const double mlist = learn("mlist", rate, 4), list = learn("list", rate, 6);
    std::printf("%.0f Hz: MLIST ends at %.3f x M_none, LIST at %.3f\n", rate, mlist, list);
    EXPECT_LT(mlist, 0.1) << rate << " Hz";
    EXPECT_LT(list, 0.2) << rate << " Hz";
  }
}

// A recording written as loggers and spreadsheets write it is read as the plain one; each
// malformed line is refused naming its row.
TEST(Offline, ARecordingIsReadAsLoggersWriteItAndAMalformedRowIsRefusedByRow) {
  const std::string dir = test::test_dir();
  const auto write = [&](const std::string& name, const std::string& header, const std::string& row_2,
                         const std::string& separator, const std::string& end) {
    const std::string path = dir + "/" + name + ".csv";
    std::ofstream out(path, std::ios::binary);
    out << header << end;
    for (int k = 0; k < 200; ++k) {
      char row[96];
      std::snprintf(row, sizeof row, "%.3f%s%.4f%s0%s9.81", k * 0.005, separator.c_str(), std::sin(k * 0.3),
                    separator.c_str(), separator.c_str());
      out << (k == 1 && !row_2.empty() ? row_2 : std::string(row)) << end;
      if (k == 50) out << " \t" << end;  // a blank line inside
    }
    return path;
  };
  const auto plain = read_recording(write("plain", "t,ax,ay,az", "", ",", "\n"));
  ASSERT_EQ(plain.samples.size(), 200U);
  EXPECT_NEAR(plain.dt_s, 0.005, 1e-12);
  for (const auto& [name, header, row_2, separator, end] :
       std::vector<std::tuple<std::string, std::string, std::string, std::string, std::string>>{
           {"bom-crlf", "\xEF\xBB\xBFt,ax,ay,az", "", ",", "\r\n"},
           {"spaced", " t , ax , ay , az ", "", " , ", "\n"},
           {"tabs", "t,\tax,\tay,\taz", "", ",\t", "\n"},
           {"plus", "t,ax,ay,az", "+0.005,+0.2955,+0,+9.81", ",", "\n"}}) {
    const auto r = read_recording(write(name, header, row_2, separator, end));
    ASSERT_EQ(r.samples.size(), plain.samples.size()) << name;
    for (std::size_t k = 0; k < r.samples.size(); ++k) EXPECT_EQ(r.samples[k], plain.samples[k]) << name << " " << k;
  }
  const std::pair<std::string, std::string> refused[] = {
      {"+ 1,0,0,9.81", ":3: a row is four numbers"},     {"+,0,0,9.81", ":3: a row is four numbers"},
      {"1e,0,0,9.81", ":3: a row is four numbers"},      {",,,", ":3: a row is four numbers"},
      {"0.005,0,0,9.81,", ":3: a row is four numbers"},  {"0.005, ,0,9.81", ":3: a row is four numbers"},
      {"0.005,+-1,0,9.81", ":3: a row is four numbers"}, {"0.005,0,0,9810", ":3: az = 9810 m/s² is beyond ±2000"}};
  for (const auto& [row, expected] : refused) {
    try {
      read_recording(write("bad", "t,ax,ay,az", row, ",", "\n"));
      ADD_FAILURE() << row << " was taken";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << row << ": " << e.what();
    }
  }
  EXPECT_THROW(read_recording(write("upper", "T,AX,AY,AZ", "", ",", "\n")), ConfigError);
  {  // A row is named by its line in the file, blank lines counted.
    std::ofstream out(dir + "/blank-then-jitter.csv");
    out << "t,ax,ay,az\n";
    for (int k = 0; k < 120; ++k) {
      out << (k == 60 ? 0.3025 : k * 0.005) << ",0,0,9.81\n";
      if (k == 10) out << "\n";
    }
  }
  try {
    read_recording(dir + "/blank-then-jitter.csv");
    ADD_FAILURE() << "a jittered recording was taken";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("blank-then-jitter.csv:63: t steps by"), std::string::npos) << e.what();
  }
  // No time span, or a rate no sensor has: t is not in seconds.
  {
    std::ofstream out(dir + "/still.csv");
    out << "t,ax,ay,az\n";
    for (int k = 0; k < 200; ++k) out << "0,1,0,9.81\n";
  }
  EXPECT_THROW(
      {
        try {
          read_recording(dir + "/still.csv");
        } catch (const ConfigError& e) {
          EXPECT_NE(std::string(e.what()).find("t must increase"), std::string::npos) << e.what();
          throw;
        }
      },
      ConfigError);
  {
    std::ofstream out(dir + "/nanoseconds.csv");
    out << "t,ax,ay,az\n";
    for (int k = 0; k < 200; ++k) out << k * 1e-12 << "," << (k % 7 == 0 ? 5 : 0) << ",0,9.81\n";
  }
  try {
    read_recording(dir + "/nanoseconds.csv");
    ADD_FAILURE() << "a 1 THz recording was taken";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("is t in seconds?"), std::string::npos) << e.what();
  }
}

// Klipper's raw accelerometer file is read as it is (mm/s², uneven times resampled onto an even
// 3200 Hz grid): its baseline measures as the plain recording's, MLIST learns the machine from
// such files alone, and a gap of lost samples is refused by row.
TEST(Offline, AKlipperAccelerometerFileIsReadAsItIs) {
  const std::string state = test::test_dir() + "/state-klipper";
  std::filesystem::remove_all(state);
  const Recording klipper = read_recording(record_klipper(state + "-0.csv", unshaped()));
  EXPECT_DOUBLE_EQ(klipper.dt_s, 1.0 / 3200);
  EXPECT_DOUBLE_EQ(klipper.t0_s, kKlipperStart);
  EXPECT_NEAR(klipper.samples[0][2], 9.80665, 1e-6) << "mm/s² read as m/s²";

  OfflineRequest req;
  req.mode = "mlist";
  req.trials = 4;
  req.motion_end_s = kKlipperStart + kMotionEnd;
  req.recording = state + "-0.csv";
  auto step = learn_step(state, req, QUELL_DEFAULT_CONFIG);
  ASSERT_TRUE(step.identified[0] && step.identified[1]) << "both sensor axes ring";
  EXPECT_NEAR(step.identified[0]->natural_hz, 4.0, 0.1);
  EXPECT_NEAR(step.identified[1]->natural_hz, 9.0, 0.2);
  const std::string plain_state = state + "-plain";
  std::filesystem::remove_all(plain_state);
  OfflineRequest plain = req;
  plain.motion_end_s = kMotionEnd;
  plain.recording = record(plain_state + "-0.csv", 3200, unshaped());
  EXPECT_NEAR(step.last.M, learn_step(plain_state, plain, QUELL_DEFAULT_CONFIG).last.M, 0.01 * step.last.M);
  for (int k = 1; !step.finished && k <= 4; ++k) {
    const std::string applied = state + "-applied.toml";
    std::ofstream(applied) << shaper::shaper_file_text(step.shaper);
    OfflineRequest next;
    next.recording = record_klipper(state + "-" + std::to_string(k) + ".csv", step.shaper);
    next.applied = applied;
    step = learn_step(state, next, QUELL_DEFAULT_CONFIG);
  }
  EXPECT_TRUE(step.finished);
  EXPECT_LT(step.last.M / step.M_none, 0.1);

  try {
    (void)read_recording(record_klipper(state + "-gap.csv", unshaped(), true));
    ADD_FAILURE() << "a gap was bridged";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("the sensor lost samples; record again"), std::string::npos) << e.what();
  }
}

TEST(Offline, TheFirstRecordingMustBeUnshapedAndHoldTheWindow) {
  const std::string state = test::test_dir() + "/state-first";
  OfflineRequest req;
  req.motion_end_s = 2.0;  // 2 + 1.5 s beyond the 3 s recorded
  req.recording = record(state + ".csv", 500, unshaped());
  try {
    (void)learn_step(state, req, QUELL_DEFAULT_CONFIG);
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("does not fit the recording, t from 0 s to 3 s"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(state + "/learning.db")) << "nothing made";
  req.motion_end_s = kMotionEnd;
  req.mode = "zv";
  EXPECT_THROW((void)learn_step(state, req, QUELL_DEFAULT_CONFIG), ConfigError);
  EXPECT_FALSE(std::filesystem::exists(state + "/learning.db"));
  req.mode = "mlist";
  req.window_s = 0.1;
  EXPECT_THROW((void)learn_step(state, req, QUELL_DEFAULT_CONFIG), ConfigError);
  req.window_s = 1.5;
  shaper::ShaperFile zv = unshaped();
  zv.axes[0] = shaper::two_impulse(0.55, 0.12);
  const std::string applied = state + "-zv.toml";
  std::ofstream(applied) << shaper::shaper_file_text(zv);
  req.applied = applied;
  try {
    (void)learn_step(state, req, QUELL_DEFAULT_CONFIG);
    ADD_FAILURE() << "a shaped first recording accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("the first recording is the unshaped baseline: --applied shapes theta1"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(state + "/learning.db"));
}

// The state keeps its first recording's configuration: a later call may repeat a flag only as
// the state holds it (else the flag would be ignored), and a flag the machine does not use is
// refused on the first.
TEST(Offline, ALaterCallRepeatsTheConfigurationOrIsRefused) {
  const std::string state = test::test_dir() + "/state-later";
  OfflineRequest first;
  first.mode = "mlist";
  first.trials = 3;
  first.motion_end_s = kMotionEnd;
  first.recording = record(state + "-0.csv", 500, unshaped());
  first.given = {"--payload"};
  const auto error_of = [&](const OfflineRequest& req) {
    try {
      (void)learn_step(state, req, QUELL_DEFAULT_CONFIG);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(error_of(first), "--payload: a machine of the user's (--motion-end) runs no launch of Quell's robot");
  EXPECT_FALSE(std::filesystem::exists(state + "/learning.db"));
  first.given = {"--mode", "--trials", "--motion-end"};
  const auto step = learn_step(state, first, QUELL_DEFAULT_CONFIG);
  const std::string applied = state + "-applied.toml";
  std::ofstream(applied) << shaper::shaper_file_text(step.shaper);

  OfflineRequest later;
  later.recording = record(state + "-1.csv", 500, step.shaper);
  later.applied = applied;
  later.mode = "list";
  later.given = {"--mode"};
  EXPECT_EQ(error_of(later), "--mode list: " + state +
                                 " was made with --mode mlist (a state keeps its first recording's configuration)");
  later.mode = "mlist";
  later.trials = 5;
  later.given = {"--mode", "--trials"};
  EXPECT_NE(error_of(later).find("--trials 5: " + state + " was made with --trials 3"), std::string::npos);
  later.trials.reset();
  later.window_s = 1.0;
  later.given = {"--window"};
  EXPECT_NE(error_of(later).find("--window: " + state + " was made with --window 1.5"), std::string::npos);
  later.window_s = 1.5;
  later.given = {"--mode", "--window"};  // as the state holds them: accepted
  EXPECT_EQ(error_of(later), "(accepted)");
}

// A call restores the state from its stored runs (Campaign::replay): a stored run that is not
// the run its trial asks for (here its mode rewritten) is refused by number, and nothing is
// stored.
TEST(Offline, AStoredRunThatIsNotItsTrialsIsRefusedAndNothingStored) {
  const std::string state = test::test_dir() + "/state-tampered";
  std::filesystem::remove_all(state);
  OfflineRequest first;
  first.mode = "list";
  first.trials = 10;
  first.motion_end_s = kMotionEnd;
  first.recording = record(state + "-0.csv", 500, unshaped());
  auto step = learn_step(state, first, QUELL_DEFAULT_CONFIG);
  const std::string applied = state + "-applied.toml";
  for (int k = 1; k <= 2; ++k) {
    std::ofstream(applied) << shaper::shaper_file_text(step.shaper);
    OfflineRequest next;
    next.recording = record(state + "-" + std::to_string(k) + ".csv", 500, step.shaper);
    next.applied = applied;
    step = learn_step(state, next, QUELL_DEFAULT_CONFIG);
  }
  ASSERT_FALSE(step.finished);
  OfflineRequest again;  // restored from the stored runs alone: the same answer
  EXPECT_EQ(learn_step(state, again, QUELL_DEFAULT_CONFIG).shaper.axes, step.shaper.axes);

  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((state + "/learning.db").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, R"(UPDATE runs SET record = replace(record, '"list"', '"mlist"') WHERE idx = 1)", nullptr,
                         nullptr, nullptr),
            SQLITE_OK);
  EXPECT_EQ(sqlite3_changes(db), 1);
  sqlite3_close(db);
  const auto before = std::filesystem::last_write_time(state + "/learning.db");
  std::ofstream(applied) << shaper::shaper_file_text(step.shaper);
  OfflineRequest next;
  next.recording = record(state + "-3.csv", 500, step.shaper);
  next.applied = applied;
  try {
    (void)learn_step(state, next, QUELL_DEFAULT_CONFIG);
    ADD_FAILURE() << "a tampered state was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("the state's recording 1: run 1 (mlist) is not the run"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(std::filesystem::last_write_time(state + "/learning.db"), before);
}

}  // namespace
}  // namespace quell::app
