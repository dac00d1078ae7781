// The single-process chain of a launch, timed by part: for one launch configuration it runs the
// launch's trials as the single-process deployment does (run_direct) and prints, as one JSON
// object, the plant's integration per tick (CVODE, inside PlantSimulation::step) and the whole
// chain per tick, over the runs after the first (as tests/bench/bench.py times a deployment:
// run 0 carries the start-up). The plant's share on these trials is the computing floor of a
// lockstep tick of the same launch, figure (b) of tests/bench/run.
//   quell_chain_bench --config FILE --trajectory 2 --mode none,ist,tvist
#include <CLI/CLI.hpp>

#include <cstdio>
#include <vector>

#include "direct.hpp"
#include "quell/accel/config.hpp"
#include "quell/app/launch_config.hpp"
#include "quell/app/trial_topic.hpp"
#include "quell/campaign/campaign.hpp"
#include "quell/node.hpp"
#include "quell/plant/config.hpp"

int main(int argc, char** argv) {
  using namespace quell;
  CLI::App app{"quell_chain_bench: a launch's trials in one process, the plant's integration timed apart"};
  app::LaunchFlags flags;
  app::add_launch_flags(app, flags);
  return run_program("quell_chain_bench", app, argc, argv, [&] {
    const auto config = app::resolve_launch(flags, QUELL_DEFAULT_CONFIG);
    const auto chain = launcher::load_chain(config.plant_config, config.campaign.servo, config.accel_config);
    campaign::Campaign campaign(config.campaign);
    std::vector<launcher::DirectTiming> runs;
    while (const auto trial = campaign.next()) {
      runs.emplace_back();
      campaign.observe(launcher::run_direct(app::to_topic(*trial), chain, &runs.back()));
    }
    if (runs.size() < 2) {
      std::fprintf(stderr, "quell_chain_bench: a launch of at least 2 runs is needed (run 0 is not timed)\n");
      return kExitBadInput;
    }
    launcher::DirectTiming after_first;
    for (size_t k = 1; k < runs.size(); ++k) {
      after_first.plant_s += runs[k].plant_s;
      after_first.total_s += runs[k].total_s;
      after_first.ticks += runs[k].ticks;
    }
    const auto per_tick_us = [&](double s) { return 1e6 * s / static_cast<double>(after_first.ticks); };
    std::printf("{\"runs\": %zu, \"ticks\": %llu, \"plant_tick_us\": %.3f, \"chain_tick_us\": %.3f}\n", runs.size(),
                static_cast<unsigned long long>(after_first.ticks), per_tick_us(after_first.plant_s),
                per_tick_us(after_first.total_s));
    return kExitOk;
  });
}
