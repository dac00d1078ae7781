#include "processes.hpp"

#include <iostream>

#include "quell/node.hpp"

namespace quell::launch {

int run_processes(const learner::LaunchConfig&, const char*) {
  std::cerr << "quell-launch: the five-process deployment is being built (issue #4); use --deployment single\n";
  return kExitBadInput;
}

}  // namespace quell::launch
