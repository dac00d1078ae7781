#include "quell/lockstep/validate.hpp"

#include <gtest/gtest.h>

#include <utility>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>

namespace quell::lockstep {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// A two-point LIST trial of 3 s, as the learner writes one.
quell_Trial list_trial() {
  quell_Trial t = hold_trial(0, 4, 3000, 1e-3);
  std::strncpy(t.mode, "list", sizeof t.mode - 1);
  t.point_count = 2;
  t.points_rad[1][0] = 1.0;
  t.durations_s[0] = 1.0;
  t.payload_kg = 120;
  t.residual_start_s = 1.0;
  t.residual_window_s = 2.0;
  for (auto& a : t.shaper) {
    a.type = quell_SHAPER_LIST;
    a.impulse_count = 2;
    a.amplitude[0] = 0.6;
    a.amplitude[1] = 0.4;
    a.time_s[1] = 0.09;
    a.frequency_hz = 5.6;
    a.damping_ratio = 0.02;
  }
  return t;
}

// The reason `change` makes `list_trial()` impossible, or "" when it stays valid.
std::string reason_after(const std::function<void(quell_Trial&)>& change) {
  quell_Trial t = list_trial();
  change(t);
  return invalid_reason(t).value_or("");
}

TEST(Validate, ATrialAsTheLearnerWritesItAndAHoldTrialAreValid) {
  EXPECT_EQ(invalid_reason(list_trial()), std::nullopt);
  EXPECT_EQ(invalid_reason(hold_trial(3, 0, 100, 1e-3)), std::nullopt);
}

TEST(Validate, AnImpossibleTrialIsRefusedNamingTheFieldAndTheRange) {
  EXPECT_EQ(reason_after([](auto& t) { t.shaper[0].amplitude[0] = 1.7, t.shaper[0].amplitude[1] = -0.7; }),
            "shaper[0].amplitude[0] (A1) = 1.7 is outside [0.5, 1]");
  EXPECT_EQ(reason_after([](auto& t) { t.shaper[2].amplitude[0] = 0.45, t.shaper[2].amplitude[1] = 0.55; }),
            "shaper[2].amplitude[0] (A1) = 0.45 is outside [0.5, 1]");
  EXPECT_EQ(reason_after([](auto& t) { t.shaper[1].time_s[1] = 0; }), "shaper[1].time_s[1] (T2) = 0 must be > 0");
  EXPECT_EQ(reason_after([](auto& t) { t.shaper[1].time_s[1] = -0.1; }),
            "shaper[1].time_s[1] = -0.1 is outside [0, 10] s");
  EXPECT_EQ(reason_after([](auto& t) { t.shaper[0].amplitude[1] = 0.5; }),
            "shaper[0]: amplitudes sum to 1.1, not 1 (the move would end elsewhere)");
  EXPECT_EQ(reason_after([](auto& t) { t.shaper[0].amplitude[1] = kNaN; }),
            "shaper[0].amplitude[1] = nan is not finite");
  EXPECT_EQ(reason_after([](auto& t) { t.shaper[0].impulse_count = 65; }),
            "shaper[0].impulse_count = 65 is outside [1, 64]");
  EXPECT_EQ(reason_after([](auto& t) {
              const int32_t bogus = 42;  // as a sample off the wire may hold it
              std::memcpy(&t.shaper[0].type, &bogus, sizeof bogus);
            }),
            "shaper[0].type = 42 is no known shaper");
  EXPECT_EQ(reason_after([](auto& t) { t.shaper[0].time_s[0] = 0.01; }),
            "shaper[0].time_s[0] = 0.01: the first impulse is at 0");
  EXPECT_EQ(reason_after([](auto& t) { t.payload_kg = -5; }), "payload_kg = -5 is outside [0, 200] kg");
  EXPECT_EQ(reason_after([](auto& t) { t.payload_kg = 1e9; }), "payload_kg = 1e+09 is outside [0, 200] kg");
  EXPECT_EQ(reason_after([](auto& t) { t.dt_s = 0; }), "dt_s = 0 is outside [0.0001, 0.01] s");
  EXPECT_EQ(reason_after([](auto& t) { t.dt_s = kInf; }), "dt_s = inf is not finite");
  EXPECT_EQ(reason_after([](auto& t) { t.tick_count = 0; }),
            "tick_count = 0 at dt_s 0.001 is outside (0, 100000] s of trial");
  EXPECT_EQ(reason_after([](auto& t) { t.point_count = 0; }), "point_count = 0 is outside [1, 8]");
  EXPECT_EQ(reason_after([](auto& t) { t.points_rad[1][2] = kNaN; }), "points_rad[1][2] = nan is not finite");
  EXPECT_EQ(reason_after([](auto& t) { t.durations_s[0] = 0; }), "durations_s[0] = 0 is outside [0.01, 60] s");
  EXPECT_EQ(reason_after([](auto& t) { t.ramp_fraction = 0.7; }), "ramp_fraction = 0.7 is outside [0.01, 0.5]");
  EXPECT_EQ(reason_after([](auto& t) { t.residual_start_s = 5; }),
            "residual_start_s = 5 is outside [0, 3] s (the trial's length)");
  EXPECT_EQ(reason_after([](auto& t) { t.residual_window_s = 2.5; }),
            "residual_window_s = 2.5 is outside [0.001, 2] s (what is left of the trial)");
  EXPECT_EQ(reason_after([](auto& t) { t.mode[0] = '\0'; }), "mode is empty");
}

// Every IDL shaper type with its design's number of impulses (the paper's eq. 15 form: the
// first at 0, times rising, amplitudes summing to 1) passes; one impulse more or fewer is
// refused, naming the type's count. The counts are written out here, apart from the code's.
TEST(Validate, ShapersOfEveryKindWithTheirOwnImpulsesPass) {
  const std::pair<quell_ShaperType, int> kinds[] = {
      {quell_SHAPER_ZV, 2},       {quell_SHAPER_ZVD, 3},   {quell_SHAPER_MZV, 3},
      {quell_SHAPER_EI, 3},       {quell_SHAPER_IST, 2},   {quell_SHAPER_EI_2HUMP, 4},
      {quell_SHAPER_EI_3HUMP, 5}, {quell_SHAPER_TVIST, 2}, {quell_SHAPER_LIST, 2}};
  auto shaper = [](quell_AxisShaper& a, quell_ShaperType type, int count) {
    a.type = type;
    a.impulse_count = static_cast<uint8_t>(count);
    for (int k = 0; k < count; ++k) a.amplitude[k] = 1.0 / count, a.time_s[k] = 0.05 * k;
  };
  for (const auto& kind : kinds) {
    const quell_ShaperType type = kind.first;  // named copies: lambdas capture no structured bindings in clang 14
    const int count = kind.second;
    const std::string name = "type " + std::to_string(static_cast<int>(type));
    EXPECT_EQ(reason_after([&](auto& t) { shaper(t.shaper[0], type, count); }), "") << name;
    for (int wrong : {count - 1, count + 1}) {
      EXPECT_EQ(reason_after([&](auto& t) { shaper(t.shaper[2], type, wrong); }),
                "shaper[2].impulse_count = " + std::to_string(wrong) + ": a shaper of type " +
                    std::to_string(static_cast<int>(type)) + " has " + std::to_string(count))
          << name;
    }
  }
  // The unshaped axis: one impulse of 1 at 0 beside a shaped one.
  EXPECT_EQ(reason_after([&](auto& t) {
              shaper(t.shaper[0], quell_SHAPER_EI_3HUMP, 5);
              t.shaper[1] = quell_AxisShaper{quell_SHAPER_NONE, 1, {1}, {0}, 0, 0};
            }),
            "");
}

// MLIST's FIR: up to MAX_IMPULSES non-negative impulses; every other type has its design's count.
TEST(Validate, AnMlistFirOfEveryImpulsePassesAndOtherTypesKeepTheirCounts) {
  auto fir = [](quell_AxisShaper& a, int count) {
    a.type = quell_SHAPER_MLIST;
    a.impulse_count = static_cast<uint8_t>(count);
    for (int k = 0; k < count; ++k) a.amplitude[k] = 1.0 / count, a.time_s[k] = 0.006 * k;
  };
  EXPECT_EQ(reason_after([&](auto& t) { fir(t.shaper[0], quell_MAX_IMPULSES); }), "");
  EXPECT_EQ(reason_after([&](auto& t) { fir(t.shaper[2], 1); }), "");
  EXPECT_EQ(reason_after([&](auto& t) {
              fir(t.shaper[1], 3);
              t.shaper[1].amplitude[0] = -0.5;
              t.shaper[1].amplitude[1] = t.shaper[1].amplitude[2] = 0.75;
            }),
            "shaper[1].amplitude[0] = -0.5: MLIST's FIR has no negative impulse");
  EXPECT_EQ(reason_after([&](auto& t) {
              fir(t.shaper[0], 40);
              t.shaper[0].type = quell_SHAPER_LIST;
            }),
            "shaper[0].impulse_count = 40: a shaper of type 9 has 2");
  EXPECT_EQ(reason_after([](auto& t) {
              const int32_t next = quell_SHAPER_GIVEN + 1;
              std::memcpy(&t.shaper[0].type, &next, sizeof next);
            }),
            "shaper[0].type = 12 is no known shaper");
}

TEST(Validate, StreamSamplesOutsideAnyPhysicalRangeAreRefused) {
  quell_Acceleration a{};
  a.time_s = 1.0;
  a.specific_force_S_m_s2[2] = 9.81;
  EXPECT_EQ(invalid_reason(a), std::nullopt);
  a.specific_force_S_m_s2[1] = 1e9;
  EXPECT_EQ(invalid_reason(a), "specific_force_S_m_s2[1] = 1e+09 is outside [-2000, 2000] m/s²");
  a.specific_force_S_m_s2[1] = kNaN;
  EXPECT_EQ(invalid_reason(a), "specific_force_S_m_s2[1] = nan is not finite");
  a.specific_force_S_m_s2[1] = 0;
  a.time_s = -1;
  EXPECT_EQ(invalid_reason(a), "time_s = -1 is outside [0, 100000] s");

  quell_JointTorque tau{};
  tau.motor_torque_Nm[0] = 149;
  EXPECT_EQ(invalid_reason(tau), std::nullopt);
  tau.motor_torque_Nm[2] = -2e4;
  EXPECT_EQ(invalid_reason(tau), "motor_torque_Nm[2] = -20000 is outside [-10000, 10000] N·m");

  quell_JointCommand c{};
  EXPECT_EQ(invalid_reason(c), std::nullopt);
  c.velocity_rad_s[0] = kInf;
  EXPECT_EQ(invalid_reason(c), "velocity_rad_s[0] = inf is not finite");

  quell_PlantState s{};
  s.motor_angle_rad[1] = 500;  // a geared motor turns far: fine
  EXPECT_EQ(invalid_reason(s), std::nullopt);
  s.link_angle_rad[1] = 500;
  EXPECT_EQ(invalid_reason(s), "link_angle_rad[1] = 500 is outside [-100, 100] rad");
}

}  // namespace
}  // namespace quell::lockstep
