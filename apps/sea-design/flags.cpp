#include "flags.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "common/exit_codes.hpp"
#include "sea/base/enum_names.hpp"
#include "sea/base/format.hpp"
#include "sea/design/names.hpp"

namespace sea::design_app {
namespace {

// One item of a comma-separated list: a finite real number, or (complex) a pole like -3+2i, parsed by CLI11.
// CLI11 splits the list (delimiter ','); it is only told not to pair "-4,-5" into the complex number -4-5i,
// which it does for a list of std::complex, hence strings checked and converted here.
CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        double v = 0.0;
        if (CLI::detail::lexical_cast(s, v) && std::isfinite(v)) return {};
        return "expected comma-separated numbers, got '" + s + "'";
      },
      "");
}

std::optional<std::complex<double>> to_pole(const std::string& s) {
  std::complex<double> c;
  if (!CLI::detail::lexical_cast(s, c) || !std::isfinite(c.real()) || !std::isfinite(c.imag())) return std::nullopt;
  return c;
}

CLI::Option* add_poles(CLI::App& app, const std::string& name, std::vector<std::complex<double>>& out,
                       const std::string& help, const std::string& example) {
  return app
      .add_option_function<std::vector<std::string>>(
          name,
          [&out](const std::vector<std::string>& items) {
            out.clear();
            for (const auto& item : items) out.push_back(*to_pole(item));
          },
          help)
      ->delimiter(',')
      ->allow_extra_args(false)  // one argument: `--poles -4,-5 model.json` leaves model.json positional
      ->type_name("POLE,...")
      ->check(CLI::Validator(
          [example](std::string& s) -> std::string {
            return to_pole(s) ? std::string() : "expected e.g. " + example + ", got '" + s + "'";
          },
          ""));
}

// The shortest %g text that reads back as v (an integer below 1e15 in full: 250, not 2.5e+02).
std::string shortest(double v) {
  if (v == std::trunc(v) && std::abs(v) < 1e15) return strf("%.0f", v);
  for (int digits = 1; digits <= 17; ++digits) {
    std::string s = strf("%.*g", digits, v);
    if (std::strtod(s.c_str(), nullptr) == v) return s;
  }
  return strf("%.17g", v);
}

// A value as design_arguments records it: a number or a pole in one canonical spelling (so "4", "4.0" and
// Python's 4.0 record alike, and "-3+2i" as "-3+2i"), anything else as given.
std::string canonical_value(const std::string& item) {
  double v = 0.0;
  if (CLI::detail::lexical_cast(item, v) && std::isfinite(v)) return shortest(v);
  if (const auto c = to_pole(item)) {
    if (c->imag() == 0.0) return shortest(c->real());
    return shortest(c->real()) + (c->imag() < 0.0 ? "-" : "+") + shortest(std::abs(c->imag())) + "i";
  }
  return item;
}

}  // namespace

std::vector<std::string> design_arguments(const CLI::App& app) {
  constexpr std::array<std::string_view, 6> kNotDesign = {"num", "den", "output", "plot-dir", "help", "version"};
  std::vector<std::string> args;
  for (const CLI::Option* o : app.get_options()) {
    if (o->count() == 0 || o->get_positional() || o->get_lnames().empty()) continue;
    const std::string& given = o->get_lnames().front();
    if (std::find(kNotDesign.begin(), kNotDesign.end(), given) != kNotDesign.end()) continue;
    // The deprecated spelling is recorded as what it means (once, if both were given).
    const std::string name = "--" + (given == "force" ? std::string("accept-high-cutoff") : given);
    if (std::find(args.begin(), args.end(), name) != args.end()) continue;
    args.push_back(name);
    if (o->get_expected_max() == 0) continue;  // a flag
    std::string value;
    if (name == "--config" || name == "--sim-config") {
      // A file: absolute, so the advice names it from wherever it is run (sea-run runs elsewhere).
      value = std::filesystem::absolute(o->results().back()).lexically_normal().string();
    } else {
      for (const std::string& item : o->results()) value += (value.empty() ? "" : ",") + canonical_value(item);
    }
    args.push_back(value);
  }
  return args;
}

void add_design_flags(CLI::App& app, DesignFlags& f) {
  app.add_option("MODEL.json", f.model_path, "the identified model (sea-identify's model.json)");
  app.add_option("--num", f.num, "instead of MODEL.json: numerator, descending powers, e.g. 0.6945")
      ->delimiter(',')
      ->allow_extra_args(false)
      ->type_name("NUMBER,...")
      ->check(finite_number());
  app.add_option("--den", f.den, "instead of MODEL.json: denominator, e.g. 1,21.57,49.95")
      ->delimiter(',')
      ->allow_extra_args(false)
      ->type_name("NUMBER,...")
      ->check(finite_number());
  app.add_option("--config", f.config_path, "design config (default: the paper's design; see configs/design.json)");
  add_poles(app, "--poles", f.poles, "closed-loop poles in rad/s, e.g. -4,-5 or -3+2i,-3-2i (default the paper's)",
            "-4,-5 or -3+2i,-3-2i");
  app.add_option("--rate-hz", f.rate_hz, "device sample rate (default 1000)");
  app.add_option("--dmax", f.dmax, "fixed switching gain D_max (u units; sets the fixed policy)");
  app.add_option("--dob-ratio", f.dob_ratio, "D_max = ratio * |d_e| (sets the DOB-scaled policy; the paper: 0.15)");
  app.add_option("--dmax-floor", f.dmax_floor, "lower bound of the DOB-scaled D_max (u units)");
  app.add_option("--q-cutoff-hz", f.q_cutoff, "Q(s) cutoff in Hz, or 'auto' (robust stability + noise budget)")
      ->check(CLI::Validator(
          [](std::string& s) -> std::string {
            double v = 0.0;
            if (s == "auto" || (CLI::detail::lexical_cast(s, v) && std::isfinite(v))) return {};
            return "expected a number of Hz or 'auto', got '" + s + "'";
          },
          ""))
      ->type_name("HZ|auto");
  app.add_option("--switching", f.switching,
                 "switching law: " + base::joined_names(design::kSwitchingNames) + " (the paper: sign)")
      ->check(CLI::IsMember(base::names(design::kSwitchingNames)));
  // One name for the knob: the config's estimator.kind and DesignOptions::estimator; --observer, its first
  // spelling, stays an alias.
  app.add_option(
         "--estimator,--observer", f.observer,
         "state estimate on the device (config: estimator.kind): " + base::joined_names(design::kChoosableEstimators) +
             " (kalman-eso with the jump detector; needs --no-dob)")
      ->check(CLI::IsMember(base::names(design::kChoosableEstimators)));
  app.add_option("--friction-compensation", f.friction_compensation,
                 "friction feed-forward on the device against the model's Coulomb friction (config: "
                 "friction_compensation): " +
                     base::joined_names(design::kFrictionCompensationNames) +
                     " (auto: on when model.json has friction)")
      ->check(CLI::IsMember(base::names(design::kFrictionCompensationNames)));
  add_poles(app, "--observer-poles", f.observer_poles, "observer poles in rad/s (default 10x the controller's)",
            "-40,-50");
  app.add_flag("--no-dob", f.no_dob, "design without the DOB");
  app.add_flag("--no-ismc", f.no_ismc, "design without the switching input");
  app.add_flag("--accept-high-cutoff", f.accept_high_cutoff,
               "accept a Q cutoff at or above a tenth of the sample rate (config: dob.force)");
  app.add_flag("--force", f.force, "deprecated spelling of --accept-high-cutoff");
  app.add_flag("--tune", f.tune,
               "choose the Q cutoff and the D_max floor (with estimator kalman-eso: its intensity and a fixed D) with "
               "NLopt (cost: tracking + chattering), within the config's tune bounds");
  app.add_option("--sim-config", f.sim_config_path,
                 "predict (stored prediction, --tune, --front) with this virtual SEA's sensor noise and ADC "
                 "instead of the model's noise_std (see configs/sim.json); its one_sample_delay is not applied "
                 "(the prediction's '+1 sample delay' plant is that case); a model without a noise figure is also "
                 "designed for that sensor");
  app.add_flag("--front", f.front,
               "sweep each design family over its knob and print (and with --plot-dir plot) the front of max|e1| "
               "against HF rms u");
  app.add_option("-o,--output", f.output_path, "write controller.json here (whole or not at all)");
  app.add_option("--plot-dir", f.plot_dir, "write PNG plots (gnuplot) and their data here");
}

std::expected<void, apps::Failure> apply_flags(const DesignFlags& f, design::DesignOptions& o) {
  if (!f.poles.empty()) o.poles = f.poles;
  if (!f.observer_poles.empty()) o.observer_poles = f.observer_poles;
  if (f.rate_hz) o.sample_rate_hz = *f.rate_hz;
  if (f.dmax && f.dob_ratio) {
    return std::unexpected(
        apps::Failure{"--dmax and --dob-ratio exclude each other (fixed or DOB-scaled D_max)", apps::kExitUsage});
  }
  if (f.dmax) {
    o.d_max = *f.dmax;
    o.dmax_policy = device::DmaxPolicy::kFixed;
  }
  if (f.dob_ratio) {
    o.dob_ratio = *f.dob_ratio;
    o.dmax_policy = device::DmaxPolicy::kDobRatio;
  }
  if (f.dmax_floor) o.d_floor = *f.dmax_floor;
  if (f.q_cutoff == "auto") {
    o.q_auto = true;
  } else if (!f.q_cutoff.empty()) {
    o.q_auto = false;
    (void)CLI::detail::lexical_cast(f.q_cutoff, o.q_cutoff_hz);  // checked by the flag's validator
  }
  if (!f.switching.empty()) {
    (void)base::parse_name(design::kSwitchingNames, f.switching, &o.switching);  // checked by the flag's IsMember
  }
  if (!f.observer.empty()) {
    (void)base::parse_name(design::kChoosableEstimators, f.observer, &o.estimator);  // checked by IsMember
  }
  if (!f.friction_compensation.empty()) {
    (void)base::parse_name(design::kFrictionCompensationNames, f.friction_compensation,
                           &o.friction_compensation);  // checked by IsMember
  }
  if (f.no_dob) {
    o.dob = false;
    if (o.dmax_policy == device::DmaxPolicy::kDobRatio) o.dmax_policy = device::DmaxPolicy::kFixed;
  }
  if (f.no_ismc) o.ismc = false;
  if (f.accept_high_cutoff || f.force) o.accept_high_cutoff = true;
  return {};
}

}  // namespace sea::design_app
