// Fit metrics of a model's simulated output yhat against the measured y, as MATLAB's compare / aic report
// them, so numbers can be set side by side with the toolbox's. With N samples, p estimated parameters and
// the residual e = y - yhat:
//   fit %  = 100 (1 - ||e|| / ||y - mean(y)||)        (normalized RMSE fit; 100 = perfect, can be < 0)
//   MSE    = ||e||^2 / N
//   FPE    = MSE (1 + p/N) / (1 - p/N)                 (Akaike's final prediction error)
//   AIC    = N ln(MSE) + 2 p + N (ln(2 pi) + 1)       (= -2 ln L + 2 p for Gaussian e with variance MSE)
//   AICc   = AIC + 2 p (p + 1) / (N - p - 1)          (small-sample correction)
//   BIC    = N ln(MSE) + p ln(N) + N (ln(2 pi) + 1)
// Lower FPE/AIC/AICc/BIC is better; only differences between models on the SAME data mean anything.
// What it does not do: choose p (the caller counts the parameters it estimated, x0 included).
#pragma once

#include <Eigen/Dense>

namespace sea::identify {

struct FitMetrics {
  double fit_percent = 0.0;
  double mse = 0.0;
  double fpe = 0.0;
  double aic = 0.0;
  double aicc = 0.0;
  double bic = 0.0;
  Eigen::Index samples = 0;  // N
  int parameters = 0;        // p
};

// 100 (1 - ||y - yhat|| / ||y - mean(y)||); -inf when y is constant and yhat differs from it.
double fit_percent(const Eigen::VectorXd& y, const Eigen::VectorXd& y_hat);

// All of the above. y and y_hat have the same length N > p + 1 (asserted). FPE and AICc are +inf when
// p >= N - 1 (the formulas break down there).
FitMetrics compute_metrics(const Eigen::VectorXd& y, const Eigen::VectorXd& y_hat, int parameters);

}  // namespace sea::identify
