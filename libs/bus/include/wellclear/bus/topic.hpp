#pragma once

#include <string>

#include "wellclear/bus/participant.hpp"
#include "wellclear/bus/topics.hpp"

namespace wellclear::bus {

/// The DDS topic of message type T in a participant (move-only). Readers
/// and writers create their own; Cyclone shares the underlying topic.
template <typename T>
class Topic {
 public:
  explicit Topic(const Participant& participant)
      : entity_(participant,
                dds_create_topic(participant.handle(), TopicTraits<T>::Descriptor(),
                                 TopicTraits<T>::kName, nullptr, nullptr),
                std::string("create topic ") + TopicTraits<T>::kName) {}

  [[nodiscard]] dds_entity_t handle() const { return entity_.handle(); }

 private:
  ChildEntity entity_;
};

}  // namespace wellclear::bus
