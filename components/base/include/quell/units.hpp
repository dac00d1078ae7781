// Unit conversions shared by every component (one definition, so that sources merged into
// one translation unit by a unity build never define them twice).
#pragma once

#include <numbers>

namespace quell {

inline constexpr double kDeg = std::numbers::pi / 180.0;  // radians per degree

}  // namespace quell
