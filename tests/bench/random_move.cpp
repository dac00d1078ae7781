// The random-move benchmark's moves (tests/bench/random_moves.py): for each generator seed, a
// trajectory file DIR/random-SEED.toml and one JSON line on stdout (seed, file, payload_kg,
// noise_seed, segments, moving axes) from quell/motion/random_move.hpp.
//   quell_random_move --out DIR SEED...
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "quell/motion/random_move.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Writes the random-move benchmark's trajectory files"};
  std::string out;
  std::vector<uint64_t> seeds;
  app.add_option("--out", out, "folder of the trajectory files")->required();
  app.add_option("seeds", seeds, "generator seeds")->required();
  CLI11_PARSE(app, argc, argv);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) {
    std::cerr << "quell_random_move: cannot make " << out << ": " << ec.message() << "\n";
    return 2;
  }
  for (const uint64_t seed : seeds) {
    const auto move = quell::motion::random_move(seed);
    const std::string file = out + "/random-" + std::to_string(seed) + ".toml";
    std::ofstream f(file);
    f << quell::motion::trajectory_file_text(move.spec);
    if (!f.flush()) {
      std::cerr << "quell_random_move: cannot write " << file << "\n";
      return 1;
    }
    std::string moving;
    for (std::size_t i = 0; i < 3; ++i) {
      if (move.moving[i]) moving += (moving.empty() ? "" : ",") + std::to_string(i + 1);
    }
    std::cout << nlohmann::json{{"seed", seed},
                                {"file", file},
                                {"payload_kg", move.payload_kg},
                                {"noise_seed", move.noise_seed},
                                {"segments", move.spec.durations_s.size()},
                                {"duration_s", quell::motion::Trajectory(move.spec).duration()},
                                {"moving", moving}}
                     .dump()
              << "\n";
  }
  return 0;
}
