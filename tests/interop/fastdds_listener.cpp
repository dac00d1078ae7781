// quell_fastdds_listener: an Eclipse Fast DDS program that watches a running Quell launch,
// as an external tool would, and checks what it receives:
//   - Acceleration (lockstep stream, read with a keep-last watcher reader that never holds
//     the lockstep back): per trial, ticks 0, 1, 2, ... in order, finite values, our robot;
//   - TrialResult (event: reliable, transient-local, keep-last 64): finite M, our robot, and
//     its accel_sha256 equal to the SHA-256 of the samples this program received for that
//     trial (docs/architecture.md "The chain of a trial": x, y, z doubles little-endian in tick order), which proves
//     that every sample arrived, bit for bit.
// Exit 0 once --expect-trials results and their complete samples arrived; 1 on a failed
// check or after --timeout-s, naming what is missing; 2 on a bad command line.
#include <openssl/evp.h>

#include <CLI/CLI.hpp>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "AccelerationPubSubTypes.h"
#include "TrialResultPubSubTypes.h"
#include "fastdds_peer.hpp"

namespace {

using namespace std::chrono_literals;
namespace qf = quell::fastdds;
namespace fdds = eprosima::fastdds::dds;

constexpr const char* kProgram = "quell_fastdds_listener";

std::string sha256_hex(const std::vector<double>& values) {
  static_assert(std::endian::native == std::endian::little, "the digest is of little-endian doubles");
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  const bool ok = ctx != nullptr && EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr) == 1 &&
                  EVP_DigestUpdate(ctx, values.data(), values.size() * sizeof(double)) == 1 &&
                  EVP_DigestFinal_ex(ctx, digest, &size) == 1;
  EVP_MD_CTX_free(ctx);
  if (!ok) throw std::runtime_error("SHA-256 failed");
  std::string hex;
  char byte[3];
  for (unsigned int i = 0; i < size; ++i) {
    std::snprintf(byte, sizeof byte, "%02x", digest[i]);
    hex += byte;
  }
  return hex;
}

struct TrialSamples {
  uint32_t count = 0;
  uint32_t next_tick = 0;
  std::vector<double> values;  // x, y, z of every sample in tick order
  // The SHA-256 of `values`, computed when asked and kept until the next sample.
  mutable std::optional<std::string> digest;
  const std::string& sha256() const {
    if (!digest) digest = sha256_hex(values);
    return *digest;
  }
};

struct Result {
  uint32_t run_index = 0;
  std::string mode;
  double M = 0;
  std::string accel_sha256;
};

class Watch {
 public:
  explicit Watch(uint32_t robot) : robot_(robot) {}

  // Throws on a sample of our robot that breaks Quell's contract: a tool downstream could
  // not trust it. Other robots' samples (or wrongly keyed ones) are counted, not checked.
  void on_acceleration(const quell::Acceleration& a) {
    if (a.robot() != robot_) {
      ++foreign_;
      return;
    }
    auto& trial = trials_[a.trial()];
    if (a.tick() != trial.next_tick) {
      fail("Acceleration of trial " + std::to_string(a.trial()) + ": tick " + std::to_string(a.tick()) + " after " +
           std::to_string(trial.count) + " samples (expected tick " + std::to_string(trial.next_tick) + ")");
    }
    const auto& f = a.specific_force_S_m_s2();
    if (!std::isfinite(a.time_s()) || !std::isfinite(f[0]) || !std::isfinite(f[1]) || !std::isfinite(f[2])) {
      fail("Acceleration of trial " + std::to_string(a.trial()) + " tick " + std::to_string(a.tick()) +
           ": a value is not finite");
    }
    trial.values.insert(trial.values.end(), f.begin(), f.end());
    trial.digest.reset();
    ++trial.count;
    ++trial.next_tick;
  }

  void on_result(const quell::TrialResult& r) {
    if (r.robot() != robot_) {
      ++foreign_;
      return;
    }
    if (!std::isfinite(r.M()) || r.M() < 0)
      fail("TrialResult of trial " + std::to_string(r.trial()) + ": M is not a finite >= 0");
    results_[r.trial()] = Result{r.run_index(), r.mode().to_string(), r.M(), r.accel_sha256().to_string()};
  }

  // Trials whose result arrived and whose samples are complete (their digest is the result's).
  [[nodiscard]] std::size_t complete(std::optional<uint32_t> expect_ticks) const {
    std::size_t n = 0;
    for (const auto& [trial, result] : results_) n += is_complete(trial, result, expect_ticks) ? 1 : 0;
    return n;
  }

  [[nodiscard]] bool is_complete(uint32_t trial, const Result& result, std::optional<uint32_t> expect_ticks) const {
    const auto it = trials_.find(trial);
    if (it == trials_.end()) return false;
    if (expect_ticks && it->second.count != *expect_ticks) return false;
    return it->second.sha256() == result.accel_sha256;
  }

  void print(std::ostream& out, std::optional<uint32_t> expect_ticks) const {
    for (const auto& [trial, samples] : trials_) {
      out << kProgram << ": trial " << trial << ": " << samples.count << " Acceleration samples";
      if (samples.count > 0) out << ", ticks 0.." << samples.next_tick - 1;
      const auto it = results_.find(trial);
      if (it == results_.end()) {
        out << "; no TrialResult\n";
        continue;
      }
      const auto& r = it->second;
      out << "; TrialResult run " << r.run_index << " " << r.mode << " M " << r.M << ", digest "
          << (is_complete(trial, r, expect_ticks) ? "equal to" : "DIFFERENT from") << " the samples' ("
          << r.accel_sha256.substr(0, 16) << ")\n";
    }
    for (const auto& [trial, r] : results_) {
      if (!trials_.contains(trial)) out << kProgram << ": trial " << trial << ": TrialResult but no Acceleration\n";
    }
    if (foreign_ > 0) out << kProgram << ": " << foreign_ << " samples of other robots ignored\n";
  }

  void write_json(const std::string& path, std::optional<uint32_t> expect_ticks) const {
    std::ofstream out(path);
    out << "{\"foreign\": " << foreign_ << ", \"trials\": [";
    bool first = true;
    for (const auto& [trial, samples] : trials_) {
      const auto it = results_.find(trial);
      out << (first ? "" : ", ") << "{\"trial\": " << trial << ", \"samples\": " << samples.count << ", \"digest\": \""
          << samples.sha256() << "\", \"result\": ";
      if (it == results_.end()) {
        out << "null";
      } else {
        char m[40];
        std::snprintf(m, sizeof m, "%.17g", it->second.M);
        out << "{\"run_index\": " << it->second.run_index << ", \"mode\": \"" << it->second.mode << "\", \"M\": " << m
            << ", \"accel_sha256\": \"" << it->second.accel_sha256
            << "\", \"complete\": " << (is_complete(trial, it->second, expect_ticks) ? "true" : "false") << "}";
      }
      out << "}";
      first = false;
    }
    out << "]}\n";
  }

 private:
  [[noreturn]] static void fail(const std::string& why) { throw std::runtime_error(why); }

  uint32_t robot_;
  uint64_t foreign_ = 0;  // samples of other robots
  std::map<uint32_t, TrialSamples> trials_;
  std::map<uint32_t, Result> results_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"quell_fastdds_listener: watches a Quell launch with Eclipse Fast DDS and checks what it receives"};
  uint32_t domain = 0, robot = 0, expect_trials = 1, participant_id = 110;
  std::optional<uint32_t> expect_ticks;
  double timeout_s = 120;
  std::string json_path;
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 230));
  app.add_option("--robot", robot, "robot id (the topics' key)");
  app.add_option("--expect-trials", expect_trials, "succeed once this many trials are complete")
      ->check(CLI::Range(1, 10000));
  app.add_option("--expect-ticks", expect_ticks, "samples every trial must have (default: whatever the digest says)");
  app.add_option("--timeout-s", timeout_s, "give up after this long [s]")->check(CLI::Range(1.0, 3600.0));
  app.add_option("--json", json_path, "write what was received to this file");
  app.add_option("--participant-id", participant_id, "Fast DDS participant id (its ports), unique on the host")
      ->check(CLI::Range(qf::kMinParticipantId, qf::kMaxParticipantId - 1));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  qf::install_stop_signals();
  Watch watch(robot);
  const auto finish = [&](int code, const std::string& message) {
    watch.print(std::cout, expect_ticks);
    if (!json_path.empty()) watch.write_json(json_path, expect_ticks);
    std::cout << kProgram << ": " << message << std::endl;
    return code;
  };
  try {
    qf::Peer peer(domain, "fastdds-listener", participant_id);
    const qf::Identity me{"fastdds-listener", robot};
    auto* accel_topic = peer.topic("Acceleration", new quell::AccelerationPubSubType());
    auto* result_topic = peer.topic("TrialResult", new quell::TrialResultPubSubType());
    // Deep enough for several seconds of samples at 1 kHz between two takes.
    auto* accel_reader = peer.reader(accel_topic, qf::watcher_reader_qos(me, 8192));
    auto* result_reader = peer.reader(result_topic, qf::event_reader_qos(me, 64));
    std::cout << kProgram << ": listening on domain " << domain << " for robot " << robot << std::endl;

    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    quell::Acceleration a;
    quell::TrialResult r;
    fdds::SampleInfo info;
    std::set<std::string> writers;  // of Acceleration, said when first matched
    for (;;) {
      // Samples written before a writer matched us are lost to us: say when it did.
      for (const auto& id : peer.matched(accel_reader)) {
        const std::string name = (id.component.empty() ? "an untagged writer" : id.component) +
                                 (id.robot ? " (robot " + std::to_string(*id.robot) + ")" : "");
        if (writers.insert(name).second)
          std::cout << kProgram << ": matched an Acceleration writer: " << name << std::endl;
      }
      while (accel_reader->take_next_sample(&a, &info) == ReturnCode_t::RETCODE_OK) {
        if (info.valid_data) watch.on_acceleration(a);
      }
      while (result_reader->take_next_sample(&r, &info) == ReturnCode_t::RETCODE_OK) {
        if (info.valid_data) watch.on_result(r);
      }
      if (watch.complete(expect_ticks) >= expect_trials) {
        return finish(0, "got " + std::to_string(expect_trials) + " complete trials (every sample, every TrialResult)");
      }
      if (const int s = qf::stop_requested(); s != 0) return finish(130, std::string("stopped by ") + strsignal(s));
      if (std::chrono::steady_clock::now() >= deadline) {
        return finish(1, "FAILED: " + std::to_string(watch.complete(expect_ticks)) + " of " +
                             std::to_string(expect_trials) + " trials complete within " + std::to_string(timeout_s) +
                             " s (see above what arrived)");
      }
      accel_reader->wait_for_unread_message(qf::duration(20ms));
    }
  } catch (const std::exception& e) {
    return finish(1, std::string("FAILED: ") + e.what());
  }
}
