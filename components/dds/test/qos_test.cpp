// The QoS profiles are applied as named: read back from real entities.
#include <gtest/gtest.h>

#include <array>

#include "process.hpp"
#include "quell/dds/entities.hpp"
#include "quell/dds/qos.hpp"

namespace quell::dds {
namespace {

struct ReadBack {
  dds_reliability_kind_t reliability{};
  dds_duration_t max_blocking{};
  dds_durability_kind_t durability{};
  dds_history_kind_t history{};
  int32_t depth{};
  dds_liveliness_kind_t liveliness{};
  dds_duration_t lease{};
  std::string user_data;
};

ReadBack read_back(dds_entity_t entity) {
  Qos qos;
  EXPECT_EQ(dds_get_qos(entity, qos.get()), DDS_RETCODE_OK);
  ReadBack r;
  EXPECT_TRUE(dds_qget_reliability(qos.get(), &r.reliability, &r.max_blocking));
  EXPECT_TRUE(dds_qget_durability(qos.get(), &r.durability));
  EXPECT_TRUE(dds_qget_history(qos.get(), &r.history, &r.depth));
  EXPECT_TRUE(dds_qget_liveliness(qos.get(), &r.liveliness, &r.lease));
  void* data = nullptr;
  size_t size = 0;
  if (dds_qget_userdata(qos.get(), &data, &size) && data != nullptr) {
    r.user_data.assign(static_cast<const char*>(data), size);
    dds_free(data);
  }
  return r;
}

class QosProfiles : public ::testing::Test {
 protected:
  test::DdsIsolation iso = test::isolate_dds();
  Participant participant{iso.domain, "qos-test"};
};

TEST_F(QosProfiles, LockstepStreamIsReliableKeepAllVolatileWithLease) {
  Topic<quell_PlantState> topic(participant);
  Writer<quell_PlantState> writer(participant, topic, qos::lockstep_stream().identity("plant", 7));
  const auto r = read_back(writer.handle());
  EXPECT_EQ(r.reliability, DDS_RELIABILITY_RELIABLE);
  EXPECT_EQ(r.max_blocking, DDS_SECS(2));
  EXPECT_EQ(r.durability, DDS_DURABILITY_VOLATILE);
  EXPECT_EQ(r.history, DDS_HISTORY_KEEP_ALL);
  EXPECT_EQ(r.liveliness, DDS_LIVELINESS_AUTOMATIC);
  EXPECT_EQ(r.lease, DDS_MSECS(400));
  EXPECT_EQ(r.user_data, "quell:component=plant;robot=7");

  Qos qos;
  ASSERT_EQ(dds_get_qos(writer.handle(), qos.get()), DDS_RETCODE_OK);
  int32_t max_samples = 0, max_instances = 0, max_per_instance = 0;
  ASSERT_TRUE(dds_qget_resource_limits(qos.get(), &max_samples, &max_instances, &max_per_instance));
  EXPECT_EQ(max_per_instance, qos::kLockstepMaxSamplesPerInstance);
  EXPECT_EQ(max_instances, qos::kLockstepMaxInstances);
}

TEST_F(QosProfiles, LatchedStateIsTransientLocalKeepLastOne) {
  Topic<quell_Status> topic(participant);
  Writer<quell_Status> writer(participant, topic, qos::latched_state(std::chrono::milliseconds(300)));
  const auto r = read_back(writer.handle());
  EXPECT_EQ(r.reliability, DDS_RELIABILITY_RELIABLE);
  EXPECT_EQ(r.durability, DDS_DURABILITY_TRANSIENT_LOCAL);
  EXPECT_EQ(r.history, DDS_HISTORY_KEEP_LAST);
  EXPECT_EQ(r.depth, 1);
  EXPECT_EQ(r.lease, DDS_MSECS(300));
}

TEST_F(QosProfiles, EventKeepsTheLastN) {
  Topic<quell_TrialResult> topic(participant);
  Writer<quell_TrialResult> writer(participant, topic, qos::event(32));
  const auto r = read_back(writer.handle());
  EXPECT_EQ(r.durability, DDS_DURABILITY_TRANSIENT_LOCAL);
  EXPECT_EQ(r.history, DDS_HISTORY_KEEP_LAST);
  EXPECT_EQ(r.depth, 32);
}

TEST_F(QosProfiles, ReaderSideRequestsNoLeaseSoAnyWriterMatches) {
  Topic<quell_PlantState> topic(participant);
  Reader<quell_PlantState> reader(participant, topic, qos::for_reader(qos::lockstep_stream()));
  const auto r = read_back(reader.handle());
  EXPECT_EQ(r.history, DDS_HISTORY_KEEP_ALL);
  EXPECT_EQ(r.lease, DDS_INFINITY);
}

TEST_F(QosProfiles, IdentityIsVisibleToMatchedPeers) {
  Topic<quell_JointTorque> topic(participant);
  Writer<quell_JointTorque> writer(participant, topic, qos::lockstep_stream().identity("servo", 3));
  Reader<quell_JointTorque> reader(participant, topic, qos::for_reader(qos::lockstep_stream()).identity("plant", 3));
  std::vector<Identity> ids;
  for (int i = 0; i < 200 && ids.empty(); ++i) {
    ids = matched_identities(reader.handle(), true);
    if (ids.empty()) dds_sleepfor(DDS_MSECS(10));
  }
  ASSERT_EQ(ids.size(), 1u);
  EXPECT_EQ(ids[0].component, "servo");
  EXPECT_EQ(ids[0].robot, 3u);
  const auto readers = matched_identities(writer.handle(), false);
  ASSERT_EQ(readers.size(), 1u);
  EXPECT_EQ(readers[0].component, "plant");
}

// Robots on one domain: a robot's lockstep reader matches its own robot's writer and never
// another's (whose slowness would otherwise hold it back), while a tool with the default
// partition watches both.
TEST_F(QosProfiles, ARobotsLockstepReaderMatchesOnlyItsRobotsWritersAndAToolSeesEvery) {
  Topic<quell_JointTorque> topic(participant);
  Writer<quell_JointTorque> robot0(participant, topic, qos::lockstep_writer(0).identity("servo", 0));
  Writer<quell_JointTorque> robot1(participant, topic, qos::lockstep_writer(1).identity("servo", 1));
  Reader<quell_JointTorque> plant0(participant, topic, qos::lockstep_reader(0).identity("plant", 0));
  Reader<quell_JointTorque> tool(participant, topic, qos::for_reader(qos::lockstep_stream()));
  std::vector<Identity> seen_by_tool;
  for (int i = 0; i < 200 && seen_by_tool.size() < 2; ++i) {
    seen_by_tool = matched_identities(tool.handle(), true);
    if (seen_by_tool.size() < 2) dds_sleepfor(DDS_MSECS(10));
  }
  EXPECT_EQ(seen_by_tool.size(), 2u);
  const auto seen_by_plant0 = matched_identities(plant0.handle(), true);
  ASSERT_EQ(seen_by_plant0.size(), 1u);
  EXPECT_EQ(seen_by_plant0[0].robot, 0u);
  const auto readers_of_robot1 = matched_identities(robot1.handle(), false);
  ASSERT_EQ(readers_of_robot1.size(), 1u) << "only the tool";
  EXPECT_EQ(readers_of_robot1[0].component, "");
  EXPECT_EQ(qos::robot_partition(7), "quell.robot.7");
}

// Writers bound what is unacknowledged; Quell's readers have no sample limit, so that Cyclone's
// receive thread never waits for room in one (qos.hpp; Faults.PausesOfTheLearner...).
TEST_F(QosProfiles, LockstepWritersAreBoundedAndReadersAreNot) {
  Topic<quell_PlantState> topic(participant);
  Writer<quell_PlantState> writer(participant, topic, qos::lockstep_writer(0).identity("plant", 0));
  Reader<quell_PlantState> reader(participant, topic, qos::lockstep_reader(0).identity("servo", 0));
  auto limits = [](dds_entity_t entity) {
    Qos qos;
    EXPECT_EQ(dds_get_qos(entity, qos.get()), DDS_RETCODE_OK);
    int32_t samples = 0;
    int32_t instances = 0;
    int32_t per_instance = 0;
    EXPECT_TRUE(dds_qget_resource_limits(qos.get(), &samples, &instances, &per_instance));
    return std::array<int32_t, 3>{samples, instances, per_instance};
  };
  EXPECT_EQ(limits(writer.handle())[2], qos::kLockstepMaxSamplesPerInstance);
  EXPECT_EQ(limits(reader.handle())[0], DDS_LENGTH_UNLIMITED);
  EXPECT_EQ(limits(reader.handle())[2], DDS_LENGTH_UNLIMITED);
  EXPECT_EQ(read_back(reader.handle()).history, DDS_HISTORY_KEEP_ALL);
}

TEST(Identity, ParsesOnlyQuellUserData) {
  Qos qos;
  const std::string other = "somebody else's data";
  dds_qset_userdata(qos.get(), other.data(), other.size());
  EXPECT_EQ(identity_of(qos.get()).component, "");
  EXPECT_EQ(identity_of(qos.get()).robot, Qos::kAnyRobot);
  qos.identity("accel", 12);
  EXPECT_EQ(identity_of(qos.get()).component, "accel");
  EXPECT_EQ(identity_of(qos.get()).robot, 12u);
  EXPECT_EQ(identity_of(nullptr).component, "");
}

}  // namespace
}  // namespace quell::dds
