#include "plots.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <sstream>

#include "common/gnuplot.hpp"
#include "sea/io/atomic_file.hpp"
#include "sea/lti/discretize.hpp"
#include "sea/lti/frequency_response.hpp"

namespace sea::apps {
namespace {

// More points than a 1000-pixel-wide PNG can show only slow gnuplot down.
constexpr Eigen::Index kMaxTimePoints = 20000;

constexpr const char* kScript = R"gp(# Written by sea-identify; rerun with `gnuplot plots.gp` in this directory.
if (strstrt(GPVAL_TERMINALS, "pngcairo") > 0) {
  set terminal pngcairo size 1100,800 noenhanced
} else {
  set terminal png size 1100,800 noenhanced
}
set grid

set output "fit.png"
set multiplot layout 2,1 title "measured vs simulated output"
set ylabel "y"
plot "fit.dat" using 1:2 with lines lw 1 title "measured", "fit.dat" using 1:3 with lines lw 1 title "model"
set xlabel "t [s]"
set ylabel "residual"
plot "fit.dat" using 1:4 with lines lw 1 title "y - y_model"
unset multiplot
unset xlabel

set output "bode.png"
set multiplot layout 3,1 title "frequency response: H1 estimate vs model"
set logscale x
set xrange [f_lo:f_hi]
set key bottom left
# Estimates where the coherence is below 0.5 (output SNR < 1 in that bin) are drawn grey.
set ylabel "magnitude [dB]"
plot "frf.dat" using 1:($4 >= 0.5 ? $2 : 1/0) with points pt 7 ps 0.5 title "H1 estimate", \
     "frf.dat" using 1:($4 < 0.5 ? $2 : 1/0) with points pt 7 ps 0.3 lc rgb "#bbbbbb" title "H1, coherence < 0.5", \
     "model_frf.dat" using 1:2 with lines lw 2 title "model"
set ylabel "phase [deg]"
plot "frf.dat" using 1:($4 >= 0.5 ? $3 : 1/0) with points pt 7 ps 0.5 title "H1 estimate", \
     "frf.dat" using 1:($4 < 0.5 ? $3 : 1/0) with points pt 7 ps 0.3 lc rgb "#bbbbbb" title "H1, coherence < 0.5", \
     "model_frf.dat" using 1:3 with lines lw 2 title "model"
set ylabel "coherence"
set xlabel "f [Hz]"
set yrange [0:1.05]
plot "frf.dat" using 1:4 with lines lw 1 title "coherence"
unset multiplot
unset logscale x
unset xlabel
set autoscale x
set autoscale y
set key top right

set output "residuals.png"
set multiplot layout 2,1 title "residual tests (99 % band)"
set ylabel "r_ee(k)"
plot "autocorr.dat" using 1:2 with impulses lw 2 title "autocorrelation", bound with lines dt 2 lc rgb "red" title "99 %", -bound with lines dt 2 lc rgb "red" notitle
set xlabel "lag k [samples]"
set ylabel "r_eu(k)"
plot "crosscorr.dat" using 1:2 with impulses lw 2 title "cross-correlation with u", bound with lines dt 2 lc rgb "red" title "99 %", -bound with lines dt 2 lc rgb "red" notitle
unset multiplot
)gp";

// Appended when the delay was searched: the output-error cost of the refitted model per delay.
constexpr const char* kDelayScript = R"gp(
set output "delay.png"
set title "delay search: output-error cost per delay (o refitted, + chosen model moved there)"
set xlabel "input delay [samples]"
set ylabel "cost (SSR / 2)"
set logscale y
plot "delay.dat" using 1:($3 > 0 ? $2 : 1/0) with linespoints pt 7 title "refitted", \
     "delay.dat" using 1:($3 > 0 ? 1/0 : $2) with points pt 1 title "not refitted (upper bound)", \
     "delay.dat" using 1:($1 == chosen ? $2 : 1/0) with points pt 6 ps 3 lc rgb "red" title "chosen"
unset logscale y
unset title
)gp";

}  // namespace

PlotOutcome write_plots(const identify::IdentifyResult& r, const std::string& dir) {
  PlotOutcome out;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    out.message = dir + ": cannot create the plot directory: " + ec.message();
    return out;
  }
  const std::filesystem::path d(dir);
  const auto& data = r.estimation.data;
  // Every file goes through the tools' output-file policy (atomic_file.hpp), as model.json does.
  const auto save = [&](const std::string& name, const std::ostringstream& text) {
    auto w = io::write_file_atomic((d / name).string(), text.str());
    if (!w) out.message = w.error().message;
    return w.has_value();
  };
  {
    std::ostringstream f;
    f << "# t_s y y_model residual\n";
    const Eigen::Index step = std::max<Eigen::Index>(1, data.size() / kMaxTimePoints);
    char line[128];
    for (Eigen::Index k = 0; k < data.size(); k += step) {
      const double ys = k < r.fit.y_sim.size() ? r.fit.y_sim(k) : 0.0;
      std::snprintf(line, sizeof line, "%.6f %.9g %.9g %.9g\n", data.t0_s + static_cast<double>(k) * data.sample_time_s,
                    data.y(k), ys, data.y(k) - ys);
      f << line;
    }
    if (!save("fit.dat", f)) return out;
  }
  {
    std::ostringstream f;
    f << "# f_hz magnitude_db phase_deg coherence\n";
    if (r.frf) {
      for (Eigen::Index k = 0; k < r.frf->f_hz.size(); ++k) {
        f << r.frf->f_hz(k) << " " << lti::magnitude_db(r.frf->h(k)) << " " << lti::phase_deg(r.frf->h(k)) << " "
          << r.frf->coherence(k) << "\n";
      }
    }
    if (!save("frf.dat", f)) return out;
    std::ostringstream m;
    m << "# f_hz magnitude_db phase_deg (exact ZOH-sampled model with its delay)\n";
    const double nyquist = 0.5 / data.sample_time_s;
    const double f_lo = r.frf ? r.frf->f_hz(0) : 0.01 * nyquist;
    const Eigen::VectorXd f_hz = lti::logspace_hz(f_lo, 0.999 * nyquist, 400);
    const lti::DiscreteStateSpace sys = lti::c2d_zoh(r.fit.tf, data.sample_time_s);
    for (Eigen::Index k = 0; k < f_hz.size(); ++k) {
      const double w = 2.0 * std::numbers::pi * f_hz(k);
      const std::complex<double> h =
          lti::freqresp(sys, w) * std::polar(1.0, -w * static_cast<double>(r.fit.delay_samples) * data.sample_time_s);
      m << f_hz(k) << " " << lti::magnitude_db(h) << " " << lti::phase_deg(h) << "\n";
    }
    if (!save("model_frf.dat", m)) return out;
  }
  {
    std::ostringstream a;
    a << "# lag r_ee\n";
    for (Eigen::Index k = 0; k < r.residuals.autocorrelation.size(); ++k) {
      a << k << " " << r.residuals.autocorrelation(k) << "\n";
    }
    if (!save("autocorr.dat", a)) return out;
    std::ostringstream c;
    c << "# lag r_eu\n";
    for (Eigen::Index k = 0; k < r.residuals.cross_correlation.size(); ++k) {
      c << k - r.residuals.max_lag << " " << r.residuals.cross_correlation(k) << "\n";
    }
    if (!save("crosscorr.dat", c)) return out;
  }
  if (!r.fit.delay_costs.empty()) {
    std::ostringstream f;
    f << "# delay_samples cost refitted(1)/chosen model moved there(0)\n";
    for (const auto& row : r.fit.delay_costs) {
      f << row.delay_samples << " " << row.cost << " " << (row.refitted ? 1 : 0) << "\n";
    }
    if (!save("delay.dat", f)) return out;
  }
  {
    std::ostringstream s;
    // The Bode plot spans the data's resolution up to a decade above the excited band (or Nyquist).
    const double nyquist = 0.5 / data.sample_time_s;
    const double f_lo = r.frf ? r.frf->f_hz(0) : 0.01 * nyquist;
    const double band_hi = r.estimation.excitation.band_hi_hz;
    const double f_hi = band_hi > 0.0 ? std::min(nyquist, 10.0 * band_hi) : nyquist;
    s << "bound = " << r.residuals.bound << "\nf_lo = " << f_lo << "\nf_hi = " << f_hi << "\n" << kScript;
    if (!r.fit.delay_costs.empty()) s << "chosen = " << r.fit.delay_samples << "\n" << kDelayScript;
    if (!save("plots.gp", s)) return out;
  }
  out.ok = true;
  if (!gnuplot_available()) {
    out.message = "gnuplot not found: wrote the plot data and " + (d / "plots.gp").string() +
                  " but no PNGs (install gnuplot and run it there)";
    return out;
  }
  if (auto ran = run_gnuplot(d / "plots.gp", d); !ran) {
    out.message = ran.error() + "; the plot data is in " + d.string();
    return out;
  }
  out.gnuplot_ran = true;
  return out;
}

}  // namespace sea::apps
