#include "quell/shaper/shaped_reference.hpp"

#include <cmath>
#include <stdexcept>

#include "quell/limits.hpp"

namespace quell::shaper {

ShapedReference::ShapedReference(const motion::Trajectory& trajectory, std::array<ImpulseSequence, 3> axes)
    : trajectory_(trajectory), axes_(std::move(axes)), end_time_(trajectory.duration()) {
  for (std::size_t i = 0; i < axes_.size(); ++i) {
    if (auto reason = invalid_reason(axes_[i], motion::kAxisNames[i])) throw std::invalid_argument(*reason);
    for (const auto& impulse : axes_[i]) end_time_ = std::max(end_time_, trajectory.duration() + impulse.time_s);
  }
}

motion::JointSample ShapedReference::at(double t) const {
  motion::JointSample out;
  for (int i = 0; i < 3; ++i) {
    for (const auto& impulse : axes_[i]) {
      const motion::JointSample r = trajectory_.at(t - impulse.time_s);
      out.position_rad[i] += impulse.amplitude * r.position_rad[i];
      out.velocity_rad_s[i] += impulse.amplitude * r.velocity_rad_s[i];
      out.acceleration_rad_s2[i] += impulse.amplitude * r.acceleration_rad_s2[i];
    }
  }
  return out;
}

motion::JointSample ShapedReference::at_time_varying(double t, const Vector3& a1, const Vector3& t2_s,
                                                     const Vector3& t2_rate) const {
  motion::JointSample out;
  const motion::JointSample now = trajectory_.at(t);
  for (int i = 0; i < 3; ++i) {
    const motion::JointSample late = trajectory_.at(t - t2_s[i]);
    out.position_rad[i] = a1[i] * now.position_rad[i] + (1 - a1[i]) * late.position_rad[i];
    const double chain = 1 - t2_rate[i];  // d(t − T2(t))/dt
    out.velocity_rad_s[i] = a1[i] * now.velocity_rad_s[i] + (1 - a1[i]) * late.velocity_rad_s[i] * chain;
    out.acceleration_rad_s2[i] =
        a1[i] * now.acceleration_rad_s2[i] + (1 - a1[i]) * late.acceleration_rad_s2[i] * chain * chain;
  }
  return out;
}

}  // namespace quell::shaper
