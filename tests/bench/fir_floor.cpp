// How low can MLIST's shaper family get on the plant itself? A study, not a test: for one
// launch configuration it runs the baseline, 3-hump EI and MLIST (single-process chain, noise
// on), then searches the FIR shapers MLIST can express (the same impulse grid and duration:
// non-negative amplitudes summing to 1, one FIR on every moving axis) for the lowest measured
// M, by NLopt's derivative-free BOBYQA from MLIST's final shaper. Every evaluation is a trial
// on the nonlinear plant with the same noise realisation, so M is a deterministic function of
// the shaper. What it finds bounds from above the floor of the family on that case: how much
// of a gap is the learning rule's, and how much the family's.
//   quell_fir_floor --trajectory 2 --payload 100 [--evaluations 3000]
#include <nlopt.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "direct.hpp"
#include "quell/accel/config.hpp"
#include "quell/app/launch_config.hpp"
#include "quell/app/trial_topic.hpp"
#include "quell/campaign/campaign.hpp"
#include "quell/cli.hpp"
#include "quell/node.hpp"
#include "quell/plant/config.hpp"
#include "quell/shaper/impulses.hpp"

namespace {

using namespace quell;

struct Search {
  campaign::Campaign* campaign;
  std::function<std::vector<Eigen::Vector3d>(const campaign::Trial&)> execute;
  std::array<bool, 3> moving{};
  double spacing_s = 0;
  int evaluations = 0;
  double best = std::numeric_limits<double>::infinity(), M_none = 1, M_reference = 1;
  std::vector<double> best_a;

  double measure(const std::vector<double>& x) {
    double sum = 0;
    for (double v : x) sum += std::max(v, 0.0);
    shaper::ImpulseSequence fir;
    // Tap 0 stays the first impulse even when empty, as MLIST's FIR keeps it (the rule of a shaper).
    for (std::size_t k = 0; k < x.size() && sum > 0; ++k) {
      const double a = std::max(x[k], 0.0);
      if (k == 0 || a > 0) fir.push_back({a / sum, static_cast<double>(k) * spacing_s});
    }
    if (fir.empty()) fir.push_back({1.0, 0.0});
    std::array<campaign::Shaper, 3> shapers{};
    for (int i = 0; i < 3; ++i) {
      if (moving[i]) shapers[i] = campaign::Shaper::of(ShaperType::kMlist, fir);
    }
    // One index, so one noise realisation: M depends on the shaper alone.
    const campaign::Trial trial = campaign->make_trial(1000, "mlist", 1, shapers);
    const double M = campaign->measure_run(trial, execute(trial)).M;
    ++evaluations;
    if (M < best) {
      best = M;
      best_a = x;
    }
    if (evaluations % 200 == 0) {
      std::printf("%5d trials: lowest M %.4f = %.3f x M_none = %.3f x MLIST's final\n", evaluations, best,
                  best / M_none, best / M_reference);
      std::fflush(stdout);
    }
    return M;
  }
};

double objective(unsigned n, const double* x, double*, void* data) {
  return static_cast<Search*>(data)->measure(std::vector<double>(x, x + n));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"quell_fir_floor: the lowest M of any MLIST-family FIR shaper, found by a search on the plant"};
  app::LaunchFlags flags;
  app::add_launch_flags(app, flags);
  int evaluations = 3000;
  bool warp = false;
  app.add_option("--evaluations", evaluations, "trials the search may spend")
      ->transform(decimal<int>())
      ->check(CLI::Range(10, 100000));
  app.add_flag("--warp", warp,
               "first evaluate MLIST's fit (its first trial's FIR) with its impulse times scaled by 0.85-1 and "
               "smoothed by a moving average of 1-7 impulses: what a frequency and a width learned on top of it give");
  return run_program("quell_fir_floor", app, argc, argv, [&] {
    auto config = app::resolve_launch(flags, QUELL_DEFAULT_CONFIG);
    config.campaign.modes = {"3hump_ei", "mlist"};
    const auto chain = launcher::load_chain(config.plant_config, config.campaign.servo, config.accel_config);
    campaign::Campaign campaign(config.campaign);
    Search search;
    search.campaign = &campaign;
    search.execute = [&](const campaign::Trial& t) { return launcher::run_direct(app::to_topic(t), chain); };
    learner::Signals baseline;
    double M_ei3 = 0;
    std::vector<campaign::RunRecord> mlist;
    while (const auto trial = campaign.next()) {
      const campaign::RunRecord r = campaign.observe(search.execute(*trial));
      if (r.mode == "none") {
        search.M_none = r.M;
        baseline = learner::residual_vibration(r.samples, config.campaign.dt_s);
      }
      if (r.mode == "3hump_ei") M_ei3 = r.M;
      if (r.mode == "mlist") mlist.push_back(r);
    }
    if (mlist.empty() || mlist.back().shaper[1].type != ShaperType::kMlist) {
      std::fprintf(stderr, "quell_fir_floor: needs a trajectory that moves the arm (theta2)\n");
      return kExitBadInput;
    }
    // MLIST's grid, as its learner builds it.
    const learner::MlistLearner grid(baseline, config.campaign.dt_s, campaign.window(), campaign.mlist_settings());
    search.spacing_s = grid.tap_spacing_s();
    for (int i = 0; i < 3; ++i) search.moving[i] = mlist.back().shaper[i].type == ShaperType::kMlist;
    // The references again with the search's own noise realisation, so that every ratio below
    // compares shapers, not noise.
    auto on_grid = [&](const campaign::Shaper& a) {
      std::vector<double> y(grid.tap_count(), 0.0);
      for (const auto& impulse : a.impulses)
        y.at(static_cast<std::size_t>(std::lround(impulse.time_s / search.spacing_s))) += impulse.amplitude;
      return y;
    };
    std::vector<double> x = on_grid(mlist.back().shaper[1]);
    search.M_reference = search.measure(on_grid(mlist.back().shaper[1]));
    const double M_fit = search.measure(on_grid(mlist.front().shaper[1]));
    if (warp) {
      // The fit's FIR on the grid, then each (scale, width): times × scale, rounded to the grid;
      // amplitudes averaged over `width` neighbouring impulses (the FIR convolved with a box),
      // cut at D.
      const std::vector<double> fit = on_grid(mlist.front().shaper[1]);
      std::printf("warp of the fit (M %.4f): rows scale, columns moving-average width in impulses\n", M_fit);
      for (double scale : {1.0, 0.95, 0.9, 0.85}) {
        std::printf("  %.2f:", scale);
        for (std::size_t width : {1U, 2U, 3U, 5U, 7U}) {
          std::vector<double> y(fit.size(), 0.0);
          for (std::size_t k = 0; k < fit.size(); ++k) {
            const auto at = static_cast<std::size_t>(std::lround(static_cast<double>(k) * scale));
            for (std::size_t j = 0; j < width && at + j < y.size(); ++j)
              y[at + j] += fit[k] / static_cast<double>(width);
          }
          std::printf("  %.4f", search.measure(y));
          std::fflush(stdout);
        }
        std::printf("\n");
      }
    }
    std::printf(
        "M_none %.4f, 3hump_ei %.4f (the launch's noise); with the search's noise: MLIST's final %.4f (%.3f x "
        "M_none) after %zu trials, its fit %.4f; %zu impulses every %.1f ms\n",
        search.M_none, M_ei3, search.M_reference, search.M_reference / search.M_none, mlist.size(), M_fit,
        grid.tap_count(), 1e3 * search.spacing_s);
    const std::vector<double> start_a = x;
    const auto n = static_cast<unsigned>(x.size());
    nlopt_opt opt = nlopt_create(NLOPT_LN_BOBYQA, n);
    if (!opt) throw std::runtime_error("NLopt could not create its BOBYQA optimiser");
    const std::vector<double> lower(n, 0.0), upper(n, 1.0);
    nlopt_set_lower_bounds(opt, lower.data());
    nlopt_set_upper_bounds(opt, upper.data());
    nlopt_set_min_objective(opt, objective, &search);
    nlopt_set_maxeval(opt, evaluations);
    const std::vector<double> step(n, 0.02);
    nlopt_set_initial_step(opt, step.data());
    double f = 0;
    const nlopt_result result = nlopt_optimize(opt, x.data(), &f);
    nlopt_destroy(opt);
    // The shaper found beside the one it started from, impulse by impulse.
    double sum = 0;
    for (double v : search.best_a) sum += v;
    std::printf("impulse [ms]: start -> found\n");
    for (std::size_t k = 0; k < search.best_a.size(); ++k) {
      const double start = k < start_a.size() ? start_a[k] : 0;
      if (start > 0 || search.best_a[k] > 0)
        std::printf("  %6.1f: %.4f -> %.4f\n", 1e3 * static_cast<double>(k) * search.spacing_s, start,
                    search.best_a[k] / sum);
    }
    std::printf("floor  M = %.4f = %.3f x M_none = %.3f x 3hump_ei = %.3f x MLIST's final (%d trials, NLopt %d)\n",
                search.best, search.best / search.M_none, search.best / M_ei3, search.best / search.M_reference,
                search.evaluations, static_cast<int>(result));
    return kExitOk;
  });
}
