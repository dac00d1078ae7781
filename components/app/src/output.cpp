#include "quell/app/output.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "quell/app/atomic_file.hpp"
#include "quell/version.hpp"

namespace quell::app {

using namespace campaign;  // the core this application runs

using namespace learner;  // the core this application runs

namespace {
// `value` as json::dump(2) prints it `depth` levels down: every line after the first indented
// by 2 × depth more spaces (JSON strings hold no raw newline, so lines are the printer's own).
void write_nested(std::ostream& out, const nlohmann::json& value, int depth) {
  const std::string text = value.dump(2);
  const std::string indent(static_cast<std::size_t>(2 * depth), ' ');
  std::size_t start = 0;
  for (std::size_t end; (end = text.find('\n', start)) != std::string::npos; start = end + 1) {
    out.write(text.data() + start, static_cast<std::streamsize>(end + 1 - start));
    out << indent;
  }
  out.write(text.data() + start, static_cast<std::streamsize>(text.size() - start));
}

nlohmann::json vec(const Vector3& v) { return nlohmann::json::array({v[0], v[1], v[2]}); }
using motion::kAxisNames;

// result.shapers: each mode's final shaper per axis, its M, and what LIST learned (A1, T2).
nlohmann::json final_shapers(const std::vector<RunRecord>& runs);
}  // namespace

nlohmann::json run_to_json(const RunRecord& r) {
  using nlohmann::json;
  json shaper = json::object();
  for (int i = 0; i < 3; ++i) {
    const ShaperRecord record = record_of(r.shaper[i]);
    shaper[kAxisNames[i]] = {{"type", shaper_type_name(r.shaper[i].type)}, {"A", record.A}, {"T", record.T}};
  }
  json mlist = nullptr;
  if (r.mlist) {
    mlist = {{"step", mlist_step_name(r.mlist->step)},
             {"predicted_M", r.mlist->predicted_M},
             {"trust_radius", r.mlist->trust_radius ? json(*r.mlist->trust_radius) : json(nullptr)}};
  }
  json rule = nullptr;
  if (r.rule) rule = json::array({rule_name((*r.rule)[0]), rule_name((*r.rule)[1]), rule_name((*r.rule)[2])});
  return {{"index", r.index},
          {"mode", r.mode},
          {"trial", r.trial},
          {"shaper", shaper},
          {"residual_start_s", r.residual_start_s},
          {"residual_window_s", r.residual_window_s},
          {"M", r.M},
          {"M_axis", vec(r.M_axis)},
          {"M_arm", r.M_arm},
          {"phi", r.phi ? vec(*r.phi) : json(nullptr)},
          {"phi_valid", r.phi_valid},
          {"peak_hz", vec(r.peak_hz)},
          {"rule", rule},
          {"clipped", r.clipped},
          {"mlist", mlist},
          {"settling_s", r.settling_s},
          {"accel_sha256", r.accel_sha256}};
}

RunRecord run_from_json(const nlohmann::json& j) {
  // Throws nlohmann::json::exception on a missing field or a wrong type.
  RunRecord r;
  r.index = j.at("index").get<uint32_t>();
  r.mode = j.at("mode").get<std::string>();
  r.trial = j.at("trial").get<uint32_t>();
  for (int i = 0; i < 3; ++i) {
    const auto& a = j.at("shaper").at(kAxisNames[i]);
    const std::string type = a.at("type").get<std::string>();
    if (find_mode(type) == nullptr)
      throw std::invalid_argument("run " + std::to_string(r.index) + ": no shaper type '" + type + "'");
    r.shaper[i] = shaper_of_record(shaper_type_of(type),
                                   {a.at("A").get<std::vector<double>>(), a.at("T").get<std::vector<double>>()});
  }
  r.residual_start_s = j.at("residual_start_s").get<double>();
  r.residual_window_s = j.at("residual_window_s").get<double>();
  r.M = j.at("M").get<double>();
  auto v3 = [](const nlohmann::json& a) {
    return Vector3(a.at(0).get<double>(), a.at(1).get<double>(), a.at(2).get<double>());
  };
  r.M_axis = v3(j.at("M_axis"));
  r.M_arm = j.at("M_arm").get<double>();
  if (!j.at("phi").is_null()) r.phi = v3(j.at("phi"));
  r.phi_valid = j.at("phi_valid").get<std::array<bool, 3>>();
  r.peak_hz = v3(j.at("peak_hz"));
  if (!j.at("rule").is_null()) {
    std::array<UpdateRule, 3> rules{};
    for (int i = 0; i < 3; ++i) rules[i] = parse_rule(j.at("rule").at(i).get<std::string>());
    r.rule = rules;
  }
  r.clipped = j.at("clipped").get<std::array<bool, 3>>();
  r.settling_s = j.at("settling_s").get<double>();
  if (const auto& m = j.at("mlist"); !m.is_null()) {
    MlistRecord record;
    record.step = parse_mlist_step(m.at("step").get<std::string>());
    record.predicted_M = m.at("predicted_M").get<double>();
    if (!m.at("trust_radius").is_null()) record.trust_radius = m.at("trust_radius").get<double>();
    r.mlist = record;
  }
  r.accel_sha256 = j.at("accel_sha256").get<std::string>();
  return r;
}

CampaignResult result_of(const std::vector<RunRecord>& runs) {
  CampaignResult r;
  for (const auto& run : runs) {
    if (run.mode == "none" && !r.M_none) r.M_none = run.M;
    if (run.mode == "ist") r.M_ist = run.M;
    if (run.mode == "tvist") r.M_tvist = run.M;
    if (run.mode == "list") {
      r.M_list = run.M;
      ++r.list_trials;
    }
    if (run.mode == "mlist") {
      r.M_mlist = run.M;
      ++r.mlist_trials;
      r.mlist_settling_s = run.settling_s;
      r.mlist_duration_s = 0;
      for (const auto& a : run.shaper) {
        if (a.type == ShaperType::kMlist) r.mlist_duration_s = std::max(*r.mlist_duration_s, a.impulses.back().time_s);
      }
    }
  }
  // The trials MLIST took to come within 10 % of its final M.
  uint32_t k = 0;
  for (const auto& run : runs) {
    if (run.mode != "mlist") continue;
    ++k;
    if (!r.mlist_trials_to_10pct && run.M <= 1.1 * *r.M_mlist) r.mlist_trials_to_10pct = k;
  }
  // The best fixed shaper of the launch: the lowest M of a mode that does not learn.
  for (const auto& run : runs) {
    if (!is_fixed_mode(run.mode)) continue;
    if (!r.M_best_fixed || run.M < *r.M_best_fixed) {
      r.M_best_fixed = run.M;
      r.best_fixed = run.mode;
    }
  }
  return r;
}

namespace {
nlohmann::json final_shapers(const std::vector<RunRecord>& runs) {
  using nlohmann::json;
  json out = json::object();
  for (const RunRecord* r : final_runs(runs)) {
    json axes = json::object();
    for (int i = 0; i < 3; ++i) {
      const ShaperRecord a = record_of(r->shaper[i]);
      json axis = {{"type", shaper_type_name(r->shaper[i].type)}, {"A", a.A}, {"T", a.T}};
      if (r->shaper[i].type == ShaperType::kList && a.A.size() == 2 && a.T.size() == 2) {
        axis["A1"] = a.A[0];
        axis["T2_s"] = a.T[1];
      }
      axes[kAxisNames[i]] = axis;
    }
    out[r->mode] = {{"M", r->M}, {"run", r->index}, {"shaper", axes}};
  }
  return out;
}
}  // namespace

std::vector<const RunRecord*> final_runs(const std::vector<RunRecord>& runs) {
  std::vector<const RunRecord*> out;
  for (const auto& run : runs) {
    if (run.mode == "none") continue;
    const auto same = std::find_if(out.begin(), out.end(), [&](const RunRecord* r) { return r->mode == run.mode; });
    if (same == out.end()) {
      out.push_back(&run);
    } else {
      *same = &run;
    }
  }
  return out;
}

std::optional<shaper::ShaperFile> best_shaper(const std::vector<RunRecord>& runs) {
  const RunRecord* best = nullptr;
  for (const RunRecord* r : final_runs(runs)) {
    if (r->mode == "tvist") continue;
    if (best == nullptr || r->M < best->M) best = r;
  }
  if (best == nullptr) return std::nullopt;
  shaper::ShaperFile f;
  f.mode = best->mode;
  f.M_m_s = best->M;
  if (!runs.empty() && runs.front().mode == "none" && runs.front().M > 0) f.M_over_M_none = best->M / runs.front().M;
  for (int i = 0; i < 3; ++i) {
    f.axes[i] = best->shaper[i].impulses;
  }
  return f;
}

void write_summary_json(std::ostream& out, const nlohmann::json& config, const nlohmann::json& identified,
                        const nlohmann::json& result, const std::vector<RunRecord>& runs) {
  // The text of json::dump(2) of {config, identified, result, runs} (keys in that order, as its
  // sorted objects print them), one run at a time: no tree or text of every run so far
  // (docs/performance.md).
  out << "{\n  \"config\": ";
  write_nested(out, config, 1);
  out << ",\n  \"identified\": ";
  write_nested(out, identified, 1);
  out << ",\n  \"result\": ";
  write_nested(out, result, 1);
  out << ",\n  \"runs\": ";
  if (runs.empty()) {
    out << "[]";
  } else {
    out << "[\n";
    for (std::size_t k = 0; k < runs.size(); ++k) {
      out << "    ";
      write_nested(out, run_to_json(runs[k]), 2);
      out << (k + 1 < runs.size() ? ",\n" : "\n");
    }
    out << "  ]";
  }
  out << "\n}\n";
}

void write_summary(const std::string& dir, const CampaignConfig& c, const Campaign& campaign,
                   const std::vector<RunRecord>& runs, bool finished) {
  const nlohmann::json config = {{"version", version()},
                                 {"commit", commit()},
                                 {"trajectory", c.trajectory_label},
                                 {"trajectory_name", c.trajectory.name},
                                 {"payload_kg", c.payload_kg},
                                 {"seed", c.seed},
                                 {"deployment", c.deployment},
                                 {"robot", c.robot},
                                 {"dt_s", c.dt_s},
                                 {"tick_count", campaign.tick_count()},
                                 {"modes", c.modes},
                                 {"mlist_max_delay", c.mlist_delay.text()}};
  write_summary(dir, config, campaign, runs, finished, true);
}

void write_summary(const std::string& dir, const nlohmann::json& config, const Campaign& campaign,
                   const std::vector<RunRecord>& runs, bool finished, bool with_shaper_file) {
  using nlohmann::json;
  json identified = json::array();
  for (int i = 0; i < 3; ++i) {
    const auto& m = campaign.identified()[i];
    identified.push_back(
        m ? json{{"frequency_hz", m->frequency_hz}, {"natural_hz", m->natural_hz}, {"damping_ratio", m->damping_ratio}}
          : json(nullptr));
  }
  const CampaignResult res = result_of(runs);
  const std::optional<shaper::ShaperFile> best = best_shaper(runs);
  auto opt = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  const json result = {
      {"finished", finished},
      {"M_none", opt(res.M_none)},
      {"M_ist", opt(res.M_ist)},
      {"M_tvist", opt(res.M_tvist)},
      {"M_list", opt(res.M_list)},
      {"list_trials", res.list_trials},
      {"M_mlist", opt(res.M_mlist)},
      {"mlist_trials", res.mlist_trials},
      {"mlist_trials_to_10pct", res.mlist_trials_to_10pct ? json(*res.mlist_trials_to_10pct) : json(nullptr)},
      {"mlist_duration_s", opt(res.mlist_duration_s)},
      {"mlist_settling_s", opt(res.mlist_settling_s)},
      {"mlist_max_delay_s", res.M_mlist ? json(campaign.mlist_settings().max_duration_s) : json(nullptr)},
      {"best_fixed", res.best_fixed ? json(*res.best_fixed) : json(nullptr)},
      {"M_best_fixed", opt(res.M_best_fixed)},
      {"shapers", final_shapers(runs)},
      {"recommended", best ? json(best->mode) : json(nullptr)}};
  std::filesystem::create_directories(dir);
  write_atomically(std::filesystem::path(dir) / "summary.json",
                   [&](std::ostream& out) { write_summary_json(out, config, identified, result, runs); });
  if (best && with_shaper_file)
    write_atomically(std::filesystem::path(dir) / "shaper.toml", shaper::shaper_file_text(*best));
}

void print_run(const RunRecord& r) {
  std::printf("run %3u %-9s M %.4f m/s   M_axis [%.4f %.4f %.4f]   %s", r.index, r.mode.c_str(), r.M, r.M_axis[0],
              r.M_axis[1], r.M_axis[2], r.accel_sha256.substr(0, 16).c_str());
  if (r.rule) {
    for (int i = 0; i < 3; ++i) {
      if (r.shaper[i].type != ShaperType::kList) continue;
      const auto& impulses = r.shaper[i].impulses;
      std::printf("   %s A1 %.4f T2 %.2f ms %s%s", kAxisNames[i], impulses[0].amplitude, 1e3 * impulses[1].time_s,
                  rule_name((*r.rule)[i]), r.clipped[i] ? " (clipped)" : "");
    }
  }
  if (r.mlist) {
    const auto is_fir = [](const Shaper& a) { return a.type == ShaperType::kMlist; };
    const auto& a = is_fir(r.shaper[0]) ? r.shaper[0] : is_fir(r.shaper[1]) ? r.shaper[1] : r.shaper[2];
    bool apart = false;  // a trial of the standard's family: each axis its own FIR
    for (const auto& other : r.shaper) apart = apart || (is_fir(other) && other.impulses != a.impulses);
    std::printf("   %zu impulses over %.1f ms%s, predicted M %.4f, %s", a.impulses.size(),
                1e3 * a.impulses.back().time_s, apart ? " (each axis its own)" : "", r.mlist->predicted_M,
                mlist_step_name(r.mlist->step));
  }
  std::printf("\n");
  std::fflush(stdout);
}

void print_table(const std::vector<RunRecord>& runs, const Campaign& campaign, const std::string& out_dir) {
  std::printf("\nidentified from the baseline:");
  for (int i = 0; i < 3; ++i) {
    const auto& m = campaign.identified()[i];
    if (m) std::printf("  %s %.3f Hz, zeta %.3f", kAxisNames[i], m->natural_hz, m->damping_ratio);
  }
  if (const auto& upper = campaign.elbow_upper_mode()) {
    std::printf("  (theta3's upper mode %.3f Hz, %.0f %% as high)", upper->frequency_hz, 100 * upper->relative);
  }
  std::printf("\n\n");
  print_decision(runs, out_dir);
}

std::optional<double> added_delay_s(const RunRecord& r) {
  double last = 0;
  for (const auto& axis : r.shaper) {
    if (axis.type == ShaperType::kTvist) return std::nullopt;  // its second impulse moves along the move
    if (!axis.impulses.empty()) last = std::max(last, axis.impulses.back().time_s);
  }
  return last;
}

void print_decision(const std::vector<RunRecord>& runs, const std::string& out_dir) {
  if (runs.empty()) return;
  const double M_none = runs.front().M;
  const CampaignResult res = result_of(runs);
  std::printf("%-10s %8s %9s %15s %12s %7s\n", "mode", "M [m/s]", "x M_none", "less vibration", "added delay",
              "trials");
  std::vector<const RunRecord*> rows{&runs.front()};
  for (const RunRecord* r : final_runs(runs)) rows.push_back(r);
  for (const RunRecord* r : rows) {
    const auto trials = std::count_if(runs.begin(), runs.end(), [&](const RunRecord& x) { return x.mode == r->mode; });
    char less[24] = "-", delay[24] = "-";
    if (r != &runs.front()) std::snprintf(less, sizeof less, "%.1f %%", 100 * (1 - r->M / M_none));
    if (const auto d = added_delay_s(*r)) {
      if (r != &runs.front()) std::snprintf(delay, sizeof delay, "%.0f ms", 1e3 * *d);
    } else {
      std::snprintf(delay, sizeof delay, "varies");
    }
    std::printf("%-10s %8.4f %9.3f %15s %12s %7td", r->mode.c_str(), r->M, r->M / M_none, less, delay, trials);
    if (r->mode == "list" && res.M_tvist) std::printf("   %.2f x TVIST", r->M / *res.M_tvist);
    if (r->mode == "mlist") {
      std::printf("   within 10 %% of its final M after %u, settled %.2f s after t_i",
                  res.mlist_trials_to_10pct.value_or(0), res.mlist_settling_s.value_or(0));
      if (res.M_best_fixed)
        std::printf(", %.2f x the best fixed (%s)", r->M / *res.M_best_fixed, res.best_fixed->c_str());
    }
    std::printf("\n");
  }
  if (const auto best = best_shaper(runs)) {
    const auto r = std::find_if(rows.begin(), rows.end(), [&](const RunRecord* x) { return x->mode == best->mode; });
    std::printf("\nrecommended: %s, %.1f %% less vibration than none for %.0f ms of added delay: %s\n",
                best->mode.c_str(), 100 * (1 - best->M_m_s.value_or(0) / M_none), 1e3 * added_delay_s(**r).value_or(0),
                (std::filesystem::path(out_dir) / "shaper.toml").c_str());
  }
  std::fflush(stdout);
}

std::string run_csv(const std::vector<Vector3>& samples, double dt_s) {
  // Each sample as the shortest text that reads back to the same double (std::to_chars): exact
  // like %.17g, and several times faster than printf, which the learner pays between trials.
  std::string text = "t,ax,ay,az\n";
  text.reserve(text.size() + samples.size() * 72);
  char line[160];
  for (std::size_t n = 0; n < samples.size(); ++n) {
    const auto& s = samples[n];
    char* end = line + sizeof line;
    char* p = std::to_chars(line, end, static_cast<double>(n) * dt_s, std::chars_format::fixed, 6).ptr;
    for (int i = 0; i < 3; ++i) {
      *p++ = ',';
      p = std::to_chars(p, end, s[i]).ptr;
    }
    *p++ = '\n';
    text.append(line, p);
  }
  return text;
}

std::filesystem::path run_csv_path(const std::string& dir, const RunRecord& run) {
  char name[64];
  std::snprintf(name, sizeof name, "%03u-%s.csv", run.index, run.mode.c_str());
  return std::filesystem::path(dir) / "runs" / name;
}

void write_run_csv(const std::string& dir, const RunRecord& run, double dt_s) {
  const std::filesystem::path path = run_csv_path(dir, run);
  std::filesystem::create_directories(path.parent_path());
  write_atomically(path, run_csv(run.samples, dt_s));
}

}  // namespace quell::app
