// What a component concludes about its peers from Status and liveliness.
#include "quell/lockstep/peer_table.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace quell::lockstep {
namespace {

using namespace std::chrono_literals;
using Clock = PeerTable::Clock;

quell_Status status(const char* component, quell_StatusState state, uint32_t trial, const char* text = "") {
  quell_Status s{};
  std::strncpy(s.component, component, sizeof s.component - 1);
  s.state = state;
  s.trial = trial;
  std::strncpy(s.text, text, sizeof s.text - 1);
  return s;
}

TEST(PeerTable, AReportedErrorIsAFaultNamingThePeer) {
  PeerTable table("plant", "learner", 1s);
  table.on_status(status("servo", quell_STATUS_READY, 0), 11);
  EXPECT_FALSE(table.fault(Clock::now()));
  table.on_status(status("servo", quell_STATUS_ERROR, 0, "torque limit"), 11);
  const auto fault = table.fault(Clock::now());
  ASSERT_TRUE(fault);
  EXPECT_EQ(*fault, "servo failed in trial 0: torque limit");
}

TEST(PeerTable, LostLivelinessIsAFaultOnlyAfterTheGrace) {
  PeerTable table("plant", "learner", 1s);
  const auto t0 = Clock::now();
  table.on_status(status("servo", quell_STATUS_READY, 4), 11);
  table.on_liveliness(11, false, t0);
  EXPECT_FALSE(table.fault(t0 + 999ms));
  ASSERT_TRUE(table.next_deadline());
  EXPECT_EQ(*table.next_deadline(), t0 + 1s);
  const auto fault = table.fault(t0 + 1001ms);
  ASSERT_TRUE(fault);
  EXPECT_NE(fault->find("servo lost liveliness"), std::string::npos) << *fault;
  EXPECT_NE(fault->find("died or stalled"), std::string::npos) << *fault;
}

TEST(PeerTable, LivelinessRegainedWithinTheGraceIsNoFault) {
  PeerTable table("plant", "learner", 1s);
  const auto t0 = Clock::now();
  table.on_status(status("servo", quell_STATUS_READY, 4), 11);
  table.on_liveliness(11, false, t0);
  table.on_liveliness(11, true, t0 + 500ms);
  EXPECT_FALSE(table.fault(t0 + 5s));
  EXPECT_FALSE(table.next_deadline());
}

TEST(PeerTable, EveryWriterAliveAgainClearsAHiddenReturn) {
  // Two writers lost liveliness and came back in one burst; only the servo's loss was seen.
  PeerTable table("plant", "learner", 1s);
  const auto t0 = Clock::now();
  table.on_status(status("servo", quell_STATUS_READY, 4), 11);
  table.on_liveliness(11, false, t0);
  table.all_alive();
  EXPECT_FALSE(table.fault(t0 + 5s));
  EXPECT_FALSE(table.next_deadline());
}

TEST(PeerTable, LeavingIsAFaultOnlyAfterTheGraceWithoutFinished) {
  PeerTable table("plant", "learner", 1s);
  const auto t0 = Clock::now();
  table.on_status(status("servo", quell_STATUS_DONE, 1), 11);
  table.on_status(status("learner", quell_STATUS_RUNNING, 1), 12);
  table.on_writer_left(11, t0);
  EXPECT_FALSE(table.fault(t0 + 999ms));
  ASSERT_TRUE(table.next_deadline());
  EXPECT_EQ(*table.next_deadline(), t0 + 1s);
  const auto fault = table.fault(t0 + 1001ms);
  ASSERT_TRUE(fault);
  EXPECT_NE(fault->find("servo left"), std::string::npos) << *fault;
}

TEST(PeerTable, LeavingBeforeTheCoordinatorsFinishedArrivesIsNoFault) {
  // The servo saw FINISHED and ended; ours arrives a little later.
  PeerTable table("plant", "learner", 1s);
  const auto t0 = Clock::now();
  table.on_status(status("servo", quell_STATUS_DONE, 1), 11);
  table.on_status(status("learner", quell_STATUS_RUNNING, 1), 12);
  table.on_writer_left(11, t0);
  table.on_status(status("learner", quell_STATUS_FINISHED, 1), 12);
  EXPECT_FALSE(table.fault(t0 + 5s));
  EXPECT_FALSE(table.next_deadline());
}

TEST(PeerTable, APeerThatFinishedMayLeave) {
  PeerTable table("plant", "learner", 1s);
  const auto t0 = Clock::now();
  table.on_status(status("servo", quell_STATUS_FINISHED, 1), 11);
  table.on_writer_left(11, t0);
  EXPECT_FALSE(table.fault(t0 + 5s));
  EXPECT_FALSE(table.next_deadline());
}

TEST(PeerTable, IgnoresItselfAndUnknownWriters) {
  PeerTable table("plant", "learner", 1s);
  table.on_status(status("plant", quell_STATUS_ERROR, 0, "mine"), 5);
  table.on_liveliness(99, false, Clock::now() - 10s);
  table.on_writer_left(98, Clock::now());
  EXPECT_FALSE(table.fault(Clock::now()));
  EXPECT_EQ(table.find("plant"), nullptr);
}

TEST(PeerTable, ListsComponentsByStateAndTrial) {
  PeerTable table("learner", "learner", 1s);
  table.on_status(status("servo", quell_STATUS_READY, 2), 1);
  table.on_status(status("plant", quell_STATUS_READY, 2), 2);
  table.on_status(status("accel", quell_STATUS_READY, 1), 3);
  EXPECT_EQ(table.in_state(quell_STATUS_READY, 2), (std::vector<std::string>{"plant", "servo"}));
}

}  // namespace
}  // namespace quell::lockstep
