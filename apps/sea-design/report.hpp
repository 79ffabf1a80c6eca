// sea-design's printed report: the design (gains, poles, observer, ISMC, D_max, Q with margins, the discrete
// coefficients) and the prediction tables. Pure formatting into strings; main prints them.
#pragma once

#include <string>
#include <vector>

#include "sea/design/design.hpp"
#include "sea/design/front.hpp"
#include "sea/design/prediction.hpp"

namespace sea::design_app {

std::string design_report(const design::Design& d);
std::string scenario_title(const design::Scenario& s);
std::string prediction_table_text(const std::vector<design::PredictionRow>& rows);
// The front's reference point: the paper's design (sign law, D = 0.15 |d_e|) at the paper's Q cutoff, its
// `value`; named with that cutoff, unlike the prediction table's "ISMC+DOB sign" row, which is the selected
// design's Q with the paper's law.
std::string paper_design_label(const design::FrontPoint& paper);
// The front: one row per point (family, knob, max|e1|, HF rms u, TV u, the robustness figure: peak |Delta Q|
// with a DOB, the worst prediction plant's max|e1| over the nominal's for a Kalman ESO design; whether on the
// family's and the overall front, or why infeasible), then the paper's and the selected design's points.
std::string front_table_text(const design::Front& front, const design::FrontPoint& paper,
                             const design::FrontPoint& selected);
// The selected design on the plants that are not the model: bounded, max|e1| and its ratio to nominal, margin.
std::string plant_margins_text(const std::vector<design::PlantMargin>& margins);

}  // namespace sea::design_app
