// RAII topic, typed writer and typed reader over the Cyclone C API.
#pragma once

#include <dds/dds.h>

#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

#include "quell/dds/error.hpp"
#include "quell/dds/participant.hpp"
#include "quell/dds/qos.hpp"
#include "quell/dds/topics.hpp"

namespace quell::dds {

// Deletes a Cyclone entity when it goes out of scope.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) noexcept : handle_(handle) {}
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  Entity(Entity&& other) noexcept : handle_(other.handle_) { other.handle_ = 0; }
  Entity& operator=(Entity&& other) noexcept;
  ~Entity();

  [[nodiscard]] dds_entity_t handle() const noexcept { return handle_; }

 private:
  dds_entity_t handle_ = 0;
};

// The (component, robot) an entity's QoS was tagged with by Qos::identity(); component empty
// and robot kAnyRobot for entities of tools that set no such user data.
struct Identity {
  std::string component;
  uint32_t robot = Qos::kAnyRobot;
};
Identity identity_of(const dds_qos_t* qos);

// Identities of the entities matched by `entity`: a reader's writers, or a writer's readers.
std::vector<Identity> matched_identities(dds_entity_t entity, bool entity_is_reader);

// How a writer's samples leave the process. kImmediate: each write sends its own datagram.
// kUntilFlush: writes gather in the writer's packet and leave together at Writer::flush() (or
// when the packet is full, or when back-pressure blocks the writer: Cyclone flushes first), so
// a burst of small samples costs the sender and every reader one datagram, not one each.
enum class Sending { kImmediate, kUntilFlush };

// dds_create_writer, with Cyclone 0.10's write batching for kUntilFlush. Its only switch is
// process-wide (dds_write_set_batch) and read when a writer is created, so it is set for this
// one creation and cleared again, under a lock that every writer creation of ours takes.
dds_entity_t create_writer(dds_entity_t participant, dds_entity_t topic, const dds_qos_t* qos, Sending sending,
                           std::string_view topic_name);

template <QuellTopic T>
class Topic {
 public:
  explicit Topic(const Participant& participant)
      : entity_(check(dds_create_topic(participant.handle(), TopicTraits<T>::descriptor(),
                                       std::string(TopicTraits<T>::name).c_str(), nullptr, nullptr),
                      "dds_create_topic", TopicTraits<T>::name)) {}

  [[nodiscard]] dds_entity_t handle() const noexcept { return entity_.handle(); }
  [[nodiscard]] static constexpr std::string_view name() noexcept { return TopicTraits<T>::name; }

 private:
  Entity entity_;
};

template <QuellTopic T>
class Writer {
 public:
  Writer(const Participant& participant, const Topic<T>& topic, const Qos& qos, Sending sending = Sending::kImmediate)
      : entity_(create_writer(participant.handle(), topic.handle(), qos.get(), sending, TopicTraits<T>::name)),
        sending_(sending) {}

  void write(const T& sample) const { check(dds_write(entity_.handle(), &sample), "dds_write", TopicTraits<T>::name); }
  // Sends what kUntilFlush writes have gathered (nothing to do for kImmediate).
  void flush() const {
    if (sending_ == Sending::kUntilFlush) dds_write_flush(entity_.handle());
  }
  [[nodiscard]] Sending sending() const noexcept { return sending_; }

  // Readers currently matched (our own and other processes').
  [[nodiscard]] uint32_t matched_readers() const {
    dds_publication_matched_status_t status{};
    check(dds_get_publication_matched_status(entity_.handle(), &status), "dds_get_publication_matched_status",
          TopicTraits<T>::name);
    return status.current_count;
  }

  [[nodiscard]] dds_entity_t handle() const noexcept { return entity_.handle(); }

 private:
  Entity entity_;
  Sending sending_;
};

template <QuellTopic T>
class Reader {
 public:
  Reader(const Participant& participant, const Topic<T>& topic, const Qos& qos)
      : entity_(check(dds_create_reader(participant.handle(), topic.handle(), qos.get(), nullptr), "dds_create_reader",
                      TopicTraits<T>::name)) {}

  // Takes every available sample on loan and hands each to `visit(const T&, const
  // dds_sample_info_t&)`; the loan is returned even when `visit` throws. Samples without
  // valid data (disposals, unregistrations) are passed too: check info.valid_data.
  template <class Visit>
  std::size_t take_each(Visit&& visit) const {
    constexpr int kBatch = 64;
    std::size_t total = 0;
    for (;;) {
      void* samples[kBatch] = {};
      dds_sample_info_t infos[kBatch];
      const int32_t n =
          check(dds_take(entity_.handle(), samples, infos, kBatch, kBatch), "dds_take", TopicTraits<T>::name);
      if (n == 0) return total;
      struct LoanReturn {
        dds_entity_t reader;
        void** samples;
        int32_t count;
        ~LoanReturn() { dds_return_loan(reader, samples, count); }
      } loan{entity_.handle(), samples, n};
      for (int32_t i = 0; i < n; ++i) visit(*static_cast<const T*>(samples[i]), infos[i]);
      total += static_cast<std::size_t>(n);
      if (n < kBatch) return total;
    }
  }

  // Copy-out take of at most `out.size()` samples; returns how many were taken. For the
  // bounded, string-free types of Quell a copy needs no freeing.
  std::size_t take_into(std::vector<T>& out, std::vector<dds_sample_info_t>& infos) const {
    std::vector<void*> ptrs(out.size());
    for (std::size_t i = 0; i < out.size(); ++i) ptrs[i] = &out[i];
    infos.resize(out.size());
    const auto max = static_cast<uint32_t>(out.size());
    return static_cast<std::size_t>(
        check(dds_take(entity_.handle(), ptrs.data(), infos.data(), max, max), "dds_take", TopicTraits<T>::name));
  }

  [[nodiscard]] uint32_t matched_writers() const {
    dds_subscription_matched_status_t status{};
    check(dds_get_subscription_matched_status(entity_.handle(), &status), "dds_get_subscription_matched_status",
          TopicTraits<T>::name);
    return status.current_count;
  }

  [[nodiscard]] dds_entity_t handle() const noexcept { return entity_.handle(); }

 private:
  Entity entity_;
};

}  // namespace quell::dds
