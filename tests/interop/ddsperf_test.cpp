// Cyclone's ddsperf on a launch's own domain, with the same loopback configuration and
// discovery tag (so that its participants and Quell's discover each other), exchanging ping/pong
// and a 1 kHz stream while the launch runs: the launch's results are not changed by it.
#include <dds/dds.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include "interop.hpp"
#include "quell/dds/participant.hpp"

namespace quell::test {
namespace {

using namespace std::chrono_literals;

class Ddsperf : public InteropTest {};

// The user data of every participant that a participant of the test's own domain and discovery
// tag discovers while it runs: Quell's read "quell:component=NAME" (quell/identity_tag.hpp),
// ddsperf's "DDSPerf:N:PID:HOST". Taken from the built-in topic by a thread of its own until stopped.
class ParticipantWatch {
 public:
  explicit ParticipantWatch(uint32_t domain)
      : participant_(domain, "ddsperf-watch"),
        reader_(dds_create_reader(participant_.handle(), DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr)),
        thread_([this] { run(); }) {}
  ~ParticipantWatch() {
    stop_ = true;
    thread_.join();
  }
  ParticipantWatch(const ParticipantWatch&) = delete;
  ParticipantWatch& operator=(const ParticipantWatch&) = delete;
  [[nodiscard]] std::set<std::string> seen() {
    std::lock_guard lock(mutex_);
    return seen_;
  }

 private:
  void run() {
    while (!stop_) {
      void* samples[16] = {};
      dds_sample_info_t infos[16];
      const dds_return_t n = reader_ > 0 ? dds_take(reader_, samples, infos, 16, 16) : 0;
      for (dds_return_t i = 0; i < n; ++i) {
        const auto* p = static_cast<const dds_builtintopic_participant_t*>(samples[i]);
        void* data = nullptr;
        size_t size = 0;
        if (infos[i].valid_data && p->qos != nullptr && dds_qget_userdata(p->qos, &data, &size) && data != nullptr) {
          std::lock_guard lock(mutex_);
          seen_.insert(std::string(static_cast<const char*>(data), size));
        }
        dds_free(data);
      }
      if (n > 0) dds_return_loan(reader_, samples, n);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  dds::Participant participant_;
  dds_entity_t reader_;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::set<std::string> seen_;
  std::thread thread_;
};

TEST_F(Ddsperf, AnotherApplicationOnTheDomainLeavesTheDigestsUnchanged) {
  const std::vector<std::string> modes{"--mode", "none,ist"};
  // The reference: one process, no DDS (the same digests as five processes: launch_test).
  auto args = modes;
  args.insert(args.end(), {"--deployment", "single"});
  const auto reference = launch("reference", args);
  ASSERT_EQ(reference.exit_code, 0) << reference.log;

  // deploy/cyclonedds-loopback.xml as a file, as a user would run a tool; QUELL_DDS_TAG (set
  // by isolate_dds, inherited) is the launch's tag too.
  const std::map<std::string, std::string> perf_env{
      {"CYCLONEDDS_URI", "file://" + std::string(QUELL_DEPLOY_DIR) + "/cyclonedds-loopback.xml"}};
  const std::string domain = std::to_string(iso.domain);
  ParticipantWatch watch(iso.domain);
  Child pong({QUELL_DDSPERF_BIN, "-i", domain, "-D", "60", "pong", "sub"}, perf_env, dir + "/ddsperf-pong.log");
  Child ping({QUELL_DDSPERF_BIN, "-i", domain, "-D", "60", "ping", "500Hz", "pub", "1kHz", "size", "1k"}, perf_env,
             dir + "/ddsperf-ping.log");
  // Both ddsperf processes discovered each other before the launch starts.
  ASSERT_TRUE(ping.wait_for_log("participant", 10s) && pong.wait_for_log("size 1024", 20s)) << pong.log() << ping.log();

  args = modes;
  args.insert(args.end(), {"--deployment", "processes"});
  const auto shared = launch("shared", args);
  ASSERT_TRUE(ping.running() && pong.running()) << "ddsperf ran through the whole launch\n" << pong.log() << ping.log();
  ping.signal(SIGINT);
  pong.signal(SIGINT);
  EXPECT_TRUE(ping.wait_for(10s).has_value());
  EXPECT_TRUE(pong.wait_for(10s).has_value());
  ASSERT_EQ(shared.exit_code, 0) << shared.log << "\n" << pong.log();
  EXPECT_EQ(digests(shared.summary), digests(reference.summary));
  EXPECT_EQ(digests(shared.summary).size(), 2u);
  // Both ddsperf processes and every one of Quell's were on the domain and tag the watch used:
  // they discovered each other (a ddsperf on another domain or tag would pass the rest).
  const auto seen = watch.seen();
  for (const char* component : {"plant", "servo", "shaper", "accel", "learner"}) {
    const std::string tag = "quell:component=" + std::string(component);
    EXPECT_TRUE(std::any_of(seen.begin(), seen.end(),
                            [&](const std::string& u) { return u == tag || u.rfind(tag + ";", 0) == 0; }))
        << component << " was not seen";
  }
  for (Child* perf : {&ping, &pong}) {
    EXPECT_TRUE(std::any_of(seen.begin(), seen.end(),
                            [&](const std::string& u) {
                              return u.starts_with("DDSPerf:") &&
                                     u.find(":" + std::to_string(perf->pid()) + ":") != std::string::npos;
                            }))
        << "ddsperf " << perf->pid() << " was not seen among:\n"
        << [&] {
             std::string all;
             for (const auto& u : seen) all += "  " + u + "\n";
             return all;
           }();
  }
}

}  // namespace
}  // namespace quell::test
