#include "quell/shaper/impulses.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace quell::shaper {

std::optional<std::string> invalid_reason(const ImpulseSequence& seq, std::string_view at, const ImpulseRule& rule) {
  std::vector<double> amplitude, time_s;
  for (const auto& impulse : seq) amplitude.push_back(impulse.amplitude), time_s.push_back(impulse.time_s);
  return impulse_rule_reason(amplitude, time_s, at, rule);
}

namespace {
ImpulseSequence normalised(std::vector<double> a, const std::vector<double>& t_over_period, double period) {
  double sum = 0;
  for (double v : a) sum += v;
  ImpulseSequence out;
  for (std::size_t i = 0; i < a.size(); ++i) out.push_back({a[i] / sum, t_over_period[i] * period});
  return out;
}
}  // namespace

ImpulseSequence design(ShaperKind kind, double frequency_hz, double zeta, double v_tol) {
  if (kind == ShaperKind::kNone) return {{1.0, 0.0}};
  if (!(frequency_hz > 0) || !std::isfinite(frequency_hz)) {
    throw std::invalid_argument("shaper design frequency must be positive, got " + std::to_string(frequency_hz));
  }
  if (!(zeta >= 0 && zeta < 1))
    throw std::invalid_argument("damping ratio must be in [0, 1), got " + std::to_string(zeta));
  const double df = std::sqrt(1 - zeta * zeta);
  const double period = 1.0 / (frequency_hz * df);  // damped period T_d
  const double K = std::exp(-zeta * std::numbers::pi / df);
  switch (kind) {
    case ShaperKind::kZv:  // eq. 16 and eq. 17: A1 = 1/(1+K), T2 = π/(ω √(1−ζ²)) = T_d/2
      return normalised({1.0, K}, {0.0, 0.5}, period);
    case ShaperKind::kZvd:
      return normalised({1.0, 2 * K, K * K}, {0.0, 0.5, 1.0}, period);
    case ShaperKind::kMzv: {
      const double Km = std::exp(-0.75 * zeta * std::numbers::pi / df);
      const double a1 = 1 - 1 / std::sqrt(2.0);
      return normalised({a1, (std::sqrt(2.0) - 1) * Km, a1 * Km * Km}, {0.0, 0.375, 0.75}, period);
    }
    case ShaperKind::kEi: {
      const double a1 = 0.25 * (1 + v_tol);
      return normalised({a1, 0.5 * (1 - v_tol) * K, a1 * K * K}, {0.0, 0.5, 1.0}, period);
    }
    case ShaperKind::kEi2Hump: {
      const double v2 = v_tol * v_tol;
      const double x = std::cbrt(v2 * (std::sqrt(1 - v2) + 1));
      const double a1 = (3 * x * x + 2 * x + 3 * v2) / (16 * x);
      const double a2 = (0.5 - a1) * K;
      return normalised({a1, a2, a2 * K, a1 * K * K * K}, {0.0, 0.5, 1.0, 1.5}, period);
    }
    case ShaperKind::kEi3Hump: {
      const double K2 = K * K;
      const double a1 = 0.0625 * (1 + 3 * v_tol + 2 * std::sqrt(2 * (v_tol + 1) * v_tol));
      const double a2 = 0.25 * (1 - v_tol) * K;
      const double a3 = (0.5 * (1 + v_tol) - 2 * a1) * K2;
      return normalised({a1, a2, a3, a2 * K2, a1 * K2 * K2}, {0.0, 0.5, 1.0, 1.5, 2.0}, period);
    }
    case ShaperKind::kNone:
      break;
  }
  return {{1.0, 0.0}};
}

ImpulseSequence two_impulse(double a1, double t2_s) {
  if (!(a1 > 0 && a1 <= 1)) throw std::invalid_argument("A1 must be in (0, 1], got " + std::to_string(a1));
  if (!(t2_s > 0) || !std::isfinite(t2_s))
    throw std::invalid_argument("T2 must be positive, got " + std::to_string(t2_s));
  return {{a1, 0.0}, {1 - a1, t2_s}};
}

double residual_vibration(const ImpulseSequence& impulses, double omega, double zeta) {
  const double wd = omega * std::sqrt(1 - zeta * zeta);
  const double tn = impulses.back().time_s;
  double c = 0, s = 0;
  for (const auto& impulse : impulses) {
    // e^{ζω(T_i − T_N)} folds the overall decay in, avoiding overflow.
    const double decay = std::exp(zeta * omega * (impulse.time_s - tn));
    c += impulse.amplitude * decay * std::cos(wd * impulse.time_s);
    s += impulse.amplitude * decay * std::sin(wd * impulse.time_s);
  }
  return std::sqrt(c * c + s * s);
}

namespace {
constexpr ShaperKind kKinds[] = {ShaperKind::kNone, ShaperKind::kZv,      ShaperKind::kZvd,    ShaperKind::kMzv,
                                 ShaperKind::kEi,   ShaperKind::kEi2Hump, ShaperKind::kEi3Hump};
}  // namespace

std::span<const ShaperKind> shaper_kinds() noexcept { return kKinds; }

ShaperKind parse_shaper_kind(const std::string& name) {
  std::string known;
  for (ShaperKind kind : kKinds) {
    if (name == to_string(kind)) return kind;
    known += (known.empty() ? "" : ", ") + std::string(to_string(kind));
  }
  throw std::invalid_argument("unknown shaper '" + name + "' (" + known + ")");
}

const char* to_string(ShaperKind kind) noexcept {
  switch (kind) {
    case ShaperKind::kNone:
      return "none";
    case ShaperKind::kZv:
      return "zv";
    case ShaperKind::kZvd:
      return "zvd";
    case ShaperKind::kMzv:
      return "mzv";
    case ShaperKind::kEi:
      return "ei";
    case ShaperKind::kEi2Hump:
      return "2hump_ei";
    case ShaperKind::kEi3Hump:
      return "3hump_ei";
  }
  return "?";
}

}  // namespace quell::shaper
