// The Quell topics (idl/): each generated C type with its descriptor and topic name.
#pragma once

#include <dds/dds.h>

#include <string_view>

#include "Acceleration.h"
#include "JointCommand.h"
#include "JointTorque.h"
#include "PlantState.h"
#include "Status.h"
#include "Trial.h"
#include "TrialResult.h"

namespace quell::dds {

template <class T>
struct TopicTraits;  // specialised below for every topic type

#define QUELL_TOPIC(TYPE, NAME)                                                          \
  template <>                                                                            \
  struct TopicTraits<quell_##TYPE> {                                                     \
    static const dds_topic_descriptor_t* descriptor() noexcept { return &quell_##TYPE##_desc; } \
    static constexpr std::string_view name = NAME;                                       \
  };

QUELL_TOPIC(Trial, "Trial")
QUELL_TOPIC(JointCommand, "JointCommand")
QUELL_TOPIC(JointTorque, "JointTorque")
QUELL_TOPIC(PlantState, "PlantState")
QUELL_TOPIC(Acceleration, "Acceleration")
QUELL_TOPIC(Status, "Status")
QUELL_TOPIC(TrialResult, "TrialResult")

#undef QUELL_TOPIC

template <class T>
concept QuellTopic = requires { TopicTraits<T>::name; };

// The lockstep streams: stamped with robot, trial and tick.
template <class T>
concept TickStamped = QuellTopic<T> && requires(const T& sample) {
  sample.robot;
  sample.trial;
  sample.tick;
};

}  // namespace quell::dds
