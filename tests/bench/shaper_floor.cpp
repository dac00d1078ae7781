// How low can any two-impulse shaper get? A study, not a test: for one launch configuration it
// runs the baseline, conventional IST and TVIST (single-process chain, noise on), then searches
// the per-axis two-impulse shapers LIST can express (swing: A1, T2; θ2 and θ3 one shared
// A1, T2, as LIST groups them) for the lowest M: a coarse grid over A1 ∈ [0.5, 1) and T2 ∈
// [0.3, 2.2] × the identified half period, then a pattern search from its best point. It
// prints the best M found and its ratio to M_none: the floor that no learning rule of this
// shaper family beats on this plant, to weigh LIST's result and the targets against.
// --separate-arm then frees θ2 and θ3 from each other (the paper's per-axis shaper: six
// parameters) and goes on with the pattern search from that best point. --restarts N then
// pattern-searches the six parameters again from N random points (seeded by --seed), so that
// the floor is not one search's local minimum. --hold-swing-t2-ms fixes the swing's T2 (its
// A1 stays free): what the arm can do when the swing's T2 is a given one, e.g. the half period
// of its own mode that TVIST applies at the final pose.
//   quell_shaper_floor --trajectory 2 --payload 120 [--grid 6] [--separate-arm] [--restarts 8]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <cstdio>
#include <random>
#include <string>

#include "direct.hpp"
#include "quell/accel/config.hpp"
#include "quell/app/launch_config.hpp"
#include "quell/app/trial_topic.hpp"
#include "quell/campaign/campaign.hpp"
#include "quell/cli.hpp"
#include "quell/node.hpp"
#include "quell/plant/config.hpp"

namespace {

using namespace quell;

campaign::Shaper two_impulse(double A1, double T2) {
  return campaign::Shaper::of(ShaperType::kList, {{A1, 0.0}, {1 - A1, T2}}, 0.5 / T2);
}

struct Point {
  std::array<double, 6> p;  // swing A1, T2; θ2 A1, T2; θ3 A1, T2 (θ3 = θ2 unless separate)
  double M = 1e300;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"quell_shaper_floor: the lowest M of any per-axis two-impulse shaper, found by search"};
  app::LaunchFlags flags;
  app::add_launch_flags(app, flags);
  int grid = 6;
  bool separate_arm = false;
  int restarts = 0;
  double hold_swing_t2_ms = 0;
  app.add_option("--grid", grid, "coarse grid points per parameter")
      ->transform(decimal<int>())
      ->check(CLI::Range(2, 20));
  app.add_flag("--separate-arm", separate_arm, "then search θ2 and θ3 apart (six parameters)");
  app.add_option("--restarts", restarts,
                 "then search the six parameters from this many random points (implies --separate-arm)")
      ->transform(decimal<int>())
      ->check(CLI::Range(0, 1000));
  app.add_option("--hold-swing-t2-ms", hold_swing_t2_ms, "fix the swing's T2 [ms] (its A1 stays free)")
      ->transform(decimal_number())
      ->check(CLI::Range(1.0, 10000.0));
  return run_program("quell_shaper_floor", app, argc, argv, [&] {
    auto config = app::resolve_launch(flags, QUELL_DEFAULT_CONFIG);
    config.campaign.modes = {"ist", "tvist"};
    const auto chain = launcher::load_chain(config.plant_config, config.campaign.servo, config.accel_config);
    campaign::Campaign campaign(config.campaign);
    auto execute = [&](const campaign::Trial& t) { return launcher::run_direct(app::to_topic(t), chain); };
    double M_none = 0;
    while (const auto trial = campaign.next()) {
      const campaign::RunRecord r = campaign.observe(execute(*trial));
      if (r.mode == "none") M_none = r.M;
      std::printf("%-6s M = %.4f  (M_axis %.3f %.3f %.3f)\n", r.mode.c_str(), r.M, r.M_axis[0], r.M_axis[1],
                  r.M_axis[2]);
    }
    const auto& id = campaign.identified();
    if (!id[0] || !id[1]) {
      std::fprintf(stderr, "quell_shaper_floor: needs a trajectory that moves the swing and the arm\n");
      return kExitBadInput;
    }
    const std::array<double, 2> half_period{0.5 / id[0]->natural_hz, 0.5 / id[1]->natural_hz};
    uint32_t index = 1000;
    int trials = 0;
    bool apart = false;  // θ3 has parameters of its own
    auto evaluate = [&](Point& x) {
      if (!apart) {
        x.p[4] = x.p[2];
        x.p[5] = x.p[3];
      }
      for (int k : {0, 2, 4}) {
        const double half = half_period[k == 0 ? 0 : 1];
        x.p[k] = std::clamp(x.p[k], 0.5, 1.0);
        x.p[k + 1] = std::clamp(x.p[k + 1], 0.3 * half, 2.2 * half);
      }
      if (hold_swing_t2_ms > 0) x.p[1] = 1e-3 * hold_swing_t2_ms;
      const campaign::Trial trial =
          campaign.make_trial(index, "list", index,
                              {two_impulse(x.p[0], x.p[1]), two_impulse(x.p[2], x.p[3]), two_impulse(x.p[4], x.p[5])});
      x.M = campaign.measure_run(trial, execute(trial)).M;
      ++index;
      ++trials;
    };
    Point best;
    const int swing_t2_points = hold_swing_t2_ms > 0 ? 1 : grid;
    for (int a = 0; a < grid; ++a)
      for (int b = 0; b < swing_t2_points; ++b)
        for (int c = 0; c < grid; ++c)
          for (int d = 0; d < grid; ++d) {
            const double s = 1.0 / (grid - 1);
            Point x{{0.5 + 0.45 * a * s, half_period[0] * (0.3 + 1.9 * b * s), 0.5 + 0.45 * c * s,
                     half_period[1] * (0.3 + 1.9 * d * s), 0, 0}};
            evaluate(x);
            if (x.M < best.M) best = x;
          }
    std::printf("grid   M = %.4f at swing A1 %.3f T2 %.1f ms, arm A1 %.3f T2 %.1f ms (%d trials)\n", best.M, best.p[0],
                1e3 * best.p[1], best.p[2], 1e3 * best.p[3], trials);
    // Pattern search: try ± a step on each parameter, keep any improvement, halve the steps
    // when none improves, until they fall below 0.5 % of A1 and 0.5 % of T2.
    auto pattern_search = [&](int parameters, Point& from) {
      std::array<double, 6> step{0.45 / (grid - 1), 0.5 * half_period[0] / (grid - 1),
                                 0.45 / (grid - 1), 0.5 * half_period[1] / (grid - 1),
                                 0.45 / (grid - 1), 0.5 * half_period[1] / (grid - 1)};
      while (step[0] > 0.005) {
        bool improved = false;
        for (int k = 0; k < parameters; ++k) {
          if (k == 1 && hold_swing_t2_ms > 0) continue;
          for (double sign : {1.0, -1.0}) {
            Point x = from;
            x.p[k] += sign * step[k];
            evaluate(x);
            if (x.M < from.M) {
              from = x;
              improved = true;
            }
          }
        }
        if (!improved)
          for (auto& s : step) s /= 2;
      }
    };
    // A six-parameter result, flushed: a long search shows each as it ends.
    auto print_six = [&](const char* label, const Point& x) {
      std::printf(
          "%s M = %.4f = %.3f x M_none at swing A1 %.3f T2 %.1f ms, theta2 A1 %.3f T2 %.1f ms, theta3 A1 %.3f T2 "
          "%.1f ms (%d trials)\n",
          label, x.M, x.M / M_none, x.p[0], 1e3 * x.p[1], x.p[2], 1e3 * x.p[3], x.p[4], 1e3 * x.p[5], trials);
      std::fflush(stdout);
    };
    pattern_search(4, best);
    std::printf("floor  M = %.4f = %.3f x M_none at swing A1 %.3f T2 %.1f ms, arm A1 %.3f T2 %.1f ms (%d trials)\n",
                best.M, best.M / M_none, best.p[0], 1e3 * best.p[1], best.p[2], 1e3 * best.p[3], trials);
    if (separate_arm || restarts > 0) {
      apart = true;
      pattern_search(6, best);
      print_six("apart ", best);
    }
    std::mt19937_64 random(config.campaign.seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int r = 1; r <= restarts; ++r) {
      Point start;
      for (int k : {0, 2, 4}) {
        start.p[k] = 0.5 + 0.5 * unit(random);
        start.p[k + 1] = half_period[k == 0 ? 0 : 1] * (0.3 + 1.9 * unit(random));
      }
      evaluate(start);
      pattern_search(6, start);
      print_six(("restart " + std::to_string(r) + ":").c_str(), start);
      if (start.M < best.M) best = start;
    }
    if (restarts > 0) print_six("lowest", best);
    return kExitOk;
  });
}
