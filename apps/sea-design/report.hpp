// sea-design's printed report: the design (gains, poles, observer, ISMC, D_max, Q with margins, the discrete
// coefficients) and the prediction tables. Pure formatting into strings; main prints them.
#pragma once

#include <string>
#include <vector>

#include "sea/design/design.hpp"
#include "sea/design/prediction.hpp"

namespace sea::design_app {

std::string design_report(const design::Design& d);
std::string scenario_title(const design::Scenario& s);
std::string prediction_table_text(const std::vector<design::PredictionRow>& rows);

}  // namespace sea::design_app
