// Microbenchmarks of the hot paths beside the plant's (plant_bench.cpp): the shaper's command
// of one tick (fixed and time-varying), the 2-30 Hz band-pass over a trial's residual window,
// one LIST update of an axis, and the frequency map IST and TVIST make between trials.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "quell/learner/filter.hpp"
#include "quell/learner/list.hpp"
#include "quell/motion/trajectory.hpp"
#include "quell/analysis/frequency_map.hpp"
#include "quell/shaper/impulses.hpp"
#include "quell/shaper/shaped_reference.hpp"

namespace {

void BM_ShaperTick(benchmark::State& state) {
  const quell::motion::Trajectory trajectory(quell::motion::table3_trajectory(2));
  const auto zv = quell::shaper::design(quell::shaper::ShaperKind::kZv, 5.7, 0.05);
  const quell::shaper::ShapedReference shaped(trajectory, {zv, zv, zv});
  long tick = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(shaped.at(static_cast<double>(tick) * 1e-3));
    tick = (tick + 1) % 4000;
  }
}
BENCHMARK(BM_ShaperTick);

void BM_ShaperTickTimeVarying(benchmark::State& state) {
  const quell::motion::Trajectory trajectory(quell::motion::table3_trajectory(2));
  const auto zv = quell::shaper::design(quell::shaper::ShaperKind::kZv, 5.7, 0.05);
  const quell::shaper::ShapedReference shaped(trajectory, {zv, zv, zv});
  const quell::shaper::Vector3 a1(0.56, 0.56, 0.56), t2(0.088, 0.087, 0.086), rate(1e-3, 0, -1e-3);
  long tick = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(shaped.at_time_varying(static_cast<double>(tick) * 1e-3, a1, t2, rate));
    tick = (tick + 1) % 4000;
  }
}
BENCHMARK(BM_ShaperTickTimeVarying);

// Zero-phase band-pass of one axis over a residual window of `range(0)` samples (1 kHz).
void BM_BandPassResidualWindow(benchmark::State& state) {
  const auto filter = quell::learner::butterworth_bandpass(2, 2.0, 30.0, 1000.0);
  std::vector<double> x(static_cast<std::size_t>(state.range(0)));
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = std::sin(0.036 * static_cast<double>(i)) * std::exp(-1e-3 * static_cast<double>(i));
  for (auto _ : state) benchmark::DoNotOptimize(quell::learner::filtfilt(filter, x));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_BandPassResidualWindow)->Arg(2000)->Arg(8000);

// One observation and proposal of an axis learner, on a V-shaped M around T2 = 0.09 s.
void BM_ListUpdate(benchmark::State& state) {
  long k = 0;
  quell::learner::AxisLearner learner({0.55, 0.085});
  for (auto _ : state) {
    if (learner.converged() || ++k % 12 == 0) learner = quell::learner::AxisLearner({0.55, 0.085});
    const auto& p = learner.next();
    learner.observe({std::abs(p.T2_s - 0.09) * 10 + std::abs(p.A1 - 0.56), std::nullopt});
    benchmark::DoNotOptimize(learner.next());
  }
}
BENCHMARK(BM_ListUpdate);

// The frequency map of trajectory 2 at 120 kg (conventional IST's mean and TVIST's T2(t)):
// the closed loop linearised on its 2° grid, made once per IST or TVIST trial, between trials.
void BM_FrequencyMapTrajectory2(benchmark::State& state) {
  auto robot = quell::robot::RobotParams::defaults();
  robot.payload_kg = 120;
  const auto servo = quell::servo::ServoParams::defaults();
  const auto points = quell::motion::table3_trajectory(2).points_rad;
  for (auto _ : state) {
    const quell::analysis::FrequencyMap map(robot, servo, 1e-3, points, Eigen::Vector3d(5.97, 5.94, 8.75));
    benchmark::DoNotOptimize(map.frequency_hz(points.back()));
  }
}
BENCHMARK(BM_FrequencyMapTrajectory2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
