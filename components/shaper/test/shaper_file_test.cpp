// shaper.toml: written and read back exactly, and every broken file refused naming its key.
#include "quell/shaper/shaper_file.hpp"

#include <gtest/gtest.h>

#include <string>

#include "quell/config.hpp"

namespace quell::shaper {
namespace {

ShaperFile example() {
  ShaperFile f;
  f.mode = "mlist";
  f.M_m_s = 0.1 + 0.2;  // a double with no short decimal
  f.M_over_M_none = 1.0 / 3.0;
  f.axes[0] = {{0.3, 0.0}, {0.7 - 1e-17, 0.0123456789}};
  f.axes[0][1].amplitude = 1 - f.axes[0][0].amplitude;
  f.axes[1] = {{1.0, 0.0}};
  f.axes[2] = {{1.0 / 3, 0.0}, {1.0 / 3, 0.1}, {1 - 2.0 / 3, 0.2}};
  return f;
}

TEST(ShaperFile, ReadsBackWhatItWritesBitForBit) {
  const ShaperFile f = example();
  const ShaperFile back = parse_shaper_file(shaper_file_text(f), "shaper.toml");
  EXPECT_EQ(back.mode, f.mode);
  EXPECT_EQ(back.M_m_s, f.M_m_s);
  EXPECT_EQ(back.M_over_M_none, f.M_over_M_none);
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(back.axes[i].size(), f.axes[i].size()) << i;
    for (std::size_t k = 0; k < f.axes[i].size(); ++k) {
      EXPECT_EQ(back.axes[i][k].amplitude, f.axes[i][k].amplitude) << i << " " << k;
      EXPECT_EQ(back.axes[i][k].time_s, f.axes[i][k].time_s) << i << " " << k;
    }
  }
}

TEST(ShaperFile, TheProvenanceKeysAreOptional) {
  const ShaperFile f = parse_shaper_file(
      "[theta1]\namplitude = [1]\ntime_s = [0]\n[theta2]\namplitude = [0.5, 0.5]\ntime_s = [0, 0.1]\n"
      "[theta3]\namplitude = 1\ntime_s = 0\n",
      "given.toml");
  EXPECT_TRUE(f.mode.empty());
  EXPECT_FALSE(f.M_m_s);
  EXPECT_EQ(f.axes[1].size(), 2u);
  EXPECT_EQ(f.axes[2].size(), 1u);
}

// Each broken file: the message names the file and what is wrong.
TEST(ShaperFile, RefusesEveryBrokenFileNamingTheKey) {
  const std::string ok2 = "[theta2]\namplitude = [1]\ntime_s = [0]\n[theta3]\namplitude = [1]\ntime_s = [0]\n";
  const std::pair<std::string, std::string> cases[] = {
      {"[theta1]\namplitude = [0.5, 0.6]\ntime_s = [0, 0.1]\n" + ok2, "theta1: amplitudes sum to 1.1, not 1"},
      {"[theta1]\namplitude = [0.5, 0.5]\ntime_s = [0.01, 0.1]\n" + ok2, "theta1.time_s[0] = 0.01: the first impulse is at 0"},
      {"[theta1]\namplitude = [0.5, 0.2, 0.3]\ntime_s = [0, 0.2, 0.1]\n" + ok2, "theta1.time_s[2] = 0.1 is before the impulse ahead of it"},
      {"[theta1]\namplitude = [0.5, 0.5]\ntime_s = [0]\n" + ok2, "one time per amplitude"},
      {"[theta1]\namplitude = [1]\n" + ok2, "[theta1] needs amplitude and time_s"},
      {ok2, "[theta1] needs amplitude and time_s"},
      {"[theta1]\namplitude = [3, -2]\ntime_s = [0, 0.1]\n" + ok2, "theta1.amplitude[0]"},
      {"[theta1]\namplitude = [0.5, 0.5]\ntime_s = [0, 11]\n" + ok2, "theta1.time_s[1]"},
      {"[theta1]\namplitude = [1]\ntime_s = [0]\nfrequency_hz = 3\n" + ok2, "theta1.frequency_hz"},
      {"typo = 1\n[theta1]\namplitude = [1]\ntime_s = [0]\n" + ok2, "typo"},
      {"[theta1]\namplitude = [\"a\"]\ntime_s = [0]\n" + ok2, "theta1.amplitude[0]"},
      {"[theta1]\namplitude = [nan]\ntime_s = [0]\n" + ok2, "theta1.amplitude[0]"},
      {"[theta1\namplitude = [1]\n", "bad.toml"},
  };
  for (const auto& [text, expected] : cases) {
    try {
      (void)parse_shaper_file(text, "bad.toml");
      ADD_FAILURE() << "accepted:\n" << text;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.toml"), std::string::npos) << e.what();
    }
  }
}

TEST(ShaperFile, RefusesMoreImpulsesThanATrialCarries) {
  std::string a = "[", t = "[";
  for (int k = 0; k < 65; ++k) {
    a += std::string(k ? ", " : "") + (k ? "0" : "1");
    t += std::string(k ? ", " : "") + std::to_string(k * 0.01);
  }
  const std::string text = "[theta1]\namplitude = " + a + "]\ntime_s = " + t +
                           "]\n[theta2]\namplitude = [1]\ntime_s = [0]\n[theta3]\namplitude = [1]\ntime_s = [0]\n";
  EXPECT_THROW((void)parse_shaper_file(text, "long.toml"), ConfigError);
}

TEST(ShaperFile, AMissingFileIsAConfigError) {
  EXPECT_THROW((void)read_shaper_file("/nonexistent/shaper.toml"), ConfigError);
}

}  // namespace
}  // namespace quell::shaper
