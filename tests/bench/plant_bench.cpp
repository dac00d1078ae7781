// Microbenchmarks of the plant's hot paths: the right-hand side, and one control tick of
// CVODE integration (1 kHz, the default tolerances) while the robot vibrates.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "quell/plant/simulation.hpp"
#include "quell/analysis/modes.hpp"

namespace {

using quell::robot::Vector3;

Vector3 deg(double a, double b, double c) { return Vector3(a, b, c) * (std::numbers::pi / 180.0); }

void BM_PlantRightHandSide(benchmark::State& state) {
  const quell::robot::RobotModel model(quell::robot::RobotParams::defaults());
  quell::robot::State x = model.equilibrium(deg(0, 57, 36));
  x.segment<3>(9) << 0.1, -0.2, 0.3;
  quell::robot::State dx;
  for (auto _ : state) {
    model.derivative(x, Vector3(1, 2, 3), dx);
    benchmark::DoNotOptimize(dx);
  }
}
BENCHMARK(BM_PlantRightHandSide);

void BM_PlantStateJacobianFiniteDifference(benchmark::State& state) {
  const quell::robot::RobotModel model(quell::robot::RobotParams::defaults());
  const quell::robot::State x = model.equilibrium(deg(0, 57, 36));
  for (auto _ : state) benchmark::DoNotOptimize(quell::analysis::state_jacobian(model, x, Vector3(1, 2, 3)));
}
BENCHMARK(BM_PlantStateJacobianFiniteDifference);

void BM_PlantAnalyticJacobian(benchmark::State& state) {
  const quell::robot::RobotModel model(quell::robot::RobotParams::defaults());
  quell::robot::State x = model.equilibrium(deg(0, 57, 36));
  x.segment<3>(9) << 0.1, -0.2, 0.3;
  Eigen::Matrix<double, 12, 12> J;
  for (auto _ : state) {
    model.jacobian(x, Vector3(1, 2, 3), J);
    benchmark::DoNotOptimize(J);
  }
}
BENCHMARK(BM_PlantAnalyticJacobian);

// One tick with a torque that changes every tick (a servo's), so every tick restarts CVODE.
// Argument: the relative tolerance as -log10 (8 is the default), absolute ones scaled alike.
void BM_PlantTick(benchmark::State& state) {
  quell::plant::Tolerances tol;
  const double scale = std::pow(10.0, 8.0 - static_cast<double>(state.range(0)));
  tol.relative *= scale;
  tol.motor_angle_rad *= scale;
  tol.link_angle_rad *= scale;
  tol.motor_rate_rad_s *= scale;
  tol.link_rate_rad_s *= scale;
  quell::plant::PlantSimulation sim(quell::robot::RobotParams::defaults(), deg(0, 57, 36), 1e-3, tol);
  const Vector3 hold = sim.holding_torque();
  long ticks = 0;
  for (auto _ : state) {
    const double t = static_cast<double>(ticks++) * 1e-3;
    sim.step(hold + Vector3(3 * std::sin(20 * t), 2 * std::sin(31 * t), 2 * std::cos(27 * t)));
    benchmark::DoNotOptimize(sim.sample());
  }
  const auto stats = sim.integrator().stats();
  const auto per_tick = [&](long n) { return benchmark::Counter(static_cast<double>(n) / static_cast<double>(ticks)); };
  state.counters["steps/tick"] = per_tick(stats.steps);
  state.counters["rhs/tick"] = per_tick(stats.rhs_evaluations);
  state.counters["jac/tick"] = per_tick(stats.jacobian_evaluations);
}
BENCHMARK(BM_PlantTick)->Arg(8)->Arg(7)->Arg(6)->Arg(10);

}  // namespace

BENCHMARK_MAIN();
