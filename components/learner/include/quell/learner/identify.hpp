// Identification of a residual vibration's mode from the unshaped run (what eq. 16 and eq. 17 need):
// the frequency from the spectrum's peak (Hann window, zero-padded FFT with FFTW, parabolic
// interpolation of the log magnitude), then frequency and damping together from a least-squares
// fit of a damped sine to the window (Levenberg-Marquardt), started from that peak and the decay
// of the extrema.
#pragma once

#include <optional>
#include <vector>

#include "quell/learner/measures.hpp"

namespace quell::learner {

struct IdentifiedMode {
  double frequency_hz = 0;  // damped frequency f_d
  double natural_hz = 0;    // f_n = f_d / √(1 − ζ²)
  double damping_ratio = 0;
  double amplitude = 0;  // first extremum's magnitude in the window
  int extrema = 0;       // how many the decay fit used
};

// Throws std::runtime_error naming the problem when the window holds no clear vibration.
IdentifiedMode identify_mode(const std::vector<double>& signal, double dt_s, const ResidualWindow& window,
                             double min_hz = 1.5, double max_hz = 30.0);

// The frequency of the window's spectral peak in [min_hz, max_hz] (Hann, zero-padded FFT,
// parabolic interpolation of the log magnitude). Throws std::runtime_error when there is none.
double peak_frequency(const std::vector<double>& signal, double dt_s, const ResidualWindow& window, double min_hz = 1.5,
                      double max_hz = 30.0);

// Another mode beside the main one: the highest local maximum of the window's spectrum between
// lo_hz and hi_hz, its frequency refined as peak_frequency's, and its height relative to the
// spectrum at main_hz. Empty when the spectrum has no local maximum there.
struct SpectralPeak {
  double frequency_hz = 0;
  double relative = 0;  // |X(f)| / |X(main_hz)|
};
std::optional<SpectralPeak> other_peak(const std::vector<double>& signal, double dt_s, const ResidualWindow& window,
                                       double main_hz, double lo_hz, double hi_hz);

// |X(f)| of the window's samples (Hann), on a grid of `bins` frequencies from 0 to fs/2.
std::vector<double> amplitude_spectrum(const std::vector<double>& signal, double dt_s, const ResidualWindow& window,
                                       std::size_t padded_length);

}  // namespace quell::learner
