// State-space models: continuous x' = A x + B u, y = C x + D u, and discrete x[k+1] = A x[k] + B
// u[k], y[k] = C x[k] + D u[k] with its sample time. Plain aggregates of dynamic Eigen matrices so
// any size works (SISO in this project, but B may have several columns, e.g. the plant's command
// and load-force inputs). Dimensions are the caller's responsibility: A n x n, B n x m, C p x n, D
// p x m (asserted where used).
#pragma once

#include <Eigen/Dense>

namespace sea::lti {

struct StateSpace {
  Eigen::MatrixXd A, B, C, D;

  int order() const { return static_cast<int>(A.rows()); }
};

struct DiscreteStateSpace {
  Eigen::MatrixXd A, B, C, D;
  double sample_time_s = 0.0;

  int order() const { return static_cast<int>(A.rows()); }
};

}  // namespace sea::lti
