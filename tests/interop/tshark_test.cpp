// Wireshark's RTPS dissector reads a launch's traffic: a capture on lo (the test's own network
// namespace, so only this launch is on it) names every Quell topic with its type, as the
// discovery data of the IDL types announces them.
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
#include <set>
#include <sstream>

#include "interop.hpp"
#include "skip.hpp"

namespace quell::test {
namespace {

using namespace std::chrono_literals;

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, separator);) parts.push_back(part);
  return parts;
}

class Tshark : public InteropTest {};

TEST_F(Tshark, ACaptureNamesEveryQuellTopicAndType) {
  if (!in_private_network()) QUELL_SKIP("needs a private network namespace (root): its lo holds only this launch");
  const std::string capture = dir + "/launch.pcapng";
  Child tshark({QUELL_TSHARK_BIN, "-i", "lo", "-f", "udp", "-w", capture}, {}, dir + "/capture.log");
  ASSERT_TRUE(tshark.wait_for_log("Capturing on", 30s)) << tshark.log();
  const auto launch = this->launch("captured", {"--mode", "none", "--deployment", "processes"});
  tshark.signal(SIGINT);  // tshark ends the capture file cleanly on SIGINT
  ASSERT_TRUE(tshark.wait_for(20s).has_value()) << tshark.log();
  ASSERT_EQ(launch.exit_code, 0) << launch.log;

  Child fields({QUELL_TSHARK_BIN, "-r", capture, "-Y", "rtps.param.topicName", "-T", "fields", "-e",
                "rtps.param.topicName", "-e", "rtps.param.typeName"},
               {}, dir + "/fields.txt");
  ASSERT_EQ(fields.wait_for(60s), 0) << fields.log().substr(0, 2000);
  // One line per packet: topic names, a tab, type names; several of each comma-separated,
  // in the same order.
  std::set<std::pair<std::string, std::string>> seen;
  std::ifstream in(dir + "/fields.txt");
  for (std::string line; std::getline(in, line);) {
    const auto columns = split(line, '\t');
    if (columns.size() != 2) continue;  // tshark's own notes
    const auto topics = split(columns[0], ',');
    const auto types = split(columns[1], ',');
    for (std::size_t i = 0; i < topics.size() && i < types.size(); ++i) seen.emplace(topics[i], types[i]);
  }
  for (const char* topic :
       {"Trial", "JointCommand", "JointTorque", "PlantState", "Acceleration", "Status", "TrialResult"}) {
    EXPECT_TRUE(seen.contains({topic, std::string("quell::") + topic})) << topic << " with type quell::" << topic;
  }
  for (const auto& [topic, type] : seen) std::cout << "seen: " << topic << "  " << type << "\n";
}

}  // namespace
}  // namespace quell::test
