// --plot-dir: a run's figures as one gnuplot data file (run.dat), one script (plots.gp) and, when gnuplot is
// installed, the PNGs it draws:
//   run_tracking.png   r and y against t (and the nominal closed-loop response the ISMC should give);
//   run_input.png      u with its parts u0, u_d and the DOB estimate d_e;
//   run_sliding.png    the sliding variable s2.
// The data and script stay, so a person can restyle a plot and rerun `gnuplot plots.gp` in the directory.
#pragma once

#include <string>
#include <vector>

#include "run_store.hpp"

namespace sea::run {

struct PlotResult {
  bool ok = false;           // data and script written
  bool gnuplot_ran = false;  // and the PNGs drawn
  std::string message;       // what failed, or a warning
};

// The run's plot copy (every sample of a run up to PlotCopy::kMaxPoints, decimated beyond), with the nominal
// response in y units.
PlotResult write_run_plots(const PlotCopy& plots, const std::string& dir);

}  // namespace sea::run
