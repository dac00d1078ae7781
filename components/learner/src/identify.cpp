#include "quell/learner/identify.hpp"

#include <fftw3.h>

#include <unsupported/Eigen/LevenbergMarquardt>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "quell/learner/filter.hpp"

namespace quell::learner {

namespace {

// Least squares of x(t) = A e^{−σt} sin(ω t + φ) + c over the window (Eigen's
// Levenberg-Marquardt, the MINPACK algorithm), parameters (A, σ, ω, φ, c).
struct DampedSine : Eigen::DenseFunctor<double> {
  DampedSine(const std::vector<double>& samples, double step)
      : Eigen::DenseFunctor<double>(5, static_cast<int>(samples.size())), x(samples), dt(step) {}
  int operator()(const InputType& p, ValueType& f) const {
    for (int n = 0; n < values(); ++n) {
      const double t = n * dt;
      f[n] = p[0] * std::exp(-p[1] * t) * std::sin(p[2] * t + p[3]) + p[4] - x[static_cast<std::size_t>(n)];
    }
    return 0;
  }
  int df(const InputType& p, JacobianType& J) const {
    for (int n = 0; n < values(); ++n) {
      const double t = n * dt, e = std::exp(-p[1] * t), s = std::sin(p[2] * t + p[3]), c = std::cos(p[2] * t + p[3]);
      J(n, 0) = e * s;
      J(n, 1) = -t * p[0] * e * s;
      J(n, 2) = t * p[0] * e * c;
      J(n, 3) = p[0] * e * c;
      J(n, 4) = 1.0;
    }
    return 0;
  }
  const std::vector<double>& x;
  double dt;
};

std::vector<double> window_of(const std::vector<double>& x, double dt, const ResidualWindow& w) {
  const auto first = static_cast<std::size_t>(std::ceil(w.start_s / dt - 1e-9));
  const auto last = std::min(x.size() - 1, static_cast<std::size_t>(std::floor((w.start_s + w.length_s) / dt + 1e-9)));
  if (first >= last) throw std::runtime_error("identification: the residual window holds no samples");
  return std::vector<double>(x.begin() + static_cast<std::ptrdiff_t>(first),
                             x.begin() + static_cast<std::ptrdiff_t>(last) + 1);
}
}  // namespace

std::vector<double> amplitude_spectrum(const std::vector<double>& signal, double dt, const ResidualWindow& w,
                                       std::size_t padded) {
  const std::vector<double> x = window_of(signal, dt, w);
  if (padded < x.size()) padded = x.size();
  std::unique_ptr<double, decltype(&fftw_free)> in(fftw_alloc_real(padded), &fftw_free);
  std::unique_ptr<fftw_complex, decltype(&fftw_free)> out(fftw_alloc_complex(padded / 2 + 1), &fftw_free);
  // FFTW_ESTIMATE: no timing-dependent planning, so results do not depend on the machine's load.
  fftw_plan plan = fftw_plan_dft_r2c_1d(static_cast<int>(padded), in.get(), out.get(), FFTW_ESTIMATE);
  const std::size_t n = x.size();
  for (std::size_t i = 0; i < padded; ++i) {
    const double hann =
        i < n ? 0.5 - 0.5 * std::cos(2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n - 1)) : 0.0;
    in.get()[i] = i < n ? x[i] * hann : 0.0;
  }
  fftw_execute(plan);
  fftw_destroy_plan(plan);
  std::vector<double> magnitude(padded / 2 + 1);
  for (std::size_t k = 0; k < magnitude.size(); ++k) magnitude[k] = std::hypot(out.get()[k][0], out.get()[k][1]);
  return magnitude;
}

namespace {
// The window's amplitude spectrum, zero-padded to a power of two at least 16 times its length.
struct PaddedSpectrum {
  std::vector<double> magnitude;
  double bin_hz;
};
PaddedSpectrum padded_spectrum(const std::vector<double>& signal, double dt, const ResidualWindow& w) {
  const std::size_t n = window_of(signal, dt, w).size();
  std::size_t padded = 1;
  while (padded < 16 * n) padded *= 2;
  return {amplitude_spectrum(signal, dt, w, padded), 1.0 / (static_cast<double>(padded) * dt)};
}

// The frequency of the maximum at bin k, refined by the parabola through the log magnitudes of
// bins k − 1, k, k + 1.
double refined_frequency(const PaddedSpectrum& s, std::size_t k) {
  const double l = std::log(s.magnitude[k - 1]), c = std::log(s.magnitude[k]), r = std::log(s.magnitude[k + 1]);
  return (static_cast<double>(k) + 0.5 * (l - r) / (l - 2 * c + r)) * s.bin_hz;
}
}  // namespace

double peak_frequency(const std::vector<double>& signal, double dt, const ResidualWindow& w, double min_hz,
                      double max_hz) {
  const PaddedSpectrum s = padded_spectrum(signal, dt, w);
  const std::vector<double>& spectrum = s.magnitude;
  const auto lo = static_cast<std::size_t>(std::ceil(min_hz / s.bin_hz));
  const auto hi = std::min(spectrum.size() - 2, static_cast<std::size_t>(std::floor(max_hz / s.bin_hz)));
  std::size_t peak = lo;
  for (std::size_t k = lo; k <= hi; ++k) {
    if (spectrum[k] > spectrum[peak]) peak = k;
  }
  if (peak == lo || peak == hi || spectrum[peak] <= 0) {
    throw std::runtime_error("identification: no spectral peak inside " + std::to_string(min_hz) + "-" +
                             std::to_string(max_hz) + " Hz");
  }
  return refined_frequency(s, peak);
}

std::optional<SpectralPeak> other_peak(const std::vector<double>& signal, double dt, const ResidualWindow& w,
                                       double main_hz, double lo_hz, double hi_hz) {
  const PaddedSpectrum s = padded_spectrum(signal, dt, w);
  const std::vector<double>& spectrum = s.magnitude;
  const auto main_bin = static_cast<std::size_t>(std::lround(main_hz / s.bin_hz));
  const auto lo = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(std::max(0.0, lo_hz) / s.bin_hz)));
  const auto hi = std::min(spectrum.size() - 2, static_cast<std::size_t>(std::floor(std::max(0.0, hi_hz) / s.bin_hz)));
  if (main_bin >= spectrum.size() || !(spectrum[main_bin] > 0)) return std::nullopt;
  std::optional<std::size_t> peak;
  for (std::size_t k = lo; k <= hi; ++k) {
    // Strictly above its lower neighbour: the parabola through it is never flat.
    const bool local_max = spectrum[k] > spectrum[k - 1] && spectrum[k] >= spectrum[k + 1];
    if (local_max && (!peak || spectrum[k] > spectrum[*peak])) peak = k;
  }
  if (!peak) return std::nullopt;
  return SpectralPeak{refined_frequency(s, *peak), spectrum[*peak] / spectrum[main_bin]};
}

IdentifiedMode identify_mode(const std::vector<double>& signal, double dt, const ResidualWindow& w, double min_hz,
                             double max_hz) {
  IdentifiedMode mode;
  mode.frequency_hz = peak_frequency(signal, dt, w, min_hz, max_hz);
  // A first estimate of the decay from the extrema of the band-limited vibration, then the
  // least-squares fit of a damped sine to the window's samples.
  const IirFilter narrow =
      butterworth_bandpass(2, mode.frequency_hz / 2, std::min(mode.frequency_hz * 2, 0.45 / dt), 1.0 / dt);
  const std::vector<double> raw = window_of(signal, dt, w);
  const std::vector<double> y = window_of(filtfilt(narrow, signal), dt, w);
  double st = 0, sl = 0, stt = 0, stl = 0;
  int count = 0;
  for (std::size_t i = 1; i + 1 < y.size(); ++i) {
    const double m = std::abs(y[i]);
    if (m > std::abs(y[i - 1]) && m >= std::abs(y[i + 1]) && m > 0) {
      const double t = static_cast<double>(i) * dt, lm = std::log(m);
      if (count == 0) mode.amplitude = m;
      st += t;
      sl += lm;
      stt += t * t;
      stl += t * lm;
      ++count;
    }
  }
  if (count < 4) throw std::runtime_error("identification: too few oscillations in the residual window to fit a decay");
  const double sigma0 = std::max(0.0, -(count * stl - st * sl) / (count * stt - st * st));
  const double wd0 = 2 * std::numbers::pi * mode.frequency_hz;
  // Initial phase and amplitude from the first samples' projection on sin/cos.
  double ss = 0, sc = 0;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const double t = static_cast<double>(i) * dt, e = std::exp(-sigma0 * t);
    ss += raw[i] * e * std::sin(wd0 * t);
    sc += raw[i] * e * std::cos(wd0 * t);
  }
  DampedSine model(raw, dt);
  Eigen::VectorXd p(5);
  p << 2 * std::hypot(ss, sc) / static_cast<double>(raw.size()) * 2, sigma0, wd0, std::atan2(sc, ss), 0.0;
  Eigen::LevenbergMarquardt<DampedSine> solver(model);
  solver.minimize(p);
  double sigma = p[1], wd = std::abs(p[2]);
  // The fit can wander off where two modes share the window (it then trades frequency for
  // decay): keep the spectral peak and the extrema's decay unless the fit stays close to them.
  const bool plausible = std::isfinite(sigma) && std::isfinite(wd) && sigma >= 0 && std::abs(wd - wd0) <= 0.1 * wd0 &&
                         sigma <= 2 * sigma0 + 0.02 * wd0 && sigma >= 0.5 * sigma0 - 0.02 * wd0;
  if (!plausible) {
    sigma = sigma0;
    wd = wd0;
  }
  mode.frequency_hz = wd / (2 * std::numbers::pi);
  mode.damping_ratio = sigma / std::sqrt(sigma * sigma + wd * wd);
  mode.natural_hz = mode.frequency_hz / std::sqrt(1 - mode.damping_ratio * mode.damping_ratio);
  mode.extrema = count;
  return mode;
}

}  // namespace quell::learner
