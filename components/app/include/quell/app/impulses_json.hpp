// The one JSON form of an impulse sequence, {"A": [amplitudes], "T": [times, s]} (summary.json's
// form of a run's shaper), wherever an application file holds one: quell-learn's state and the
// resolved launch. Read back strictly: as many times as amplitudes (std::invalid_argument).
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "quell/shaper/impulses.hpp"

namespace nlohmann {

template <>
struct adl_serializer<quell::shaper::ImpulseSequence> {
  static void to_json(json& j, const quell::shaper::ImpulseSequence& seq) {
    json A = json::array(), T = json::array();
    for (const auto& impulse : seq) {
      A.push_back(impulse.amplitude);
      T.push_back(impulse.time_s);
    }
    j = {{"A", A}, {"T", T}};
  }
  static void from_json(const json& j, quell::shaper::ImpulseSequence& seq) {
    const auto A = j.at("A").get<std::vector<double>>(), T = j.at("T").get<std::vector<double>>();
    if (A.size() != T.size()) {
      throw std::invalid_argument(std::to_string(A.size()) + " amplitudes and " + std::to_string(T.size()) + " times");
    }
    seq.clear();
    for (std::size_t k = 0; k < A.size(); ++k) seq.push_back({A[k], T[k]});
  }
};

}  // namespace nlohmann
