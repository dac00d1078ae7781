// Typed writer and reader in one process: loaned take, copy-out take, and the loopback-only
// default configuration.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "process.hpp"
#include "quell/dds/entities.hpp"
#include "quell/dds/waitset.hpp"

namespace quell::dds {
namespace {

quell_JointTorque torque(uint32_t tick) {
  quell_JointTorque t{};
  t.robot = 1;
  t.tick = tick;
  t.motor_torque_Nm[0] = 0.5 * tick;
  return t;
}

class TypedEntities : public ::testing::Test {
 protected:
  test::DdsIsolation iso = test::isolate_dds();
  Participant participant{iso.domain, "entities-test"};
  Topic<quell_JointTorque> topic{participant};
  Reader<quell_JointTorque> reader{participant, topic, qos::for_reader(qos::lockstep_stream())};
  Writer<quell_JointTorque> writer{participant, topic, qos::lockstep_stream()};

  void await_samples() {
    WaitSet waitset(participant);
    Entity condition(dds_create_readcondition(reader.handle(), DDS_ANY_STATE));
    waitset.attach(condition.handle(), 1);
    EXPECT_FALSE(waitset.wait_until(WaitSet::Clock::now() + std::chrono::seconds(5)).empty());
    waitset.detach(condition.handle());
  }
};

TEST_F(TypedEntities, LoanedTakeVisitsEverySampleInOrder) {
  for (uint32_t n = 0; n < 100; ++n) writer.write(torque(n));
  await_samples();
  std::vector<uint32_t> ticks;
  std::size_t taken = 0;
  for (int attempt = 0; attempt < 100 && ticks.size() < 100; ++attempt) {
    taken += reader.take_each([&](const quell_JointTorque& t, const dds_sample_info_t& info) {
      ASSERT_TRUE(info.valid_data);
      EXPECT_EQ(t.motor_torque_Nm[0], 0.5 * t.tick);
      ticks.push_back(t.tick);
    });
    if (ticks.size() < 100) dds_sleepfor(DDS_MSECS(5));
  }
  ASSERT_EQ(ticks.size(), 100u);
  EXPECT_EQ(taken, 100u);
  for (uint32_t n = 0; n < 100; ++n) EXPECT_EQ(ticks[n], n);
}

TEST_F(TypedEntities, TheLoanIsReturnedWhenTheVisitorThrows) {
  writer.write(torque(1));
  writer.write(torque(2));
  await_samples();
  EXPECT_THROW(reader.take_each([](const quell_JointTorque&, const dds_sample_info_t&) {
    throw std::runtime_error("visitor failed");
  }),
               std::runtime_error);
  writer.write(torque(3));
  await_samples();
  std::size_t seen = 0;
  reader.take_each([&](const quell_JointTorque&, const dds_sample_info_t&) { ++seen; });
  EXPECT_GE(seen, 1u) << "the reader still works after a throwing visitor";
}

TEST_F(TypedEntities, CopyOutTakeFillsTheCallersBuffer) {
  for (uint32_t n = 0; n < 5; ++n) writer.write(torque(n));
  await_samples();
  std::vector<quell_JointTorque> out(8);
  std::vector<dds_sample_info_t> infos;
  std::size_t got = 0;
  for (int attempt = 0; attempt < 100 && got < 5; ++attempt) {
    std::vector<quell_JointTorque> batch(8);
    const std::size_t n = reader.take_into(batch, infos);
    for (std::size_t i = 0; i < n; ++i) out[got++] = batch[i];
    if (got < 5) dds_sleepfor(DDS_MSECS(5));
  }
  ASSERT_EQ(got, 5u);
  for (uint32_t n = 0; n < 5; ++n) EXPECT_EQ(out[n].tick, n);
}

TEST(LoopbackConfig, TheCompiledInConfigurationIsTheDeployedFile) {
  std::ifstream file(QUELL_LOOPBACK_XML_PATH);
  std::stringstream text;
  text << file.rdbuf();
  EXPECT_EQ(text.str(), Participant::builtin_loopback_config());
  const std::string xml = Participant::builtin_loopback_config();
  EXPECT_NE(xml.find(R"(<NetworkInterface name="lo"/>)"), std::string::npos);
  EXPECT_NE(xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_NE(xml.find(R"(<Peer Address="127.0.0.1"/>)"), std::string::npos);
}

TEST(LoopbackConfig, UsedWhenCyclonedds_UriIsUnsetOrEmpty) {
  unsetenv("CYCLONEDDS_URI");
  EXPECT_TRUE(Participant::uses_builtin_loopback_config());
  setenv("CYCLONEDDS_URI", "", 1);
  EXPECT_TRUE(Participant::uses_builtin_loopback_config());
  setenv("CYCLONEDDS_URI", "file:///somewhere.xml", 1);
  EXPECT_FALSE(Participant::uses_builtin_loopback_config());
  unsetenv("CYCLONEDDS_URI");
}

}  // namespace
}  // namespace quell::dds
