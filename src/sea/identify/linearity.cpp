#include "sea/identify/linearity.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "sea/base/format.hpp"

namespace sea::identify {
namespace {

// The static gain, or for a model with integrators its velocity gain (identify's low_frequency_gain): finite
// either way, so the sweeps' gains compare.
double dc_gain(const FitResult& fit) { return low_frequency_gain(fit.tf, fit.structure.integrators); }

std::string where(const Signals& all, std::size_t k) {
  return all.source + (k < all.lines.size() ? ":" + std::to_string(all.lines[k]) : " sample " + std::to_string(k)) +
         ": ";
}

// Mean 20 log10 |H / H_ref| over the bins of [lo, hi] Hz where both coherences reach min_coherence.
std::pair<double, int> frf_gain_db(const FrequencyResponseEstimate& h, const FrequencyResponseEstimate& ref,
                                   double lo_hz, double hi_hz, double min_coherence) {
  double sum = 0.0;
  int n = 0;
  const Eigen::Index bins = std::min(h.f_hz.size(), ref.f_hz.size());
  for (Eigen::Index i = 0; i < bins; ++i) {
    if (h.f_hz(i) < lo_hz || h.f_hz(i) > hi_hz || std::abs(h.f_hz(i) - ref.f_hz(i)) > 1e-9 * ref.f_hz(i)) continue;
    if (h.coherence(i) < min_coherence || ref.coherence(i) < min_coherence) continue;
    const double a = std::abs(h.h(i)), b = std::abs(ref.h(i));
    if (!(a > 0.0 && b > 0.0)) continue;
    sum += 20.0 * std::log10(a / b);
    ++n;
  }
  return {n > 0 ? sum / n : 0.0, n};
}

std::string pct(double share) { return strf("%+.1f %%", 100.0 * share); }

}  // namespace

Result<std::vector<Signals>> split_sweeps(const Signals& all, const std::vector<double>& sweep) {
  if (sweep.size() != all.u.size()) {
    return fail(ErrorCode::kBadData, all.source + ": the sweep column has " + std::to_string(sweep.size()) +
                                         " values for " + std::to_string(all.u.size()) + " samples");
  }
  std::map<int, Signals> by_index;
  int current = -1;
  for (std::size_t k = 0; k < sweep.size(); ++k) {
    const double v = sweep[k];
    if (!(v >= 0.0 && v <= 1e6 && v == std::floor(v))) {
      return fail(ErrorCode::kBadData, where(all, k) + "the sweep column holds " + strf("%g", v) +
                                           ", expected a sweep index 0, 1, ... (--sweep-col '' ignores the column)");
    }
    const int index = static_cast<int>(v);
    if (index != current) {
      if (by_index.contains(index)) {
        return fail(ErrorCode::kBadData, where(all, k) + "sweep " + std::to_string(index) +
                                             " begins again after sweep " + std::to_string(current) +
                                             " (the rows of a sweep must be contiguous)");
      }
      Signals& s = by_index[index];
      s.source = all.source + " (sweep " + std::to_string(index) + ")";
      current = index;
    }
    Signals& s = by_index[index];
    s.t.push_back(all.t[k]);
    s.u.push_back(all.u[k]);
    s.y.push_back(all.y[k]);
    if (k < all.seq.size()) s.seq.push_back(all.seq[k]);
    if (k < all.r.size()) s.r.push_back(all.r[k]);
    if (k < all.lines.size()) s.lines.push_back(all.lines[k]);
  }
  std::vector<Signals> out;
  out.reserve(by_index.size());
  for (auto& [index, s] : by_index) out.push_back(std::move(s));
  return out;
}

double sweep_amplitude(const Signals& s) {
  if (s.u.empty()) return 0.0;
  const auto [lo, hi] = std::minmax_element(s.u.begin(), s.u.end());
  return 0.5 * (*hi - *lo);
}

int largest_sweep(const std::vector<Signals>& sweeps) {
  int best = 0;
  for (std::size_t k = 1; k < sweeps.size(); ++k) {
    if (sweep_amplitude(sweeps[k]) > sweep_amplitude(sweeps[static_cast<std::size_t>(best)])) {
      best = static_cast<int>(k);
    }
  }
  return best;
}

Result<LinearityResult> check_linearity(const std::vector<Signals>& sweeps, const IdentifyOptions& options,
                                        const LinearityOptions& lo, const IdentifyResult* reference_fit) {
  if (sweeps.size() < 2) return fail(ErrorCode::kInvalidOptions, "the linearity check needs two sweeps or more");
  LinearityResult r;
  r.reference = largest_sweep(sweeps);
  IdentifyOptions o = options;
  o.orders.reset();
  // The sweeps compare as linear models (a friction model would absorb the very change this looks for); the
  // friction_check then says whether friction accounts for it.
  o.friction = FrictionChoice::kNone;
  if (o.frf.segment_length == 0) {
    // One segment length for all, so the FRF bins of the sweeps are the same frequencies.
    Eigen::Index shortest = static_cast<Eigen::Index>(sweeps.front().u.size());
    for (const auto& s : sweeps) shortest = std::min(shortest, static_cast<Eigen::Index>(s.u.size()));
    o.frf.segment_length = default_segment_length(shortest);
  }
  for (std::size_t k = 0; k < sweeps.size(); ++k) {
    SweepFit f;
    f.sweep = static_cast<int>(k);
    f.amplitude = sweep_amplitude(sweeps[k]);
    if (reference_fit != nullptr && static_cast<int>(k) == r.reference) {
      f.result = *reference_fit;
    } else {
      auto fit = identify(sweeps[k], nullptr, o);
      if (!fit) return fail(fit.error().code, fit.error().message + " (" + sweeps[k].source + ")");
      f.result = std::move(*fit);
    }
    r.fits.push_back(std::move(f));
  }
  const SweepFit& ref = r.fits[static_cast<std::size_t>(r.reference)];
  const FitResult& rf = ref.result.fit;
  const Eigen::Index nm = rf.structure.num_model();
  for (Eigen::Index i = 0; i < nm; ++i) r.names.push_back(rf.names[static_cast<std::size_t>(i)]);
  const double ref_dc = dc_gain(rf);
  const Excitation& band = ref.result.estimation.excitation;
  double worst_z = 0.0;
  std::string worst_name;
  double worst_db = 0.0;
  for (const SweepFit& f : r.fits) {
    SweepComparison c;
    c.sweep = f.sweep;
    c.amplitude = f.amplitude;
    const FitResult& ff = f.result.fit;
    const bool same = ff.structure.num_model() == nm;
    for (Eigen::Index i = 0; i < nm && same; ++i) {
      c.value.push_back(ff.theta(i));
      c.std.push_back(ff.std(i));
      const double s = std::hypot(ff.std(i), rf.std(i));
      const double z = f.sweep == r.reference ? 0.0 : (s > 0.0 ? (ff.theta(i) - rf.theta(i)) / s : 0.0);
      c.z.push_back(z);
      if (std::abs(z) > c.max_abs_z) {
        c.max_abs_z = std::abs(z);
        c.max_z_name = r.names[static_cast<std::size_t>(i)];
      }
    }
    c.dc_gain = dc_gain(ff);
    c.dc_gain_change = c.dc_gain / ref_dc - 1.0;
    if (f.result.frf && ref.result.frf && f.sweep != r.reference) {
      std::tie(c.frf_gain_db, c.frf_bins) =
          frf_gain_db(*f.result.frf, *ref.result.frf, band.band_lo_hz, band.band_hi_hz, lo.min_coherence);
    }
    if (c.max_abs_z > worst_z) {
      worst_z = c.max_abs_z;
      worst_name = c.max_z_name;
    }
    if (std::abs(c.dc_gain_change) > std::abs(r.gain_change)) {
      r.gain_change = c.dc_gain_change;
      r.gain_change_sweep = c.sweep;
    }
    if (std::abs(c.frf_gain_db) > std::abs(worst_db)) worst_db = c.frf_gain_db;
    r.rows.push_back(std::move(c));
  }
  const double tol_db = 20.0 * std::log10(1.0 + lo.gain_tolerance);
  const bool significant = worst_z > lo.max_sigma;
  const bool matters = std::abs(r.gain_change) > lo.gain_tolerance || std::abs(worst_db) > tol_db;
  r.linear = !(significant && matters);
  const SweepComparison& g = r.rows[static_cast<std::size_t>(r.gain_change_sweep)];
  const std::string at = " (static gain " + pct(r.gain_change) + " at amplitude " + strf("%.4g", g.amplitude) +
                         " against " + strf("%.4g", ref.amplitude) + ", FRF gain " + strf("%+.2f dB", worst_db) + ")";
  if (!significant) {
    r.verdict = "linear within noise: no parameter moves by more than " + strf("%.3g", lo.max_sigma) +
                " sigma between amplitudes (largest " + strf("%.2g", worst_z) + " sigma" +
                (worst_name.empty() ? "" : ", " + worst_name) + ")" + at;
  } else if (!matters) {
    r.verdict = "linear within " + strf("%.3g", 100.0 * lo.gain_tolerance) + " %: " + worst_name + " moves by " +
                strf("%.2g", worst_z) + " sigma between amplitudes, but the gain changes by less" + at;
  } else {
    r.verdict = "the gain changes with amplitude by " + strf("%.1f", 100.0 * std::abs(r.gain_change)) +
                " %: a nonlinearity such as friction; try --friction auto" + at + "; " + worst_name + " moves by " +
                strf("%.2g", worst_z) + " sigma";
    if (lo.friction_check) r.friction_note = lo.friction_check(r.fits);
  }
  return r;
}

std::optional<std::string> friction_accounts_for(const std::vector<SweepFit>& fits, FrictionChoice choice,
                                                 FrictionSymmetry symmetry, double max_sigma) {
  if (choice == FrictionChoice::kNone || fits.size() < 2) return std::nullopt;
  std::size_t ref = 0;
  for (std::size_t k = 1; k < fits.size(); ++k) {
    if (fits[k].amplitude > fits[ref].amplitude) ref = k;
  }
  // Each sweep's model with friction: the linear parameters (theta's first num_model) and their sigma.
  struct WithFriction {
    Eigen::VectorXd theta, std;
    std::string levels;
  };
  std::vector<WithFriction> with;
  for (const SweepFit& f : fits) {
    if (f.result.noise_model == NoiseModel::kDrift || f.result.closed_loop.used) {
      return std::string("friction: not checked: sweep ") + std::to_string(f.sweep) + " was fitted " +
             (f.result.closed_loop.used ? "in closed loop" : "with the drift noise model") +
             ", where the friction model is not fitted";
    }
    FrictionFitOptions fo;
    fo.choice = choice;
    fo.symmetry = symmetry;
    auto d = decide_friction(f.result.estimation.data, f.result.fit, fo);
    if (!d || !d->fit) {
      return "friction: no friction model fits sweep " + std::to_string(f.sweep) + " (amplitude " +
             strf("%.4g", f.amplitude) + ")" + (d ? ": " + d->decision : ": " + d.error().message) +
             "; the change with amplitude is not friction alone";
    }
    WithFriction w;
    const Eigen::Index nm = f.result.fit.structure.num_model();
    w.theta = d->fit->theta.head(nm);
    w.std = d->fit->std.head(nm);
    const plant::FrictionLaw l = d->fit->law();
    w.levels = strf("%.4g", f.amplitude) + ": F_c " + strf("%.3g", l.coulomb_mean());
    with.push_back(std::move(w));
  }
  double worst = 0.0;
  std::string worst_name;
  const auto& names = fits[ref].result.fit.names;
  for (std::size_t k = 0; k < with.size(); ++k) {
    if (k == ref || with[k].theta.size() != with[ref].theta.size()) continue;
    for (Eigen::Index i = 0; i < with[k].theta.size(); ++i) {
      const double s = std::hypot(with[k].std(i), with[ref].std(i));
      const double z = s > 0.0 ? std::abs(with[k].theta(i) - with[ref].theta(i)) / s : 0.0;
      if (z > worst) {
        worst = z;
        worst_name = i < static_cast<Eigen::Index>(names.size()) ? names[static_cast<std::size_t>(i)] : "";
      }
    }
  }
  std::string levels;
  for (const auto& w : with) levels += (levels.empty() ? "" : ", ") + w.levels;
  const std::string tail = " (largest " + strf("%.2g", worst) + " sigma" +
                           (worst_name.empty() ? "" : ", " + worst_name) + "; per amplitude " + levels + ")";
  if (worst <= max_sigma) {
    return "friction accounts for it: with a friction model each sweep's linear parameters agree within " +
           strf("%.3g", max_sigma) + " sigma" + tail;
  }
  return "friction does not account for all of it: with a friction model the sweeps still differ" + tail;
}

std::string LinearityResult::report() const {
  std::string s = "linearity:   " + std::to_string(fits.size()) + " sweeps; the main fit is sweep " +
                  std::to_string(reference) + " (amplitude " +
                  strf("%.4g", fits[static_cast<std::size_t>(reference)].amplitude) +
                  ", the largest); each sweep against it (z: difference / combined sigma)\n";
  s += strf("  %-6s %-10s", "sweep", "amplitude");
  for (const auto& n : names) s += strf(" %-22s", (n + " (z)").c_str());
  s += strf(" %-12s %-9s %s\n", "G(0)", "change", "FRF gain");
  for (const auto& c : rows) {
    s += strf("  %-6d %-10.4g", c.sweep, c.amplitude);
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (i >= c.value.size()) {
        s += strf(" %-22s", "n/a");
      } else if (c.sweep == reference) {
        s += strf(" %-22s", strf("%.6g", c.value[i]).c_str());
      } else {
        s += strf(" %-22s", strf("%.6g (%+.2g)", c.value[i], c.z[i]).c_str());
      }
    }
    if (c.sweep == reference) {
      s += strf(" %-12.6g %-9s %s\n", c.dc_gain, "ref", "ref");
    } else {
      const std::string frf = c.frf_bins > 0 ? strf("%+.2f dB (%d bins)", c.frf_gain_db, c.frf_bins) : "n/a";
      s += strf(" %-12.6g %-9s %s\n", c.dc_gain, pct(c.dc_gain_change).c_str(), frf.c_str());
    }
  }
  s += "verdict:     " + verdict + "\n";
  if (friction_note) s += "             " + *friction_note + "\n";
  return s;
}

}  // namespace sea::identify
