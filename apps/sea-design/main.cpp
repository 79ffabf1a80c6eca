// sea-design: from model.json (or --num/--den) and configs/design.json to controller.json.
// Designs the paper's ISMC + DOB controller (or the variant the flags ask for), prints the design report and a
// closed-loop prediction table that runs the device's own controller code against the simulated plant (state
// feedback alone, ISMC per law, DOB alone, ISMC+DOB per law; nominal and perturbed plants), and writes
// controller.json (-o, whole or not at all) and plots (--plot-dir).
// Exit codes: 0 ok, 2 bad usage, 3 bad input file, config or design request (one line naming what and where).
#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <complex>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "common/exit_codes.hpp"
#include "plots.hpp"
#include "report.hpp"
#include "sea/design/design.hpp"
#include "sea/design/prediction.hpp"
#include "sea/design/tune.hpp"
#include "sea/io/atomic_file.hpp"
#include "sea/io/controller_json.hpp"
#include "sea/io/design_config_json.hpp"
#include "sea/io/model_json.hpp"
#include "sea/lti/transfer_function.hpp"
#include "sea/version.hpp"

namespace {

using sea::apps::kExitUsage;
using sea::apps::kExitBadInput;

int error(const std::string& message, int code) {
  std::cerr << "sea-design: error: " << message << "\n";
  return code;
}

void warn(const std::string& message) { std::cerr << "sea-design: warning: " << message << "\n"; }

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != ' ') {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

bool parse_double(const std::string& s, double* out) {
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
  return ec == std::errc() && p == s.data() + s.size() && std::isfinite(*out);
}

std::optional<std::vector<double>> parse_list(const std::string& s) {
  std::vector<double> v;
  for (const auto& item : split(s)) {
    double d = 0.0;
    if (!parse_double(item, &d)) return std::nullopt;
    v.push_back(d);
  }
  return v;
}

// "-4", "-3+2i", "-3-2i".
std::optional<std::complex<double>> parse_pole(const std::string& s) {
  if (s.empty()) return std::nullopt;
  if (s.back() != 'i') {
    double re = 0.0;
    if (!parse_double(s, &re)) return std::nullopt;
    return std::complex<double>(re, 0.0);
  }
  const size_t split_at = s.find_last_of("+-", s.size() - 2);
  if (split_at == std::string::npos || split_at == 0) return std::nullopt;
  double re = 0.0;
  double im = 0.0;
  if (!parse_double(s.substr(0, split_at), &re)) return std::nullopt;
  std::string ims = s.substr(split_at, s.size() - split_at - 1);
  if (ims == "+" || ims == "-") ims += "1";
  if (ims[0] == '+') ims = ims.substr(1);
  if (!parse_double(ims, &im)) return std::nullopt;
  return std::complex<double>(re, im);
}

std::optional<std::vector<std::complex<double>>> parse_poles(const std::string& s) {
  std::vector<std::complex<double>> v;
  for (const auto& item : split(s)) {
    auto p = parse_pole(item);
    if (!p) return std::nullopt;
    v.push_back(*p);
  }
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace sea;
  CLI::App app{
      "Design the ISMC + DOB force controller of an SEA from its model and predict the closed loop.\n"
      "Prints K, poles, observer, Z dynamics, D_max policy, Q(s) with its robust-stability and noise\n"
      "margins, the discrete device coefficients and a prediction table; writes controller.json."};
  std::string model_path, config_path, output_path, plot_dir, poles_text, num_text, den_text, q_text, switching,
      observer, observer_poles_text;
  std::optional<double> rate_hz, dmax, dob_ratio, dmax_floor;
  bool tune = false, force = false, version = false, no_dob = false, no_ismc = false;
  app.add_option("MODEL.json", model_path, "the identified model (sea-identify's model.json)");
  app.add_option("--num", num_text, "instead of MODEL.json: numerator, descending powers, e.g. 0.6945");
  app.add_option("--den", den_text, "instead of MODEL.json: denominator, e.g. 1,21.57,49.95");
  app.add_option("--config", config_path, "design config (default: the paper's design; see configs/design.json)");
  app.add_option("--poles", poles_text, "closed-loop poles in rad/s, e.g. -4,-5 or -3+2i,-3-2i (default the paper's)");
  app.add_option("--rate-hz", rate_hz, "device sample rate (default 1000)");
  app.add_option("--dmax", dmax, "fixed switching gain D_max (u units; sets the fixed policy)");
  app.add_option("--dob-ratio", dob_ratio, "D_max = ratio * |d_e| (sets the DOB-scaled policy; the paper: 0.15)");
  app.add_option("--dmax-floor", dmax_floor, "lower bound of the DOB-scaled D_max (u units)");
  app.add_option("--q-cutoff-hz", q_text, "Q(s) cutoff in Hz, or 'auto' (robust stability + noise budget)");
  app.add_option("--switching", switching, "switching law: sign (paper), saturation or implicit")
      ->check(CLI::IsMember({"sign", "saturation", "implicit"}));
  app.add_option("--observer", observer, "state estimate on the device: observer or derivative")
      ->check(CLI::IsMember({"observer", "derivative"}));
  app.add_option("--observer-poles", observer_poles_text, "observer poles in rad/s (default 10x the controller's)");
  app.add_flag("--no-dob", no_dob, "design without the DOB");
  app.add_flag("--no-ismc", no_ismc, "design without the switching input");
  app.add_flag("--force", force, "accept a Q cutoff at or above a tenth of the sample rate");
  app.add_flag("--tune", tune, "choose the Q cutoff and the D_max floor with NLopt (cost: tracking + chattering)");
  app.add_option("-o,--output", output_path, "write controller.json here (whole or not at all)");
  app.add_option("--plot-dir", plot_dir, "write PNG plots (gnuplot) and their data here");
  app.add_flag("--version", version, "print the version and exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return e.get_exit_code() == 0 ? app.exit(e) : (app.exit(e), kExitUsage);
  }
  if (version) {
    std::cout << "sea-design " << sea::kVersion << "\n";
    return 0;
  }

  // Model.
  io::ModelDocument model;
  std::string model_bytes;
  if (!model_path.empty()) {
    if (!num_text.empty() || !den_text.empty()) return error("give MODEL.json or --num/--den, not both", kExitUsage);
    auto m = io::read_model(model_path);
    if (!m) return error(m.error().message, kExitBadInput);
    model = *m;
    if (auto bytes = io::read_file(model_path)) model_bytes = *bytes;
  } else {
    if (num_text.empty() || den_text.empty()) {
      return error("no model (usage: sea-design MODEL.json -o controller.json, or --num B --den 1,A1,A0)", kExitUsage);
    }
    auto n = parse_list(num_text);
    auto d = parse_list(den_text);
    if (!n) return error("--num: expected comma-separated numbers, got '" + num_text + "'", kExitUsage);
    if (!d) return error("--den: expected comma-separated numbers, got '" + den_text + "'", kExitUsage);
    model.num = *n;
    model.den = *d;
  }
  auto g = lti::make_transfer_function(model.num, model.den);
  if (!g) return error((model_path.empty() ? "--num/--den" : model_path) + ": " + g.error().message, kExitBadInput);

  // Config, then flags over it.
  io::DesignConfig cfg = io::default_design_config();
  if (!config_path.empty()) {
    auto c = io::read_design_config(config_path);
    if (!c) return error(c.error().message, kExitBadInput);
    cfg = *c;
  }
  design::DesignOptions& o = cfg.options;
  if (!poles_text.empty()) {
    auto p = parse_poles(poles_text);
    if (!p) return error("--poles: expected e.g. -4,-5 or -3+2i,-3-2i, got '" + poles_text + "'", kExitUsage);
    o.poles = *p;
  }
  if (!observer_poles_text.empty()) {
    auto p = parse_poles(observer_poles_text);
    if (!p) return error("--observer-poles: expected e.g. -40,-50, got '" + observer_poles_text + "'", kExitUsage);
    o.observer_poles = *p;
  }
  if (rate_hz) o.sample_rate_hz = *rate_hz;
  if (dmax && dob_ratio)
    return error("--dmax and --dob-ratio exclude each other (fixed or DOB-scaled D_max)", kExitUsage);
  if (dmax) {
    o.d_max = *dmax;
    o.dmax_policy = device::DmaxPolicy::kFixed;
  }
  if (dob_ratio) {
    o.dob_ratio = *dob_ratio;
    o.dmax_policy = device::DmaxPolicy::kDobRatio;
  }
  if (dmax_floor) o.d_floor = *dmax_floor;
  if (!q_text.empty()) {
    if (q_text == "auto") {
      o.q_auto = true;
    } else if (double f = 0.0; parse_double(q_text, &f)) {
      o.q_auto = false;
      o.q_cutoff_hz = f;
    } else {
      return error("--q-cutoff-hz: expected a number of Hz or 'auto', got '" + q_text + "'", kExitUsage);
    }
  }
  if (!switching.empty()) {
    o.switching = switching == "sign"         ? device::Switching::kSign
                  : switching == "saturation" ? device::Switching::kSaturation
                                              : device::Switching::kImplicit;
  }
  if (!observer.empty()) {
    o.estimator = observer == "observer" ? device::Estimator::kObserver : device::Estimator::kFilteredDerivative;
  }
  if (no_dob) {
    o.dob = false;
    if (o.dmax_policy == device::DmaxPolicy::kDobRatio) o.dmax_policy = device::DmaxPolicy::kFixed;
  }
  if (no_ismc) o.ismc = false;
  if (force) o.force = true;
  if (o.noise_std == 0.0) o.noise_std = model.noise_std;
  // Parameter uncertainty: model.json's standard deviations, else the configured relative one.
  for (const auto& p : model.parameters) {
    if (p.std > 0.0) o.sigmas.push_back({p.name, p.std});
  }
  if (o.sigmas.empty() && cfg.default_relative_sigma > 0.0) {
    const lti::TransferFunction gn = g->normalized();
    for (Eigen::Index i = 0; i < gn.num.size(); ++i) {
      o.sigmas.push_back(
          {"b" + std::to_string(gn.num.size() - 1 - i), cfg.default_relative_sigma * std::fabs(gn.num(i))});
    }
    for (Eigen::Index i = 1; i < gn.den.size(); ++i) {
      o.sigmas.push_back(
          {"a" + std::to_string(gn.den.size() - 1 - i), cfg.default_relative_sigma * std::fabs(gn.den(i))});
    }
  }

  auto d = design::design_controller(*g, o);
  if (!d)
    return error((model_path.empty() ? std::string("--num/--den") : model_path) + ": " + d.error().message,
                 kExitBadInput);

  std::cout << "sea-design " << sea::kVersion << ": " << (model_path.empty() ? "--num/--den" : model_path) << "\n\n";
  std::cout << design_app::design_report(*d);

  std::vector<design::PlantCase> plants = design::prediction_plants(*d);
  if (!cfg.perturbed_plants && plants.size() > 1) plants.resize(1);
  if (plants.empty()) warn("the prediction needs a 2nd-order model without zeros (the simulated SEA's form); skipped");

  design::Scenario stored = cfg.scenarios.front();
  stored.full_state = false;
  stored.noise_std = std::max(stored.noise_std, model.noise_std);

  if (tune && !plants.empty()) {
    design::TuneOptions t;
    t.q_min_hz = cfg.tune_q_min_hz;
    t.q_max_hz = cfg.tune_q_max_hz;
    t.floor_max = cfg.tune_floor_max;
    t.chatter_weight = cfg.tune_chatter_weight;
    auto tuned = design::tune_design(*g, o, plants, stored, t);
    if (!tuned) return error(tuned.error().message, kExitBadInput);
    std::cout << "\nTune (NLopt " << tuned->evaluations << " evaluations; cost = sum of max|e1| + " << t.chatter_weight
              << " HF rms u over " << plants.size() << " plants, " << stored.name << "):\n";
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "  before: Q %.4g Hz, floor %.4g -> cost %.5g\n  after:  Q %.4g Hz, floor %.4g -> cost %.5g\n",
                  tuned->before_q_hz, tuned->before_floor, tuned->before_cost, tuned->q_hz, tuned->floor, tuned->cost);
    std::cout << buf;
    o = tuned->design.options;
    d = tuned->design;
    std::cout << "\nTuned design:\n" << design_app::design_report(*d);
  }

  std::vector<std::pair<std::string, design::Trace>> plot_traces;
  for (const auto& sc : cfg.scenarios) {
    if (plants.empty()) break;
    std::cout << "\nPrediction (" << design_app::scenario_title(sc) << "; e1 = x1 - nominal x1):\n";
    std::cout << design_app::prediction_table_text(design::prediction_table(*d, plants, sc));
  }
  for (const auto& w : d->warnings) warn(w);

  if (!plot_dir.empty() && !plants.empty()) {
    for (const auto& v : design::comparison_variants()) {
      plot_traces.emplace_back(
          v.name, design::simulate_loop(design::variant_params(*d, v), plants[0].config, cfg.scenarios.front()));
    }
    plot_traces.emplace_back("selected, y measured", design::simulate_loop(d->params, plants[0].config, stored));
    const auto pr = design_app::write_plots(plot_dir, *d, plot_traces);
    if (!pr.ok)
      warn(pr.message);
    else
      std::cout << "\nPlots: " << pr.files.size() << " PNG files in " << plot_dir << "\n";
  }

  if (!output_path.empty()) {
    io::ControllerDocument doc = io::make_controller_document(*d, cfg.watchdog_ms);
    doc.tool_version = sea::kVersion;
    doc.model_file = model_path;
    doc.model_fnv1a64 = model_bytes.empty() ? "" : io::fnv1a64_hex(model_bytes);
    if (!plants.empty()) {
      const design::Trace tr = design::simulate_loop(d->params, plants[0].config, stored);
      design::Scenario fs = stored;
      fs.full_state = true;
      fs.noise_std = cfg.scenarios.front().noise_std;
      doc.has_prediction = true;
      auto& p = doc.predicted;
      p.scenario = stored.name;
      p.duration_s = stored.duration_s;
      const auto kind = stored.disturbance.kind;
      p.disturbance = kind == plant::DisturbanceKind::kNone   ? "none"
                      : kind == plant::DisturbanceKind::kStep ? "step"
                      : kind == plant::DisturbanceKind::kSine ? "sine"
                                                              : "random";
      p.disturbance_amplitude = stored.disturbance.amplitude;
      p.disturbance_start_s = stored.disturbance.start_s;
      p.disturbance_frequency_hz = stored.disturbance.frequency_hz;
      p.reference_amplitude = stored.reference_amplitude;
      p.reference_start_s = stored.reference_start_s;
      p.plant = "nominal";
      p.measurement = "y";
      p.metrics = design::trace_metrics(tr);
      p.full_state_metrics = design::trace_metrics(design::simulate_loop(d->params, plants[0].config, fs));
      double sum = 0.0;
      double tail = 0.0;
      const size_t n = tr.d_e.size();
      const size_t tail_n = std::max<size_t>(1, n / 10);
      for (size_t k = 0; k < n; ++k) {
        sum += tr.d_e[k];
        if (k >= n - tail_n) tail += tr.d_e[k];
      }
      p.mean_d_e = n ? sum / static_cast<double>(n) : 0.0;
      p.mean_d_e_steady = tail / static_cast<double>(tail_n);
    }
    if (auto w = io::write_controller(doc, output_path); !w) return error(w.error().message, kExitBadInput);
    std::cout << "\nWrote " << output_path << "\n";
  }
  return 0;
}
