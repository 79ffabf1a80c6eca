// Shared fixtures of the design tests: the paper's plant and a design with the paper's choices.
#pragma once

#include "sea/design/design.hpp"
#include "sea/lti/transfer_function.hpp"

namespace sea::design::testing {

inline lti::TransferFunction paper_plant() {
  lti::TransferFunction g;
  g.num = Eigen::VectorXd::Constant(1, 0.6945);
  g.den = Eigen::Vector3d(1.0, 21.57, 49.95);
  return g;
}

}  // namespace sea::design::testing
