// libFuzzer target: any bytes as a topic sample off the wire, and any sequence of stamps into
// the tick rule. The first byte picks the type; the next sizeof(T) bytes are the sample (every
// bit pattern a deserialised sample may hold: NaNs, enums out of range, strings unterminated),
// or a valid Trial patched byte by byte.
// What invalid_reason accepts must be usable: checked again here independently, and a
// violation traps. The rest of the input is a sequence of (robot, trial, tick, valid) stamps
// for TickSequence, whose accepted ticks must be 0, 1, 2, ... and whose counts must add up.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "quell/lockstep/tick_sequence.hpp"
#include "quell/lockstep/validate.hpp"

namespace {

void require(bool condition) {
  if (!condition) __builtin_trap();
}

template <class T>
std::size_t take(T& out, const uint8_t* data, std::size_t size) {
  std::memset(&out, 0, sizeof out);
  const std::size_t n = size < sizeof out ? size : sizeof out;
  std::memcpy(&out, data, n);
  return n;
}

// Every double of a sample of doubles and uint32 stamps, finite.
template <class T>
void all_finite_after(const T& sample, std::size_t offset) {
  for (std::size_t at = offset; at + sizeof(double) <= sizeof sample; at += sizeof(double)) {
    double v;
    std::memcpy(&v, reinterpret_cast<const char*>(&sample) + at, sizeof v);
    require(std::isfinite(v));
  }
}

void check_trial(const quell_Trial& t) {
  require(t.dt_s >= 1e-4 && t.dt_s <= 0.01);
  require(t.tick_count > 0 && t.point_count >= 1 && t.point_count <= quell_MAX_POINTS);
  require(std::isfinite(t.payload_kg) && t.payload_kg >= 0);
  for (const auto& a : t.shaper) {
    int32_t type;
    std::memcpy(&type, &a.type, sizeof type);
    require(type >= quell_SHAPER_NONE && type <= quell_SHAPER_GIVEN);
    require(a.impulse_count >= 1 && a.impulse_count <= quell_MAX_IMPULSES);
    double sum = 0;
    for (int k = 0; k < a.impulse_count; ++k) {
      require(std::isfinite(a.amplitude[k]) && std::isfinite(a.time_s[k]));
      require(k == 0 ? a.time_s[0] == 0 : a.time_s[k] >= a.time_s[k - 1]);
      sum += a.amplitude[k];
    }
    require(std::abs(sum - 1) <= 1e-9);
  }
  const double duration = t.tick_count * t.dt_s;
  require(t.residual_start_s >= 0 && t.residual_start_s + t.residual_window_s <= duration * (1 + 1e-12));
}

// `first_double`: where the sample's doubles begin (after robot, trial, tick).
template <class T>
std::size_t sample(const uint8_t* data, std::size_t size, std::size_t first_double) {
  T s;
  const std::size_t used = take(s, data, size);
  if (!quell::lockstep::invalid_reason(s)) all_finite_after(s, first_double);
  return used;
}

std::size_t trial(const uint8_t* data, std::size_t size) {
  quell_Trial t;
  const std::size_t used = take(t, data, size);
  if (!quell::lockstep::invalid_reason(t)) check_trial(t);
  return used;
}

// A valid Trial (hold_trial) patched at the (offset, byte) pairs of the input: random bytes
// alone almost never make a Trial whose amplitudes sum to 1.
std::size_t patched_trial(const uint8_t* data, std::size_t size) {
  quell_Trial t = quell::lockstep::hold_trial(0, 1, 100, 1e-3);
  const std::size_t pairs = size < 64 ? size / 3 : 21;
  for (std::size_t i = 0; i < pairs; ++i) {
    const std::size_t offset = (data[3 * i] | (data[3 * i + 1] << 8)) % sizeof t;
    reinterpret_cast<uint8_t*>(&t)[offset] = data[3 * i + 2];
  }
  if (!quell::lockstep::invalid_reason(t)) check_trial(t);
  return 3 * pairs;
}

void tick_rule(const uint8_t* data, std::size_t size) {
  quell::lockstep::TickSequence seq(0, "Fuzz");
  seq.start_trial(1, 64);
  uint32_t accepted = 0, calls = 0, gaps = 0;
  for (std::size_t at = 0; at + 4 <= size; at += 4) {
    const uint32_t robot = data[at] & 1, trial = data[at + 1] & 3, tick = data[at + 2] % 80;
    const bool valid = (data[at + 3] & 7) != 0;
    const auto next = seq.next_tick();
    const auto v = seq.classify(robot, trial, tick, valid);
    ++calls;
    if (v == quell::lockstep::Verdict::kAccept) {
      require(tick == next && robot == 0 && trial == 1 && valid);
      ++accepted;
    }
    if (v == quell::lockstep::Verdict::kGap) {
      require(tick > next);
      ++gaps;
    }
  }
  const auto& d = seq.dropped();
  require(seq.next_tick() == accepted);
  require(accepted + gaps + d.duplicate + d.stale + d.wrong_trial + d.out_of_range + d.invalid + d.foreign == calls);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const uint8_t kind = data[0] % 6;
  ++data;
  --size;
  std::size_t used = 0;
  switch (kind) {
    case 0:
      used = trial(data, size);
      break;
    case 1:
      used = sample<quell_JointTorque>(data, size, offsetof(quell_JointTorque, motor_torque_Nm));
      break;
    case 2:
      used = sample<quell_JointCommand>(data, size, offsetof(quell_JointCommand, position_rad));
      break;
    case 3:
      used = sample<quell_PlantState>(data, size, offsetof(quell_PlantState, time_s));
      break;
    case 4:
      used = sample<quell_Acceleration>(data, size, offsetof(quell_Acceleration, time_s));
      break;
    default:
      used = patched_trial(data, size);
      break;
  }
  tick_rule(data + used, size - used);
  return 0;
}
