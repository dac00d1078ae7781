// The launch configuration: deploy/default.toml's keys, the flags that override them, and the
// errors that name what is wrong before anything starts.
#include "quell/app/launch_config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <utility>

#include "command_line.hpp"
#include "process.hpp"
#include "quell/app/parameters.hpp"
#include "quell/app/resolved_launch.hpp"
#include "quell/app/trial_topic.hpp"
#include "quell/campaign/campaign.hpp"
#include "quell/config.hpp"
#include "quell/lockstep/validate.hpp"
#include "quell/shaper/impulses.hpp"
#include "quell/shaper/shaper_file.hpp"

namespace quell::app {
namespace {

using namespace campaign;

std::string write(const std::string& name, const std::string& text) {
  const std::string path = test::test_dir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// A launch file of the shipped robot files (absolute: the file is elsewhere) and `text`.
std::string launch_file(const std::string& name, const std::string& text) {
  const std::string deploy = std::filesystem::path(QUELL_DEFAULT_CONFIG).parent_path().string();
  return write(name, "[files]\nplant = \"" + deploy + "/plant.toml\"\nservo = \"" + deploy +
                         "/servo.toml\"\naccel = \"" + deploy + "/accel.toml\"\n" + text);
}

std::string error_of(const LaunchFlags& flags, const std::string& config = QUELL_DEFAULT_CONFIG) {
  try {
    resolve_launch(flags, config);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(LaunchConfig, TheShippedDefaultsLoad) {
  const LaunchConfig c = resolve_launch({}, QUELL_DEFAULT_CONFIG);
  EXPECT_EQ(c.campaign.trajectory_label, "1");
  EXPECT_EQ(c.campaign.payload_kg, 120);
  EXPECT_EQ(c.campaign.deployment, "processes");
  EXPECT_EQ(c.campaign.modes, (std::vector<std::string>{"ist", "tvist", "list", "mlist"}));
  EXPECT_EQ(c.campaign.mlist_trials, c.campaign.list_trials);
  EXPECT_TRUE(c.plots);
  EXPECT_TRUE(c.external.empty());
}

TEST(LaunchConfig, FlagsOverrideTheFile) {
  LaunchFlags f;
  f.payload = 60;
  f.trajectory = "2";
  f.plots = -1;  // --no-plots
  f.external = "accel,servo,accel";
  const LaunchConfig c = resolve_launch(f, QUELL_DEFAULT_CONFIG);
  EXPECT_EQ(c.campaign.payload_kg, 60);
  EXPECT_EQ(c.campaign.trajectory_label, "2");
  EXPECT_FALSE(c.plots);
  EXPECT_EQ(c.external, (std::vector<std::string>{"accel", "servo"}));
}

// Every flag but --config, --resume and --help overrides a key of the parameters' table that
// deploy/default.toml sets (and documents): a new flag without its key fails here.
TEST(LaunchConfig, EveryFlagOverridesAKeyOfTheDefaults) {
  std::ifstream in(QUELL_DEFAULT_CONFIG);
  const std::string defaults((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CLI::App app;
  LaunchFlags flags;
  add_launch_flags(app, flags);
  for (const CLI::Option* option : app.get_options()) {
    const std::string name = "--" + option->get_lnames().front();
    if (name == "--config" || name == "--resume" || name == "--help" || name == "--set" || name == "--print-config" ||
        name == "--overwrite" || name == "--version")
      continue;  // no setting of the launch: where it comes from, or what to do with it
    const Parameter* p = nullptr;
    for (const auto& q : parameters()) {
      if (q.flag == name) p = &q;
    }
    ASSERT_NE(p, nullptr) << name << " overrides no key of the parameters' table";
    const std::string leaf(p->key.substr(p->key.find('.') + 1));
    const std::string line = "\n" + leaf + " = ";
    const auto at = defaults.find(line);
    ASSERT_NE(at, std::string::npos) << p->key << " is not in deploy/default.toml";
    const auto end = defaults.find('\n', at + 1);
    EXPECT_NE(defaults.substr(at, end - at).find("# " + name), std::string::npos)
        << "its comment names " << name << ": " << defaults.substr(at, end - at);
    EXPECT_NE(option->get_description().find("(" + std::string(p->key) + ")"), std::string::npos)
        << name << "'s help names its key: " << option->get_description();
  }
}

// The parameters' table is the launch file's: deploy/default.toml sets each key the table gives
// a default for, to that default, in its section; the docs' table is the table's (printed here
// when it is not: paste it into docs/architecture.md).
TEST(Parameters, DefaultTomlAndTheDocsHoldTheTable) {
  std::ifstream in(QUELL_DEFAULT_CONFIG);
  const std::string defaults((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const auto& p : parameters()) {
    const std::string section = "[" + std::string(p.key.substr(0, p.key.find('.'))) + "]\n";
    const auto from = defaults.find(section);
    ASSERT_NE(from, std::string::npos) << p.key;
    const std::string body = defaults.substr(from, defaults.find("\n[", from + 1) - from);
    const std::string leaf(p.key.substr(p.key.find('.') + 1));
    if (p.default_text.empty()) {
      EXPECT_NE(body.find("# " + leaf + " = "), std::string::npos) << p.key << ": documented, commented out";
      continue;
    }
    EXPECT_NE(body.find("\n" + leaf + " = " + std::string(p.default_text) + " "), std::string::npos)
        << p.key << " = " << p.default_text << " in deploy/default.toml's " << section;
  }
  std::ifstream docs(std::filesystem::path(QUELL_DEFAULT_CONFIG).parent_path().parent_path() / "docs" /
                     "architecture.md");
  const std::string text((std::istreambuf_iterator<char>(docs)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find(parameters_markdown()), std::string::npos)
      << "docs/architecture.md's table of the parameters is not the table's:\n"
      << parameters_markdown();
  EXPECT_THROW((void)parameter("run.nothing"), std::logic_error);
  // An axis is 1, 2 or 3: 0 is refused by its range, as a fraction by its own check.
  LaunchFlags f;
  f.sets = {"list.fixed_ist_axes=[0]"};
  EXPECT_NE(error_of(f).find("is out of range: allowed [1, 3]"), std::string::npos) << error_of(f);
  f.sets = {"list.fixed_ist_axes=[1.5]"};
  EXPECT_NE(error_of(f).find("axis numbers are 1, 2 or 3"), std::string::npos) << error_of(f);
}

// --mode reads the campaign's one table of modes (components/campaign's Modes tests): `all` is
// its selection, and the refusal of an unknown mode lists the table.
TEST(LaunchConfig, ModesAreTheCampaignsTable) {
  for (auto kind : shaper::shaper_kinds()) {
    const std::string name = shaper::to_string(kind);
    EXPECT_EQ(shaper::parse_shaper_kind(name), kind) << name;
    EXPECT_TRUE(is_mode(name)) << name;
  }
  EXPECT_EQ(expand_modes("all"), (std::vector<std::string>{"none", "ist", "tvist", "list", "mlist"}));
  EXPECT_EQ(expand_modes("mlist,zv,mlist"), (std::vector<std::string>{"none", "mlist", "zv"}));
  std::string names;
  for (const auto& m : modes()) names += (names.empty() ? "" : ", ") + std::string(m.name);
  EXPECT_EQ(mode_list(), names);
  EXPECT_TRUE(mode_list().starts_with("none, ist, tvist, list, mlist, zv, zvd, mzv, ei, 2hump_ei, 3hump_ei, given"));
  EXPECT_FALSE(is_fixed_mode("given")) << "the user's shaper is no standard one to beat";
  LaunchFlags f;
  f.mode = "none,zvv";
  EXPECT_EQ(error_of(f), "--mode: unknown mode 'zvv' (did you mean zv?) (all, or a comma list of " + mode_list() + ")");
}

// The topic validation's impulse count of each fixed shaper's IDL type is its design's: every
// design, at frequencies and damping across the range, passes validation as a Trial carries
// it, and refuses its own impulses one short.
TEST(LaunchConfig, EveryShaperDesignPassesTheTopicValidation) {
  for (auto kind : shaper::shaper_kinds()) {
    if (kind == shaper::ShaperKind::kNone) continue;
    for (double hz : {0.5, 5.0, 40.0}) {
      for (double zeta : {0.0, 0.05, 0.3}) {
        const auto impulses = shaper::design(kind, hz, zeta);
        quell_Trial t = lockstep::hold_trial(0, 1, 100, 0.001, {0, 1, 0});
        auto& a = t.shaper[1];
        a = to_topic(Shaper::of(shaper_type_of(shaper::to_string(kind)), impulses, hz, zeta));
        const std::string name = std::string(shaper::to_string(kind)) + " at " + std::to_string(hz) + " Hz";
        EXPECT_EQ(lockstep::invalid_reason(t).value_or(""), "") << name;
        a.impulse_count = static_cast<uint8_t>(impulses.size() - 1);
        a.amplitude[impulses.size() - 2] += impulses.back().amplitude;
        EXPECT_NE(lockstep::invalid_reason(t).value_or(""), "") << name;
      }
    }
  }
}

// --shaper FILE: mode given runs the file's impulses after the other modes, the impulses (not
// the file's comments or provenance) are part of the fingerprint, and a missing or broken file,
// or mode given without one, is refused before anything starts.
TEST(LaunchConfig, AGivenShaperRunsAsModeGiven) {
  shaper::ShaperFile file;
  file.axes = {shaper::ImpulseSequence{{1.0, 0.0}}, shaper::two_impulse(0.6, 0.09), shaper::two_impulse(0.6, 0.09)};
  file.mode = "mlist";
  const std::string path = write("given.toml", shaper::shaper_file_text(file));
  LaunchFlags f;
  f.mode = "none,zv";
  f.shaper = path;
  const LaunchConfig c = resolve_launch(f, QUELL_DEFAULT_CONFIG);
  EXPECT_EQ(c.campaign.modes, (std::vector<std::string>{"zv", "given"}));
  ASSERT_TRUE(c.campaign.given_shaper);
  EXPECT_EQ((*c.campaign.given_shaper)[1].size(), 2u);
  EXPECT_DOUBLE_EQ((*c.campaign.given_shaper)[1][1].time_s, 0.09);

  file.mode = "list";  // provenance only: the same launch
  write("given.toml", shaper::shaper_file_text(file) + "# a comment\n");
  EXPECT_EQ(resolve_launch(f, QUELL_DEFAULT_CONFIG).fingerprint, c.fingerprint);
  file.axes[2] = shaper::two_impulse(0.6, 0.091);  // another shaper: another launch
  write("given.toml", shaper::shaper_file_text(file));
  EXPECT_NE(resolve_launch(f, QUELL_DEFAULT_CONFIG).fingerprint, c.fingerprint);
  LaunchFlags none = f;
  none.shaper.clear();
  EXPECT_NE(resolve_launch(none, QUELL_DEFAULT_CONFIG).fingerprint, c.fingerprint);

  LaunchFlags missing = f;
  missing.shaper = test::test_dir() + "/no-such.toml";
  EXPECT_NE(error_of(missing).find("no-such.toml"), std::string::npos) << error_of(missing);
  LaunchFlags broken = f;
  broken.shaper = write("broken.toml", "[theta1]\namplitude = [0.5]\ntime_s = [0]\n");
  EXPECT_NE(error_of(broken).find("broken.toml: theta1: amplitudes sum to"), std::string::npos) << error_of(broken);
  LaunchFlags alone;
  alone.mode = "none,given";
  EXPECT_EQ(error_of(alone), "--mode given runs the shaper of --shaper FILE (run.shaper), and none was given");
}

TEST(LaunchConfig, BadValuesAreNamed) {
  LaunchFlags f;
  f.external = "accel,learner";
  EXPECT_EQ(error_of(f), "--external: 'learner' is not a component the launcher starts (plant, servo, shaper, accel)");
  f.external = "accel";
  f.deployment = "single";
  EXPECT_EQ(error_of(f), "--external: the single-process deployment has no processes to leave out (use processes)");
  const std::string path = write("bad.toml", "[report]\nplots = \"yes\"\n");
  EXPECT_EQ(error_of({}, path), path + ":2: report.plots must be true or false");
  const std::string secure = write("secure.toml", "[run]\ndeployment = \"single\"\n[dds]\nsecure = true\n");
  EXPECT_EQ(error_of({}, secure),
            "--secure (dds.secure): a single-process deployment sends nothing over DDS; use --deployment processes or "
            "netns");
  const std::string unknown = write("unknown.toml", "[report]\nplot = true\n");
  EXPECT_EQ(error_of({}, unknown), unknown + ":2: unknown key 'report.plot' (did you mean report.plots?)");
  // The accelerometer's file too is refused before anything starts (and before the launch's
  // folder is touched), though only the accelerometer reads it.
  const std::string accel = write("accel-bad.toml", "[sensor]\nnoise = 1\n");
  const std::string deploy = std::filesystem::path(QUELL_DEFAULT_CONFIG).parent_path().string();
  const std::string with_accel = write("with-accel.toml", "[files]\nplant = \"" + deploy + "/plant.toml\"\nservo = \"" +
                                                              deploy + "/servo.toml\"\naccel = \"accel-bad.toml\"\n");
  EXPECT_NE(error_of({}, with_accel).find(accel), std::string::npos) << error_of({}, with_accel);
}

// The numbers of the command line as typed: -1 is a value (refused), not "not given"; decimal
// digits only (CLI11 alone reads 010 as octal 8 and saturates 2^63 to INT64_MAX).
TEST(LaunchConfig, NumericFlagsAreReadAsTypedAndCheckedAsGiven) {
  // The launcher's path: CLI11 parses into the flags, resolve_launch checks them.
  auto parse = [](std::vector<std::string> args) -> std::pair<LaunchFlags, std::string> {
    CLI::App app;
    LaunchFlags flags;
    add_launch_flags(app, flags);
    const std::string refused = test::parse_command_line(app, std::move(args));
    return {flags, refused.empty() ? error_of(flags) : refused};
  };
  EXPECT_EQ(parse({"--seed", "-1"}).second, "--seed must be in [0, 2^63 - 1], got -1");
  EXPECT_EQ(parse({"--trials", "-1"}).second, "--trials must be in [1, 1000], got -1");
  EXPECT_EQ(parse({"--payload", "-1"}).second, "--payload must be in [0, 200] kg, got -1");
  EXPECT_NE(parse({"--seed", "0x10"}).second.find("'0x10' is not a decimal integer"), std::string::npos);
  EXPECT_NE(parse({"--seed", "9223372036854775808"}).second.find("'9223372036854775808' is out of range"),
            std::string::npos);
  EXPECT_NE(parse({"--trials", "1.5"}).second.find("'1.5' is not a decimal integer"), std::string::npos);
  EXPECT_NE(parse({"--payload", "0x10"}).second.find("'0x10' is not a finite decimal number"), std::string::npos);
  EXPECT_NE(parse({"--payload", "nan"}).second.find("'nan' is not a finite decimal number"), std::string::npos);
  EXPECT_NE(parse({"--payload", "inf"}).second.find("'inf' is not a finite decimal number"), std::string::npos);
  EXPECT_EQ(parse({"--payload", "6e1"}).first.payload, 60.0);
  const auto [octal_looking, no_error] = parse({"--seed", "010", "--trials", "0012"});
  EXPECT_EQ(no_error, "(no error)");
  EXPECT_EQ(octal_looking.seed, 10);
  EXPECT_EQ(octal_looking.trials, 12);
  const auto [largest, fine] = parse({"--seed", "9223372036854775807"});
  EXPECT_EQ(fine, "(no error)");
  EXPECT_EQ(resolve_launch(largest, QUELL_DEFAULT_CONFIG).campaign.seed, 9223372036854775807ULL);
  // With --resume every value comes from the stored launch: a numeric flag beside it, even -1
  // (before: "not given"), is refused.
  EXPECT_EQ(parse({"--resume", test::test_dir(), "--seed", "-1"}).second,
            "--resume DIR continues a launch as it was started: only --deployment may be given with it");
  const auto [none_given, ok] = parse({});
  EXPECT_FALSE(none_given.seed || none_given.trials || none_given.payload);
  EXPECT_EQ(resolve_launch(none_given, QUELL_DEFAULT_CONFIG).campaign.seed, 1u) << "the file's seed";
}

// [list] initial_a1, initial_t2_s: a user's own Step 1, checked like every key, and part of
// the launch's fingerprint.
TEST(LaunchConfig, AUsersOwnStartingPointIsCheckedAndKept) {
  auto file = [](const std::string& list) { return launch_file("start.toml", "[list]\n" + list); };
  const auto plain = resolve_launch({}, file(""));
  const auto given = resolve_launch({}, file("initial_a1 = 0.6\ninitial_t2_s = [0.08, 0.09, 0.1]\n"));
  EXPECT_FALSE(plain.campaign.list_initial_a1[0].has_value());
  EXPECT_EQ(given.campaign.list_initial_a1[2], 0.6);
  EXPECT_EQ(given.campaign.list_initial_t2_s[1], 0.09);
  EXPECT_NE(given.fingerprint, plain.fingerprint);
  for (const auto& [text, message] : std::vector<std::pair<std::string, std::string>>{
           {"initial_a1 = 1.2\n", "list.initial_a1"},
           {"initial_a1 = 0.4\n", "allowed [0.5, 1]"},
           {"initial_a1 = nan\n", "list.initial_a1"},
           {"initial_t2_s = 0\n", "allowed [0.001, 10] s"},
           {"initial_t2_s = -0.1\n", "list.initial_t2_s"},
           {"initial_t2_s = \"fast\"\n", "list.initial_t2_s"},
           {"initial_a1 = [0.6, 0.7]\n", "one value for every axis, or one per axis (3)"}}) {
    const auto error = error_of({}, file(text));
    EXPECT_NE(error.find(message), std::string::npos) << text << " -> " << error;
  }
}

// [mlist] max_delay: a standard shaper's name or seconds, from the file or --set (where the
// shipped file's text value makes --set's number text); the default leaves the fingerprint of
// a launch as it was, any other value is in it; a bad value is named.
TEST(LaunchConfig, MlistsDelayBudgetIsAShapersNameOrSeconds) {
  const auto plain = resolve_launch({}, QUELL_DEFAULT_CONFIG);
  EXPECT_TRUE(plain.campaign.mlist_delay.is_default());
  EXPECT_EQ(plain.description.find("mlist.max_delay"), std::string::npos);
  LaunchFlags f;
  f.sets = {"mlist.max_delay=3hump_ei"};
  EXPECT_EQ(resolve_launch(f, QUELL_DEFAULT_CONFIG).fingerprint, plain.fingerprint);
  f.sets = {"mlist.max_delay=zvd"};
  const auto zvd = resolve_launch(f, QUELL_DEFAULT_CONFIG);
  EXPECT_EQ(zvd.campaign.mlist_delay.shaper, shaper::ShaperKind::kZvd);
  EXPECT_FALSE(zvd.campaign.mlist_delay.seconds);
  EXPECT_NE(zvd.fingerprint, plain.fingerprint);
  EXPECT_NE(zvd.description.find("mlist.max_delay = zvd\n"), std::string::npos);
  f.sets = {"mlist.max_delay=0.25"};
  EXPECT_EQ(resolve_launch(f, QUELL_DEFAULT_CONFIG).campaign.mlist_delay.seconds, 0.25);
  auto file = [](const std::string& mlist) { return launch_file("delay.toml", "[mlist]\n" + mlist); };
  EXPECT_EQ(resolve_launch({}, file("max_delay = 0.4\n")).campaign.mlist_delay.seconds, 0.4);
  EXPECT_EQ(resolve_launch({}, file("max_delay = 1\n")).campaign.mlist_delay.seconds, 1.0);
  EXPECT_EQ(resolve_launch({}, file("max_delay = \"ei\"\n")).campaign.mlist_delay.shaper, shaper::ShaperKind::kEi);
  for (const auto& [text, message] : std::vector<std::pair<std::string, std::string>>{
           {"max_delay = 5\n", ":6: mlist.max_delay = 5 is out of range: allowed [0.01, 2] s"},
           {"max_delay = 0\n", "allowed [0.01, 2] s"},
           {"max_delay = \"none\"\n",
            ":6: mlist.max_delay = \"none\": a standard shaper (zv, zvd, mzv, ei, 2hump_ei, "
            "3hump_ei: its duration at the lowest identified mode) or seconds [0.01, 2] s"},
           {"max_delay = \"3hump\"\n", "a standard shaper"},
           {"max_delay = \"0.25s\"\n", "a standard shaper"},
           {"max_delay = \"3\"\n", "mlist.max_delay = 3 s is out of range"},
           {"max_delay = [0.2]\n", "mlist.max_delay"},
           {"delay = 0.2\n", "unknown key 'mlist.delay'"}}) {
    const auto error = error_of({}, file(text));
    EXPECT_NE(error.find(message), std::string::npos) << text << " -> " << error;
  }
  f.sets = {"mlist.max_delay=fast"};
  EXPECT_NE(error_of(f).find("--set mlist.max_delay=fast: mlist.max_delay = \"fast\""), std::string::npos)
      << error_of(f);
}

// --mlist-start FILE (mlist.start): a non-negative FIR per axis (a launch's shaper.toml, its axes
// alike or not), with MLIST in the launch; the start is in the fingerprint.
TEST(LaunchConfig, AWarmStartIsANonNegativeShaperPerAxisForMlist) {
  const std::string fir = "amplitude = [0.5, 0.5]\ntime_s = [0, 0.1]\n";
  const std::string good =
      write("start.toml", "[theta1]\n" + fir + "[theta2]\n" + fir + "[theta3]\namplitude = [1]\ntime_s = [0]\n");
  LaunchFlags f;
  f.mlist_start = good;
  const auto warm = resolve_launch(f, QUELL_DEFAULT_CONFIG);
  ASSERT_TRUE(warm.campaign.mlist_start);
  const shaper::ImpulseSequence half{{0.5, 0.0}, {0.5, 0.1}};
  EXPECT_EQ(*warm.campaign.mlist_start, (std::array<shaper::ImpulseSequence, 3>{half, half, {{1.0, 0.0}}}));
  EXPECT_NE(warm.description.find("mlist start sha256 = "), std::string::npos);
  EXPECT_NE(warm.fingerprint, resolve_launch({}, QUELL_DEFAULT_CONFIG).fingerprint);
  // (write() gives each file a fresh test folder: one file at a time.)
  const std::string one = "amplitude = [1]\ntime_s = [0]\n";
  for (const auto& [text, message] : std::vector<std::pair<std::string, std::string>>{
           {"", "is not a file"},
           {"[theta1]\namplitude = [1.2, -0.2]\ntime_s = [0, 0.1]\n[theta2]\n" + one + "[theta3]\n" + one,
            "theta1.amplitude[1] = -0.2: MLIST's FIR has no negative impulse (MLIST's shaper is non-negative)"},
           {"[theta1]\n" + one + "[theta2]\n" + one + "[theta3]\n" + one, "every axis is unshaped"}}) {
    f.mlist_start = write("bad-start.toml", text);
    if (text.empty()) std::filesystem::remove(f.mlist_start);
    EXPECT_NE(error_of(f).find(message), std::string::npos) << text << " -> " << error_of(f);
  }
  // Axes that differ are kept apart, each its own.
  f.mlist_start =
      write("start.toml", "[theta1]\n" + fir + "[theta2]\namplitude = [0.6, 0.4]\ntime_s = [0, 0.1]\n[theta3]\n" + one);
  const auto apart = resolve_launch(f, QUELL_DEFAULT_CONFIG);
  ASSERT_TRUE(apart.campaign.mlist_start);
  EXPECT_EQ((*apart.campaign.mlist_start)[1], (shaper::ImpulseSequence{{0.6, 0.0}, {0.4, 0.1}}));
  EXPECT_NE(apart.fingerprint, warm.fingerprint);
  f.mode = "none,zv";
  EXPECT_EQ(error_of(f), "--mlist-start (mlist.start): MLIST does not run in this launch (--mode none,zv)");
}

// Flags far from the defaults: trajectory 2, a payload and the largest seed, LIST, MLIST and ZVD,
// and a warm start (a file in the test's folder).
LaunchFlags far_from_the_defaults() {
  const std::string fir = "amplitude = [0.5, 0.5]\ntime_s = [0, 0.1]\n";
  LaunchFlags f;
  f.trajectory = "2";
  f.payload = 61.25;
  f.seed = 9223372036854775807LL;
  f.mode = "none,list,mlist,zvd";
  f.mlist_start = write("start.toml", "[theta1]\n" + fir + "[theta2]\n" + fir + "[theta3]\n" + fir);
  return f;
}

// --print-config prints a launch file that --config reads back to the same launch: the same
// fingerprint and campaign, its placement included, whatever the flags and keys set.
TEST(Parameters, PrintConfigIsALaunchFileThatReadsBackToTheSameLaunch) {
  LaunchFlags f = far_from_the_defaults();
  f.sets = {"list.initial_a1=[0.6, 0.7, 0.8]",
            "list.initial_t2_s=0.09",
            "list.fixed_ist_axes=[1, 3]",
            "run.dt_s=0.0005",
            "mlist.max_delay=0.3",
            "run.external=accel",
            "dds.domain=7",
            "report.plots=false",
            "list.improvement=0.021"};
  f.out = std::filesystem::path(f.mlist_start).parent_path().string() + "/with \"quotes\" and \\";
  const LaunchConfig first = resolve_launch(f, QUELL_DEFAULT_CONFIG);
  const std::string file = (std::filesystem::path(f.mlist_start).parent_path() / "printed.toml").string();
  std::ofstream(file) << config_text(first);  // beside the start (write() would make a fresh folder)
  LaunchFlags again;
  again.config_file = file;
  const LaunchConfig back = resolve_launch(again, QUELL_DEFAULT_CONFIG);
  EXPECT_EQ(back.fingerprint, first.fingerprint) << config_text(first);
  EXPECT_TRUE(back.campaign == first.campaign);
  EXPECT_EQ(back.out_dir, first.out_dir);
  EXPECT_EQ(back.domain, 7u);
  EXPECT_EQ(back.external, first.external);
  EXPECT_FALSE(back.plots);
  EXPECT_EQ(config_text(back), config_text(first));
}

// The launch the launcher hands the learner (resolved_launch.hpp) reads back equal to the one it
// resolved, field by field, the robot's and the servo's parameters included; anything else in its
// place is refused by name.
TEST(ResolvedLaunch, ReadsBackEqualToTheLaunchResolved) {
  LaunchFlags f = far_from_the_defaults();
  f.sets = {"list.initial_a1=[0.6, 0.7, 0.8]", "list.fixed_ist_axes=[1]", "run.dt_s=0.0005", "mlist.max_delay=zvd",
            "run.external=accel"};
  const LaunchConfig resolved = resolve_launch(f, QUELL_DEFAULT_CONFIG);
  ASSERT_FALSE(resolved.external.empty());
  const std::string path = test::test_dir() + "/launch.json";
  write_resolved_launch(path, resolved);
  const LaunchConfig back = read_resolved_launch(path);
  EXPECT_TRUE(back == resolved);
  EXPECT_TRUE(back.campaign.robot_params == resolved.campaign.robot_params);
  EXPECT_TRUE(back.campaign.servo == resolved.campaign.servo);
  EXPECT_EQ(back.campaign.seed, 9223372036854775807ULL);
  EXPECT_EQ(back.fingerprint, resolved.fingerprint);
  EXPECT_EQ(resolved_launch_text(back), resolved_launch_text(resolved));
  for (const auto& [text, message] : std::vector<std::pair<std::string, std::string>>{
           {"{", "launch.json: [json.exception.parse_error"},
           {"{\"format\": \"other\"}", "is not a resolved launch"},
           {"{\"format\": \"quell resolved launch 1\"}", "is not a resolved launch (quell resolved launch 2)"},
           {"{\"format\": \"" + std::string(kResolvedLaunchFormat) + "\", \"launch\": {}}",
            "launch.json: [json.exception.out_of_range"}}) {
    std::ofstream(path) << text;
    try {
      (void)read_resolved_launch(path);
      ADD_FAILURE() << text;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace quell::app
