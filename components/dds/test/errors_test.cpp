// Errors carry the call, the entity and Cyclone's own text.
#include <gtest/gtest.h>

#include <thread>

#include <csignal>

#include "process.hpp"
#include "quell/dds/entities.hpp"
#include "quell/dds/waitset.hpp"

namespace quell::dds {
namespace {

TEST(DdsErrors, CarryCallEntityAndRetcodeText) {
  try {
    check(DDS_RETCODE_BAD_PARAMETER, "dds_create_topic", "PlantState");
    FAIL() << "no exception";
  } catch (const DdsError& e) {
    const std::string text = e.what();
    EXPECT_NE(text.find("dds_create_topic"), std::string::npos) << text;
    EXPECT_NE(text.find("PlantState"), std::string::npos) << text;
    EXPECT_NE(text.find(dds_strretcode(DDS_RETCODE_BAD_PARAMETER)), std::string::npos) << text;
    EXPECT_EQ(e.code(), DDS_RETCODE_BAD_PARAMETER);
  }
  EXPECT_EQ(check(5, "dds_take", "x"), 5);
}

TEST(DdsErrors, ARealFailingCallThrowsWithItsText) {
  const auto iso = test::isolate_dds();
  Participant participant(iso.domain, "errors-test");
  Topic<quell_Trial> topic(participant);
  // A reader on a deleted participant's topic handle: Cyclone refuses it.
  const dds_entity_t bogus = 0x7ffffff0;
  try {
    check(dds_create_reader(bogus, topic.handle(), nullptr, nullptr), "dds_create_reader", "Trial");
    FAIL() << "no exception";
  } catch (const DdsError& e) {
    const std::string text = e.what();
    EXPECT_NE(text.find("dds_create_reader failed for Trial: "), std::string::npos) << text;
    EXPECT_LT(e.code(), 0);
  }
}

TEST(DdsErrors, ABadDomainIdNamesTheDomain) {
  const auto iso = test::isolate_dds();
  try {
    Participant participant(DDS_DOMAIN_DEFAULT - 5, "bad-domain");
    FAIL() << "no exception";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("domain"), std::string::npos) << e.what();
  }
}

TEST(Shutdown, TheGuardWakesAWaitAndNamesTheSignal) {
  const auto iso = test::isolate_dds();
  Participant participant(iso.domain, "shutdown-test");
  WaitSet waitset(participant);
  EXPECT_TRUE(waitset.wait_until(WaitSet::Clock::now() + std::chrono::milliseconds(20)).empty());  // plain timeout
  // Requested from another thread while the wait is already blocked (as the signal thread
  // does), well before the wait's own deadline.
  constexpr auto kDelay = std::chrono::milliseconds(300);
  const auto start = WaitSet::Clock::now();
  std::jthread signaller([kDelay] {  // joined on every path out of the test
    std::this_thread::sleep_for(kDelay);
    ShutdownGuard::request(SIGTERM);
  });
  try {
    waitset.wait_until(start + std::chrono::seconds(30));
    ADD_FAILURE() << "no exception";
  } catch (const ShutdownRequested& e) {
    EXPECT_EQ(e.signal_number(), SIGTERM);
    EXPECT_STREQ(e.what(), "stopped by SIGTERM");
  }
  const auto waited = WaitSet::Clock::now() - start;
  signaller.join();
  EXPECT_GE(waited, kDelay) << "the wait ended before the request: it was not blocked";
  EXPECT_LT(waited, std::chrono::seconds(10)) << "the request did not wake the wait";
  ShutdownGuard::clear();
  EXPECT_TRUE(waitset.wait_until(WaitSet::Clock::now() + std::chrono::milliseconds(5)).empty());
}

}  // namespace
}  // namespace quell::dds
