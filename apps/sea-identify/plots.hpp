// --plot-dir: the three figures of an identification as gnuplot data files, one script (plots.gp) and,
// when gnuplot is installed, the PNGs it draws:
//   fit.png        measured vs simulated output, and the residual below it;
//   bode.png       the H1 frequency response estimate vs the model (magnitude, phase) with the coherence;
//   residuals.png  residual autocorrelation and residual-input cross-correlation with the 99 % band.
// The script picks the pngcairo terminal when gnuplot has it, else png. The data files stay, so a person
// can restyle the plots and rerun `gnuplot plots.gp` in the directory.
#pragma once

#include <string>

#include "sea/identify/identify.hpp"

namespace sea::apps {

struct PlotOutcome {
  bool ok = false;  // data and script written (and PNGs drawn when gnuplot ran)
  bool gnuplot_ran = false;
  std::string message;  // error (when !ok) or a warning (gnuplot missing or failed)
};

PlotOutcome write_plots(const identify::IdentifyResult& result, const std::string& dir);

}  // namespace sea::apps
