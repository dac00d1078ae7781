#include "quell/config.hpp"

#include <gtest/gtest.h>

namespace quell {
namespace {

std::string error_of(std::string_view text, void (*read)(ConfigReader&)) {
  try {
    ConfigReader reader(text, "plant.toml");
    read(reader);
    reader.reject_unknown_keys();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

void read_gear(ConfigReader& r) {
  double gear = 100;
  r.positive("drive.swing.gear_ratio", gear, 1000, "");
  double mass = 1;
  r.number("payload_kg", mass, 0, 500, "kg");
}

TEST(Config, ReadsDeclaredKeysAndKeepsDefaults) {
  ConfigReader r("payload_kg = 60\n[drive.swing]\ngear_ratio = 120.5\n", "x.toml");
  double gear = 100, mass = 1, absent = 7;
  r.positive("drive.swing.gear_ratio", gear, 1000, "");
  r.number("payload_kg", mass, 0, 500, "kg");
  r.number("drive.arm2.gear_ratio", absent, 0, 10, "");
  EXPECT_NO_THROW(r.reject_unknown_keys());
  EXPECT_EQ(gear, 120.5);
  EXPECT_EQ(mass, 60.0) << "an integer is a number";
  EXPECT_EQ(absent, 7.0) << "absent keys keep their default";
}

TEST(Config, ClearErrorsNameTheLineTheKeyAndTheRange) {
  EXPECT_EQ(error_of("payload_kg = -5\n", read_gear),
            "plant.toml:1: payload_kg = -5 is out of range: allowed [0, 500] kg");
  EXPECT_EQ(error_of("\n[drive.swing]\ngear_ratio = 0\n", read_gear),
            "plant.toml:3: drive.swing.gear_ratio = 0 is out of range: allowed (0, 1000]");
  EXPECT_EQ(error_of("payload_kg = \"heavy\"\n", read_gear),
            "plant.toml:1: payload_kg must be a number in [0, 500] kg");
  EXPECT_EQ(error_of("payload_kg = nan\n", read_gear),
            "plant.toml:1: payload_kg = nan is out of range: allowed [0, 500] kg");
  EXPECT_EQ(error_of("[drive.swing]\ngear_ratoi = 3\n", read_gear),
            "plant.toml:2: unknown key 'drive.swing.gear_ratoi' (did you mean drive.swing.gear_ratio?)");
  EXPECT_EQ(error_of("[drive.swing]\nsomething = 3\n", read_gear), "plant.toml:2: unknown key 'drive.swing.something'");
  EXPECT_NE(error_of("payload_kg = = 3\n", read_gear).find("plant.toml:1: "), std::string::npos);
  const auto error_of_file = [](const std::string& path) {
    try {
      ConfigReader r(path);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(error_of_file("/nonexistent/missing.toml"),
            "/nonexistent/missing.toml: cannot be read: No such file or directory");
  EXPECT_EQ(error_of_file("/"), "/: is a folder, not a file");
}

// A misspelt name is answered with the nearest known one: the same but for case, or at most two
// edits (one in a name under five letters), a swap of neighbours counting one; else nothing.
TEST(Config, AMisspeltNameIsAnsweredWithTheNearestKnownOne) {
  const std::vector<std::string> known{"none", "zv", "zvd", "mlist", "durations_s"};
  EXPECT_EQ(did_you_mean("ZV", known), " (did you mean zv?)");
  EXPECT_EQ(did_you_mean("MLIST", known), " (did you mean mlist?)");
  EXPECT_EQ(did_you_mean("duration_s", known), " (did you mean durations_s?)");
  EXPECT_EQ(did_you_mean("drations", known), "") << "three edits";
  EXPECT_EQ(did_you_mean("mlsit", known), " (did you mean mlist?)") << "a swap is one edit";
  EXPECT_EQ(did_you_mean("ab", known), "");
  EXPECT_EQ(did_you_mean("zv", known), "") << "a known name is no misspelling";
  EXPECT_EQ(did_you_mean("zv", {}), "");
}

TEST(Config, BooleansAreTrueOrFalseOnly) {
  ConfigReader r("[report]\nplots = false\n", "x.toml");
  bool plots = true, absent = true;
  r.boolean("report.plots", plots);
  r.boolean("report.other", absent);
  EXPECT_FALSE(plots);
  EXPECT_TRUE(absent);
  auto read_plots = [](ConfigReader& reader) {
    bool b = true;
    reader.boolean("report.plots", b);
  };
  EXPECT_EQ(error_of("[report]\nplots = 1\n", read_plots), "plant.toml:2: report.plots must be true or false");
  EXPECT_EQ(error_of("[report]\nplots = \"yes\"\n", read_plots), "plant.toml:2: report.plots must be true or false");
}

TEST(Config, AMissingFileIsAConfigError) { EXPECT_THROW(ConfigReader("/nonexistent/quell.toml"), ConfigError); }

}  // namespace
}  // namespace quell

namespace quell {
namespace {

TEST(Config, ArraysAndRowsAreCheckedElementByElement) {
  ConfigReader r(
      "name = \"swing\"\npoints_deg = [[-30.0, 57, 36], [30.0, 57.0, 36.0]]\ndurations_s = [1.0]\n"
      "speed = 90\n",
      "t.toml");
  std::string name;
  std::vector<std::vector<double>> points;
  std::vector<double> durations, speed;
  r.text("name", name, 40);
  r.number_rows("points_deg", points, 2, 8, 3, -360, 360, "deg");
  r.numbers("durations_s", durations, 1, 7, 0, 100, "s");
  r.numbers("speed", speed, 1, 3, 0, 1000, "deg/s");
  EXPECT_NO_THROW(r.reject_unknown_keys());
  EXPECT_EQ(name, "swing");
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0][0], -30.0);
  EXPECT_EQ(points[0][1], 57.0);
  EXPECT_EQ(durations, std::vector<double>{1.0});
  EXPECT_EQ(speed, std::vector<double>{90.0}) << "a single number for a list";

  auto error = [](std::string_view text) {
    try {
      ConfigReader reader(text, "t.toml");
      std::vector<std::vector<double>> rows;
      reader.number_rows("points_deg", rows, 2, 8, 3, -360, 360, "deg");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(error("points_deg = [[0, 1, 2], [0, 1]]"), "t.toml:1: points_deg[1] must be a row of 3 numbers");
  EXPECT_EQ(error("points_deg = [[0, 1, 2]]"), "t.toml:1: points_deg must have 2 to 8 rows, got 1");
  EXPECT_EQ(error("points_deg = [[0, 1, 2], [0, 1, 999]]"),
            "t.toml:1: points_deg[1][2] = 999 is out of range: allowed [-360, 360] deg");
  EXPECT_EQ(error("points_deg = [[0, 1, 2], [0, 1, \"x\"]]"),
            "t.toml:1: points_deg[1][2] must be a number in [-360, 360] deg");
}

// --set KEY=VALUE: a key set as if the file held it, checked as the file's keys are, and named
// by its assignment when refused.
TEST(Config, ASetKeyIsReadAsTheFilesAndNamedByItsAssignment) {
  ConfigReader r("[run]\npayload_kg = 120\nmode = \"all\"\ntrajectory = \"1\"\n", "launch.toml");
  r.set("run.payload_kg=60");
  r.set("run.trajectory=2");      // TOML's integer, but the file's key is text
  r.set(" run.mode = none,zv ");  // not TOML: text
  r.set("run.label=\"a b\"");
  r.set("list.fixed=[1, 3]");  // a table made for it
  double kg = 0;
  std::string mode, label, trajectory;
  std::vector<double> fixed;
  r.number("run.payload_kg", kg, 0, 200, "kg");
  r.text("run.trajectory", trajectory, 64);
  r.text("run.mode", mode, 64);
  r.text("run.label", label, 64);
  r.numbers("list.fixed", fixed, 0, 3, 1, 3, "");
  r.reject_unknown_keys();
  EXPECT_EQ(kg, 60);
  EXPECT_EQ(mode, "none,zv");
  EXPECT_EQ(trajectory, "2");
  EXPECT_EQ(label, "a b");
  EXPECT_EQ(fixed, (std::vector<double>{1, 3}));

  auto error_of_set = [](const std::string& assignment, bool read_payload) {
    try {
      ConfigReader c("[run]\npayload_kg = 120\n", "launch.toml");
      c.set(assignment);
      double v = 0;
      if (read_payload) c.number("run.payload_kg", v, 0, 200, "kg");
      c.reject_unknown_keys();
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(error_of_set("run.payload_kg=500", true),
            "--set run.payload_kg=500: run.payload_kg = 500 is out of range: allowed [0, 200] kg");
  EXPECT_EQ(error_of_set("run.payload_kgg=5", true),
            "--set run.payload_kgg=5: unknown key 'run.payload_kgg' (did you mean run.payload_kg?)");
  EXPECT_EQ(error_of_set("run.payload_kg", true), "--set run.payload_kg: expected KEY=VALUE (e.g. run.dt_s=0.002)");
  EXPECT_EQ(error_of_set("run..x=1", true),
            "--set run..x=1: 'run..x' is no key (letters, digits, _ and - between dots)");
  EXPECT_EQ(error_of_set("run.payload_kg.x=1", true), "--set run.payload_kg.x=1: payload_kg is a value, not a table");
  EXPECT_EQ(error_of_set("run=1", true), "--set run=1: run is a table, not a value");
  EXPECT_EQ(error_of_set("run.payload_kg=it's", true),
            "--set run.payload_kg=it's: the value is neither TOML nor plain text (quote it as a TOML string)");
  EXPECT_EQ(error_of_set("run.payload_kg=abc", true),
            "--set run.payload_kg=abc: run.payload_kg must be a number in [0, 200] kg");
}

}  // namespace
}  // namespace quell
