// Runs trials on the plant for a study script: one JSON request per stdin line, one JSON answer
// per stdout line. A study tool, not a test (CI does not run it).
//   request:  {"A": [[...], [...], [...]], "T": [[...], [...], [...]], "csv": "path"}  one FIR per axis
//             (an axis with no impulses is not shaped); "csv" optional: the raw samples t,ax,ay,az
//   answer:   {"M": ..., "M_axis": [...]}
// Every trial has the same noise realisation (one index), so M depends on the shapers alone.
// The trials run in this process, on the single-process chain, whatever --deployment says.
//   quell_trial_server --trajectory 2 --payload 100 < requests > answers
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>

#include "direct.hpp"
#include "quell/app/launch_config.hpp"
#include "quell/app/output.hpp"
#include "quell/app/trial_topic.hpp"
#include "quell/campaign/campaign.hpp"
#include "quell/node.hpp"
#include "quell/shaper/impulses.hpp"

namespace {

struct Request {
  std::array<quell::campaign::Shaper, 3> shapers{};
  std::optional<std::string> csv;
};

// One request line: three FIRs (an empty one leaves its axis unshaped), non-negative
// amplitudes; anything else is refused naming the request.
Request parse_request(const std::string& line, int number) {
  const std::string where = "request " + std::to_string(number) + ": ";
  try {
    const auto req = nlohmann::json::parse(line);
    if (!req.is_object() || !req.contains("A") || !req.contains("T") || !req["A"].is_array() || !req["T"].is_array() ||
        req["A"].size() != 3 || req["T"].size() != 3)
      throw std::invalid_argument("needs \"A\" and \"T\", three lists each");
    Request r;
    for (std::size_t i = 0; i < 3; ++i) {
      const auto& A = req["A"][i];
      const auto& T = req["T"][i];
      if (!A.is_array() || !T.is_array() || A.size() != T.size())
        throw std::invalid_argument("axis " + std::to_string(i + 1) + " needs as many amplitudes as times");
      quell::shaper::ImpulseSequence fir;
      for (std::size_t k = 0; k < A.size(); ++k) {
        const double a = A[k].get<double>();
        if (!(a >= 0)) throw std::invalid_argument("axis " + std::to_string(i + 1) + " has a negative amplitude");
        fir.push_back({a, T[k].get<double>()});
      }
      // A study's delayed shaper (its first impulse after 0) is written as the rule of a shaper
      // writes a delay: an empty impulse at 0 ahead of it.
      if (!fir.empty() && fir.front().time_s > 0) fir.insert(fir.begin(), {0.0, 0.0});
      const std::string axis = "axis " + std::to_string(i + 1);
      if (auto reason = fir.empty() ? std::nullopt : quell::shaper::invalid_reason(fir, axis, {.non_negative = true}))
        throw std::invalid_argument(*reason);
      r.shapers[i] =
          fir.empty() ? quell::campaign::Shaper{} : quell::campaign::Shaper::of(quell::ShaperType::kMlist, fir);
    }
    if (req.contains("csv")) r.csv = req["csv"].get<std::string>();
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(where + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + e.what());
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace quell;
  CLI::App app{"quell_trial_server: trials on the plant, one JSON line each"};
  app::LaunchFlags flags;
  app::add_launch_flags(app, flags);
  return run_program("quell_trial_server", app, argc, argv, [&] {
    auto config = app::resolve_launch(flags, QUELL_DEFAULT_CONFIG);
    // The campaign runs its baseline first (it sets the window and M_none); one cheap mode after.
    config.campaign.modes = {"zv"};
    const auto chain = launcher::load_chain(config.plant_config, config.campaign.servo, config.accel_config);
    campaign::Campaign campaign(config.campaign);
    auto execute = [&](const campaign::Trial& t) { return launcher::run_direct(app::to_topic(t), chain); };
    double M_none = 0;
    while (const auto trial = campaign.next()) {
      const campaign::RunRecord r = campaign.observe(execute(*trial));
      if (r.mode == "none") M_none = r.M;
    }
    std::printf("{\"M_none\": %.17g, \"t_i\": %.17g, \"window\": %.17g}\n", M_none, campaign.window().start_s,
                campaign.window().length_s);
    std::fflush(stdout);
    std::string line;
    for (int number = 1; std::getline(std::cin, line); ++number) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      const Request req = parse_request(line, number);
      const campaign::Trial trial = campaign.make_trial(1000, "mlist", 1, req.shapers);
      const auto samples = execute(trial);
      const auto rec = campaign.measure_run(trial, samples);
      if (req.csv) {
        std::ofstream out(*req.csv);
        out << app::run_csv(samples, config.campaign.dt_s);  // as a launch writes runs/*.csv
        if (!out.flush()) throw std::runtime_error("request " + std::to_string(number) + ": cannot write " + *req.csv);
      }
      std::printf("{\"M\": %.17g, \"M_axis\": [%.17g, %.17g, %.17g]}\n", rec.M, rec.M_axis[0], rec.M_axis[1],
                  rec.M_axis[2]);
      std::fflush(stdout);
    }
    return kExitOk;
  });
}
