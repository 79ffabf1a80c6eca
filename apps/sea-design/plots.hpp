// sea-design --plot-dir: gnuplot PNGs of the prediction (for the nominal plant and the first scenario) and of
// the design: per controller the states, u, d against d_e and s2; |Delta Q| and |Q| against frequency; the
// pole map. Each plot's data (.dat) and script (.gp) stay beside the PNG so a person can replot them.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "sea/design/design.hpp"
#include "sea/design/front.hpp"
#include "sea/design/prediction.hpp"

namespace sea::design_app {

struct PlotResult {
  bool ok = true;
  std::string message;  // what failed (a warning for main: plots never fail the design)
  std::vector<std::string> files;
};

PlotResult write_plots(const std::string& dir, const design::Design& d,
                       const std::vector<std::pair<std::string, design::Trace>>& traces);

// front.png: max|e1| against HF rms u (log axes), one curve per family (feasible points), the overall front, the
// paper's and the selected design's points; front.dat (one block per family, then the front, paper, selected; a
// block without a feasible point holds one NaN row so gnuplot's index numbering stays one block per curve).
// title: the scenario the points were simulated under (scenario_title).
PlotResult write_front_plot(const std::string& dir, const design::Front& front, const design::FrontPoint& paper,
                            const design::FrontPoint& selected, const std::string& title);

}  // namespace sea::design_app
