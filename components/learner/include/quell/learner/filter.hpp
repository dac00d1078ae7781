// The band-pass that turns raw acceleration into residual vibration ν(t) (docs/architecture.md
// "Measures"): a Butterworth band-pass of order 2 (4 poles), 2-30 Hz, designed exactly as
// scipy.signal.butter(2, [2, 30], 'bandpass', fs) does (analog prototype, low-pass to
// band-pass, bilinear transform with pre-warped edges), run forward and backward as
// scipy.signal.filtfilt does by default (odd extension of 3·max(len(a), len(b)) samples,
// steady-state initial conditions), in double precision.
#pragma once

#include <vector>

namespace quell::learner {

struct IirFilter {
  std::vector<double> b;  // numerator, b[0] + b[1] z⁻¹ + ...
  std::vector<double> a;  // denominator, a[0] = 1
};

IirFilter butterworth_bandpass(int order, double low_hz, double high_hz, double sample_rate_hz);

// Direct form II transposed, with initial state `state` (empty: zeros).
std::vector<double> lfilter(const IirFilter& f, const std::vector<double>& x, std::vector<double> state = {});
// The state of a filter at rest under a constant input of 1 (scipy.signal.lfilter_zi).
std::vector<double> lfilter_zi(const IirFilter& f);
// Zero-phase forward-backward filtering; the signal must be longer than the padding.
std::vector<double> filtfilt(const IirFilter& f, const std::vector<double>& x);

}  // namespace quell::learner
