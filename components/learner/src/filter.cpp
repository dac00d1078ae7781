#include "quell/learner/filter.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

namespace quell::learner {

namespace {
using Complex = std::complex<double>;

// Coefficients of Π (x − r_i), highest power first (numpy.poly).
std::vector<double> poly(const std::vector<Complex>& roots) {
  std::vector<Complex> c{1.0};
  for (const Complex& r : roots) {
    std::vector<Complex> next(c.size() + 1, 0.0);
    for (std::size_t i = 0; i < c.size(); ++i) {
      next[i] += c[i];
      next[i + 1] -= r * c[i];
    }
    c = std::move(next);
  }
  std::vector<double> real(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) real[i] = c[i].real();
  return real;
}
}  // namespace

IirFilter butterworth_bandpass(int order, double low_hz, double high_hz, double fs) {
  if (order < 1 || !(low_hz > 0) || !(high_hz > low_hz) || !(high_hz < fs / 2)) {
    throw std::invalid_argument("band-pass needs order >= 1 and 0 < low < high < fs/2");
  }
  // Analog Butterworth prototype (scipy.signal.buttap): poles −exp(jπm/(2N)), m = −N+1, ..., N−1.
  std::vector<Complex> prototype;
  for (int m = -order + 1; m < order; m += 2)
    prototype.push_back(-std::exp(Complex(0, std::numbers::pi * m / (2.0 * order))));
  // Pre-warped edges, for the bilinear transform at "fs = 2" on frequencies normalised to Nyquist.
  const double warp_fs = 2.0;
  auto warp = [&](double hz) { return 2 * warp_fs * std::tan(std::numbers::pi * (hz / (fs / 2)) / warp_fs); };
  const double lo = warp(low_hz), hi = warp(high_hz);
  const double bw = hi - lo, w0 = std::sqrt(lo * hi);
  // Low-pass to band-pass (scipy.signal.lp2bp_zpk): each pole splits in two, N zeros at 0.
  std::vector<Complex> poles, zeros(order, 0.0);
  for (const Complex& p : prototype) {
    const Complex scaled = p * bw / 2.0;
    const Complex root = std::sqrt(scaled * scaled - w0 * w0);
    poles.push_back(scaled + root);
  }
  for (const Complex& p : prototype) {
    const Complex scaled = p * bw / 2.0;
    poles.push_back(scaled - std::sqrt(scaled * scaled - w0 * w0));
  }
  double gain = std::pow(bw, order);
  // Bilinear transform (scipy.signal.bilinear_zpk): zeros at infinity go to z = −1.
  const double fs2 = 2 * warp_fs;
  Complex num = 1.0, den = 1.0;
  std::vector<Complex> zd, pd;
  for (const Complex& z : zeros) {
    zd.push_back((fs2 + z) / (fs2 - z));
    num *= fs2 - z;
  }
  for (const Complex& p : poles) {
    pd.push_back((fs2 + p) / (fs2 - p));
    den *= fs2 - p;
  }
  for (std::size_t i = zeros.size(); i < poles.size(); ++i) zd.push_back(-1.0);
  gain *= (num / den).real();
  IirFilter f;
  f.b = poly(zd);
  for (double& v : f.b) v *= gain;
  f.a = poly(pd);
  return f;
}

namespace {
// lfilter over `x` in place (y[k] depends on x[0..k] only, so each output can replace its input).
void lfilter_in_place(const IirFilter& f, std::vector<double>& x, std::vector<double> z) {
  const std::size_t n = std::max(f.a.size(), f.b.size());
  std::vector<double> b = f.b, a = f.a;
  b.resize(n, 0.0);
  a.resize(n, 0.0);
  if (z.empty()) z.assign(n - 1, 0.0);
  for (double& xk : x) {
    const double in = xk;
    const double out = b[0] * in + (n > 1 ? z[0] : 0.0);
    for (std::size_t i = 0; i + 1 < n - 1; ++i) z[i] = b[i + 1] * in + z[i + 1] - a[i + 1] * out;
    if (n > 1) z[n - 2] = b[n - 1] * in - a[n - 1] * out;
    xk = out;
  }
}
}  // namespace

std::vector<double> lfilter(const IirFilter& f, const std::vector<double>& x, std::vector<double> z) {
  std::vector<double> y = x;
  lfilter_in_place(f, y, std::move(z));
  return y;
}

std::vector<double> lfilter_zi(const IirFilter& f) {
  const auto n = static_cast<Eigen::Index>(std::max(f.a.size(), f.b.size()));
  std::vector<double> b = f.b, a = f.a;
  b.resize(static_cast<std::size_t>(n), 0.0);
  a.resize(static_cast<std::size_t>(n), 0.0);
  // (I − companion(a)ᵀ) zi = b[1:] − a[1:] b[0]
  Eigen::MatrixXd m = Eigen::MatrixXd::Identity(n - 1, n - 1);
  Eigen::VectorXd rhs(n - 1);
  for (Eigen::Index i = 0; i < n - 1; ++i) {
    m(i, 0) += a[static_cast<std::size_t>(i + 1)];
    if (i + 1 < n - 1) m(i, i + 1) -= 1.0;
    rhs[i] = b[static_cast<std::size_t>(i + 1)] - a[static_cast<std::size_t>(i + 1)] * b[0];
  }
  const Eigen::VectorXd zi = m.partialPivLu().solve(rhs);
  return std::vector<double>(zi.data(), zi.data() + zi.size());
}

std::vector<double> filtfilt(const IirFilter& f, const std::vector<double>& x) {
  const std::size_t pad = 3 * std::max(f.a.size(), f.b.size());
  if (x.size() <= pad) {
    throw std::invalid_argument("filtfilt needs more than " + std::to_string(pad) + " samples, got " +
                                std::to_string(x.size()));
  }
  // Odd extension: 2 x[0] − x[pad..1] | x | 2 x[end] − x[end−1..end−pad].
  std::vector<double> ext;
  ext.reserve(x.size() + 2 * pad);
  for (std::size_t i = pad; i >= 1; --i) ext.push_back(2 * x.front() - x[i]);
  ext.insert(ext.end(), x.begin(), x.end());
  for (std::size_t i = 1; i <= pad; ++i) ext.push_back(2 * x.back() - x[x.size() - 1 - i]);
  const std::vector<double> zi = lfilter_zi(f);
  auto scaled = [&](double s) {
    std::vector<double> z = zi;
    for (double& v : z) v *= s;
    return z;
  };
  // Both passes in the one buffer: separate buffers per pass, large enough for glibc to give
  // back to the system and take again each call, cost page faults on long records
  // (docs/performance.md "Where the learner's time goes").
  lfilter_in_place(f, ext, scaled(ext.front()));
  std::reverse(ext.begin(), ext.end());
  lfilter_in_place(f, ext, scaled(ext.front()));
  std::reverse(ext.begin(), ext.end());
  ext.erase(ext.end() - static_cast<std::ptrdiff_t>(pad), ext.end());
  ext.erase(ext.begin(), ext.begin() + static_cast<std::ptrdiff_t>(pad));
  return ext;
}

}  // namespace quell::learner
