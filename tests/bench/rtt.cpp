// The DDS round trip of Quell's own layer between two processes, for a PlantState sample
// each way (the size the plant sends every tick): the wrappers, the lockstep QoS (reliable,
// keep-all, liveliness), ping woken by a waitset as the plant is, pong by a waitset as the
// servo is, or (for reference) answering from a data-available listener in the receive thread.
//   quell_rtt_bench pong --domain D [--wake listener|waitset]
//   quell_rtt_bench ping --domain D [--count N] [--warmup W]   prints JSON: rtt percentiles [us]
// Pings go as robot 0, pongs come back as robot 1 on the same topic; neither side hears its
// own writes (ignore-local), so each round trip is one delivery each way.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <thread>
#include <vector>

#include "quell/dds/entities.hpp"
#include "quell/dds/qos.hpp"
#include "quell/dds/waitset.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// QoS variants, to see what a round trip's microseconds go to: Quell's lockstep profile, or
// it with keep-last 1 (ddsperf's ping/pong history) or without a liveliness lease.
quell::dds::Qos profile(const std::string& variant) {
  quell::dds::Qos q = quell::dds::qos::lockstep_stream();
  if (variant == "keep-last") dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, 1);
  if (variant == "no-lease") dds_qset_liveliness(q.get(), DDS_LIVELINESS_AUTOMATIC, DDS_INFINITY);
  return q;
}

struct Endpoint {
  Endpoint(uint32_t domain, const char* name, const std::string& variant)
      : participant(domain, name),
        topic(participant),
        writer(participant, topic, local_ignored(profile(variant))),
        reader(participant, topic, local_ignored(quell::dds::qos::for_reader(profile(variant)))),
        condition(dds_create_readcondition(reader.handle(), DDS_ANY_STATE)),
        waitset(participant) {
    waitset.attach(condition.handle(), 1);
  }
  ~Endpoint() { waitset.detach(condition.handle()); }
  static quell::dds::Qos local_ignored(quell::dds::Qos q) {
    dds_qset_ignorelocal(q.get(), DDS_IGNORELOCAL_PARTICIPANT);
    return q;
  }
  // The next sample from `robot` stamped `tick`; false after `timeout`.
  bool await(uint32_t robot, uint32_t tick, quell_PlantState& out, std::chrono::milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    for (;;) {
      bool got = false;
      reader.take_each([&](const quell_PlantState& s, const dds_sample_info_t& info) {
        if (info.valid_data && s.robot == robot && s.tick == tick) {
          out = s;
          got = true;
        }
      });
      if (got) return true;
      if (Clock::now() >= deadline) return false;
      waitset.wait_until(deadline);
    }
  }
  quell::dds::Participant participant;
  quell::dds::Topic<quell_PlantState> topic;
  quell::dds::Writer<quell_PlantState> writer;
  quell::dds::Reader<quell_PlantState> reader;
  quell::dds::Entity condition;
  quell::dds::WaitSet waitset;
};

// For reference (the servo's way until it went back to a waitset): the answer is written from
// the listener, in the thread that received.
struct ListenerPong {
  explicit ListenerPong(Endpoint& endpoint) : e(endpoint) {}
  Endpoint& e;
  std::mutex mutex;
  uint32_t next = 0;
  Clock::time_point last = Clock::now();
  static void on_data_available(dds_entity_t /*reader*/, void* arg) {
    auto* self = static_cast<ListenerPong*>(arg);
    const std::lock_guard lock(self->mutex);
    self->e.reader.take_each([&](const quell_PlantState& s, const dds_sample_info_t& info) {
      if (!info.valid_data || s.robot != 0 || s.tick != self->next) return;
      quell_PlantState back = s;
      back.robot = 1;
      self->e.writer.write(back);
      ++self->next;
      self->last = Clock::now();
    });
  }
};

int pong_from_listener(uint32_t domain, const std::string& variant) {
  Endpoint e(domain, "pong", variant);
  ListenerPong pong(e);
  dds_listener_t* listener = dds_create_listener(&pong);
  dds_lset_data_available(listener, &ListenerPong::on_data_available);
  dds_set_listener(e.reader.handle(), listener);
  dds_delete_listener(listener);
  const auto started = Clock::now();
  for (;;) {  // until ping has gone: nothing for 5 s (60 s before the first)
    std::this_thread::sleep_for(100ms);
    const std::lock_guard lock(pong.mutex);
    if (pong.next == 0 ? Clock::now() - started > 60s : Clock::now() - pong.last > 5s) break;
  }
  dds_set_listener(e.reader.handle(), nullptr);
  return pong.next == 0 ? 1 : 0;
}

int pong(uint32_t domain, const std::string& variant) {
  Endpoint e(domain, "pong", variant);
  quell_PlantState s{};
  for (uint32_t tick = 0;; ++tick) {
    if (!e.await(0, tick, s, tick == 0 ? 60000ms : 5000ms)) return tick == 0 ? 1 : 0;  // ping has gone
    s.robot = 1;
    e.writer.write(s);
  }
}

int ping(uint32_t domain, uint32_t count, uint32_t warmup, const std::string& variant) {
  Endpoint e(domain, "ping", variant);
  const auto deadline = Clock::now() + 60s;
  while (e.writer.matched_readers() == 0 || e.reader.matched_writers() == 0) {
    if (Clock::now() > deadline) {
      std::fprintf(stderr, "quell_rtt_bench: no pong matched within 60 s\n");
      return 1;
    }
    std::this_thread::sleep_for(10ms);
  }
  std::vector<double> rtt_us;
  rtt_us.reserve(count);
  quell_PlantState s{}, back{};
  for (uint32_t tick = 0; tick < warmup + count; ++tick) {
    s.tick = tick;
    s.time_s = tick * 1e-3;
    const auto sent = Clock::now();
    e.writer.write(s);
    if (!e.await(1, tick, back, 5000ms)) {
      std::fprintf(stderr, "quell_rtt_bench: no pong for tick %u\n", tick);
      return 1;
    }
    if (tick >= warmup) rtt_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - sent).count());
  }
  std::sort(rtt_us.begin(), rtt_us.end());
  auto pct = [&](double p) { return rtt_us[static_cast<std::size_t>(p * static_cast<double>(rtt_us.size() - 1))]; };
  double mean = 0;
  for (double v : rtt_us) mean += v / static_cast<double>(rtt_us.size());
  std::printf(
      "{\"count\": %zu, \"sample_bytes\": %zu, \"mean_us\": %.3f, \"p50_us\": %.3f, \"p90_us\": %.3f, "
      "\"p99_us\": %.3f, \"min_us\": %.3f}\n",
      rtt_us.size(), sizeof(quell_PlantState), mean, pct(0.5), pct(0.9), pct(0.99), rtt_us.front());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Round trip of Quell's DDS layer between two processes"};
  std::string role;
  uint32_t domain = 0, count = 20000, warmup = 2000;
  app.add_option("role", role)->required()->check(CLI::IsMember({"ping", "pong"}));
  app.add_option("--domain", domain)->required();
  app.add_option("--count", count, "round trips measured")->check(CLI::Range(10u, 10000000u));
  app.add_option("--warmup", warmup, "round trips before measuring");
  std::string variant = "lockstep";
  app.add_option("--qos", variant, "lockstep (Quell's), keep-last (history 1), no-lease (no liveliness)")
      ->check(CLI::IsMember({"lockstep", "keep-last", "no-lease"}));
  std::string wake = "listener";
  app.add_option("--wake", wake, "how pong is woken: listener (in the receive thread) or waitset (the servo's way)")
      ->check(CLI::IsMember({"listener", "waitset"}));
  CLI11_PARSE(app, argc, argv);
  try {
    if (role == "ping") return ping(domain, count, warmup, variant);
    return wake == "listener" ? pong_from_listener(domain, variant) : pong(domain, variant);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quell_rtt_bench: %s\n", e.what());
    return 1;
  }
}
