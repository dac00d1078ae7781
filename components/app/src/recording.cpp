// quell-learn's recordings: the CSV a logger or a spreadsheet writes, read and checked
// (quell/app/offline.hpp). Apart from the learning step so that its fuzzer instruments only
// the reader.
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string_view>
#include <vector>

#include "quell/app/offline.hpp"
#include "quell/config.hpp"
#include "quell/limits.hpp"

namespace quell::app {

namespace {

constexpr std::size_t kMinSamples = 100;
constexpr int kClippedRun = 8;  // samples held at the extreme (and 20 ms at least): a sensor on its rail
constexpr double kClippedTime_s = 0.02;
constexpr double kClipDistance_m_s2 = 1.0;  // ... that far at least from the axis's mean
constexpr const char* kAxisColumns[] = {"ax", "ay", "az"};

std::string row_of(const std::string& path, std::size_t line) { return path + ":" + std::to_string(line); }

// A CSV line's comma-separated fields, each without the spaces and tabs around it.
std::vector<std::string_view> csv_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  for (;;) {
    const auto comma = line.find(',');
    fields.push_back(trim(line.substr(0, comma)));
    if (comma == std::string_view::npos) return fields;
    line.remove_prefix(comma + 1);
  }
}

// The rows after the header: each four finite numbers t,ax,ay,az within an accelerometer's
// range (blank lines skipped). `t` and `rows` (each sample's line in the file) beside the samples.
// `scale` turns the file's unit into m/s² (Klipper's mm/s²: 1e-3).
void read_rows(std::istream& in, const std::string& path, double scale, Recording& r, std::vector<double>& t,
               std::vector<std::size_t>& rows) {
  std::string line;
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const auto fields = csv_fields(line);
    double v[4];
    for (std::size_t c = 0; c < 4; ++c) {
      std::string_view field = c < fields.size() ? fields[c] : std::string_view();
      // from_chars takes no '+': a recorder's explicit sign is skipped.
      if (field.size() > 1 && field[0] == '+' && field[1] != '-') field.remove_prefix(1);
      const auto [next, ec] = std::from_chars(field.data(), field.data() + field.size(), v[c]);
      if (fields.size() != 4 || field.empty() || ec != std::errc() || next != field.data() + field.size())
        throw ConfigError(row_of(path, number) + ": a row is four numbers t,ax,ay,az, got '" + line + "'");
      if (!std::isfinite(v[c])) throw ConfigError(row_of(path, number) + ": a value that is not finite");
      if (c > 0) v[c] *= scale;
      if (c > 0 && std::abs(v[c]) > limits::kMaxAcceleration_m_s2) {
        char b[160];
        std::snprintf(b, sizeof b,
                      ": %s = %.6g m/s² is beyond ±%.6g m/s² (about 200 g, any accelerometer's range): "
                      "is the recording in m/s²?",
                      kAxisColumns[c - 1], v[c], limits::kMaxAcceleration_m_s2);
        throw ConfigError(row_of(path, number) + b);
      }
    }
    t.push_back(v[0]);
    rows.push_back(number);  // blank lines skipped: sample n's line in the file
    r.samples.emplace_back(v[1], v[2], v[3]);
  }
}

// Even sampling: t increases by the mean period (within 1 %) at every row, at a rate quell-learn
// can learn from; sets r.dt_s and r.t0_s.
void check_sampling(const std::string& path, const std::vector<double>& t, const std::vector<std::size_t>& rows,
                    Recording& r) {
  r.dt_s = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  r.t0_s = t.front();
  if (!(r.dt_s > 0)) {
    std::size_t n = 1;
    while (n + 1 < t.size() && t[n] > t[n - 1]) ++n;
    throw ConfigError(row_of(path, rows[n]) + ": t must increase from one row to the next");
  }
  for (std::size_t n = 1; n < t.size(); ++n) {
    const double step = t[n] - t[n - 1];
    if (!(std::abs(step - r.dt_s) <= 0.01 * r.dt_s)) {
      char b[160];
      std::snprintf(b, sizeof b,
                    ": t steps by %.6g s where the mean period is %.6g s (a gap or jitter: resample evenly)", step,
                    r.dt_s);
      throw ConfigError(row_of(path, rows[n]) + b);
    }
  }
  const double rate_Hz = 1 / r.dt_s;
  if (rate_Hz < kMinRecordingRate_Hz - 1e-9 || rate_Hz > kMaxRecordingRate_Hz * (1 + 1e-9)) {
    char b[160];
    if (rate_Hz < kMinRecordingRate_Hz)
      std::snprintf(b, sizeof b, ": sampled at %.4g Hz; quell-learn needs %.0f Hz at least", rate_Hz,
                    kMinRecordingRate_Hz);
    else
      std::snprintf(b, sizeof b, ": sampled at %.4g Hz, above %.4g Hz: is t in seconds?", rate_Hz,
                    kMaxRecordingRate_Hz);
    throw ConfigError(path + b);
  }
}

// Klipper's raw accelerometer file (`#time,accel_x,accel_y,accel_z`, mm/s²): its times are the
// MCU's estimates, uneven by a few per cent, so the samples are taken onto an even grid at the
// file's rate rounded to a whole hertz (linear interpolation between the two neighbours, far
// above the 2-30 Hz band that is measured); recordings of one state then share one period. A gap
// (a step above three mean periods: samples lost) is refused rather than bridged.
void resample_evenly(const std::string& path, const std::vector<double>& t, std::vector<std::size_t>& rows,
                     Recording& r) {
  for (std::size_t n = 1; n < t.size(); ++n) {
    if (!(t[n] > t[n - 1])) throw ConfigError(row_of(path, rows[n]) + ": time must increase from one row to the next");
  }
  const double mean = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  for (std::size_t n = 1; n < t.size(); ++n) {
    if (t[n] - t[n - 1] > 3 * mean) {
      char b[200];
      std::snprintf(b, sizeof b, ": a gap of %.6g s (the mean period is %.6g s): the sensor lost samples; record again",
                    t[n] - t[n - 1], mean);
      throw ConfigError(row_of(path, rows[n]) + b);
    }
  }
  const double rate_Hz = std::round(1 / mean);
  if (!(rate_Hz >= kMinRecordingRate_Hz && rate_Hz <= kMaxRecordingRate_Hz)) {
    char b[160];
    std::snprintf(b, sizeof b, ": sampled at %.4g Hz; quell-learn needs %.0f to %.0f Hz", 1 / mean,
                  kMinRecordingRate_Hz, kMaxRecordingRate_Hz);
    throw ConfigError(path + b);
  }
  const auto count = static_cast<std::size_t>(std::floor((t.back() - t.front()) * rate_Hz + 1e-9)) + 1;
  std::vector<campaign::Vector3> even(count);
  std::vector<std::size_t> even_rows(count);
  std::size_t j = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const double tk = t.front() + static_cast<double>(k) / rate_Hz;
    while (j + 2 < t.size() && t[j + 1] <= tk) ++j;
    const double w = std::clamp((tk - t[j]) / (t[j + 1] - t[j]), 0.0, 1.0);
    // a + w (b - a): exactly a where the two are equal (a sensor held on its rail stays there,
    // for check_clipping to see).
    even[k] = r.samples[j] + w * (r.samples[j + 1] - r.samples[j]);
    even_rows[k] = rows[j];
  }
  r.samples = std::move(even);
  rows = std::move(even_rows);
  r.dt_s = 1 / rate_Hz;
  r.t0_s = t.front();
}

// No axis held at its extreme, far from its mean, for kClippedRun samples and kClippedTime_s:
// a sensor on its rail.
void check_clipping(const std::string& path, const Recording& r, const std::vector<std::size_t>& rows) {
  for (int axis = 0; axis < 3; ++axis) {
    double extreme = 0, mean = 0;
    for (const auto& s : r.samples) {
      extreme = std::max(extreme, std::abs(s[axis]));
      mean += s[axis] / static_cast<double>(r.samples.size());
    }
    // A rail is far from where the axis dwells; a quiet axis held at its mean is no clipping.
    if (std::abs(extreme - std::abs(mean)) < kClipDistance_m_s2) continue;
    const auto rail = static_cast<int>(std::max<double>(kClippedRun, std::ceil(kClippedTime_s / r.dt_s)));
    int held = 0;
    for (std::size_t n = 0; n < r.samples.size(); ++n) {
      const bool at_extreme = std::abs(r.samples[n][axis]) == extreme;
      held = !at_extreme ? 0 : held > 0 && r.samples[n][axis] == r.samples[n - 1][axis] ? held + 1 : 1;
      if (held >= rail && extreme > 0) {
        char b[160];
        std::snprintf(b, sizeof b, ": the sensor is clipped: %s held at %.6g m/s² for %d samples", kAxisColumns[axis],
                      r.samples[n][axis], rail);
        throw ConfigError(row_of(path, rows[n]) + b);
      }
    }
  }
}

}  // namespace

Recording read_recording(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot read the recording: " + std::strerror(errno));
  std::string line;
  if (!std::getline(in, line)) throw ConfigError(path + ": empty: a recording is a header t,ax,ay,az and its rows");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a spreadsheet's UTF-8 byte order mark
  const auto header = csv_fields(line);
  const bool klipper = header == std::vector<std::string_view>{"#time", "accel_x", "accel_y", "accel_z"};
  if (!klipper && header != std::vector<std::string_view>{"t", "ax", "ay", "az"}) {
    throw ConfigError(path +
                      ":1: the header must be t,ax,ay,az (s, m/s²) or Klipper's #time,accel_x,accel_y,accel_z "
                      "(s, mm/s²), got '" +
                      line + "'");
  }
  std::vector<double> t;
  std::vector<std::size_t> rows;
  Recording r;
  read_rows(in, path, klipper ? 1e-3 : 1.0, r, t, rows);
  if (r.samples.size() < kMinSamples) {
    throw ConfigError(path + ": " + std::to_string(r.samples.size()) + " samples; a recording has " +
                      std::to_string(kMinSamples) + " at least");
  }
  if (klipper) {
    resample_evenly(path, t, rows, r);
  } else {
    check_sampling(path, t, rows, r);
  }
  check_clipping(path, r, rows);
  return r;
}

}  // namespace quell::app
