#include "sea/identify/oe_fit.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "sea/identify/sections.hpp"

namespace sea::identify {
namespace {

// The output-error cost in its compressed, exactly equivalent form. The N residuals r = y_sim - y
// enter Levenberg-Marquardt only through r^T r, J^T r and J^T J (cost, gradient, Gauss-Newton
// model), so the cost function hands Ceres p + 1 residuals
//   r~ = [ R^-T J^T r ; sqrt(r^T r - |R^-T J^T r|^2) ],  J~ = [ R ; 0 ],  with R^T R = J^T J,
// for which r~^T r~ = r^T r, J~^T r~ = J^T r and J~^T J~ = J^T J: every quantity Ceres computes
// (cost, gradient, step, model decrease, Jacobi scaling) is the same as with the N raw residuals,
// but nothing of size N is allocated, copied or factorized per iteration (measured: 60 000 samples,
// ~20 ms -> ~1 ms per solve). One pass over the data (OeSimulator::accumulate) produces r^T r, J^T
// r, J^T J with exact derivatives. Evaluations without a Jacobian only need the cost: r~ = [0 ...
// 0, |r|]. R is the symmetric square root Lambda^1/2 V^T D^-1 of the Jacobi-scaled J^T J = D^-1 V
// Lambda V^T D^-1 (eigenvalues floored at 1e-14 of the largest, for a nearly singular J^T J).
// The parameters Ceres moves are the search coordinates phi of sections.hpp (the den as a product of
// sections); J^T J and J^T r are mapped to them by T = d theta / d phi: T^T J^T J T and T^T J^T r.
class OutputErrorCost final : public ceres::CostFunction {
 public:
  OutputErrorCost(const OeSimulator* sim, const Eigen::VectorXd* y) : sim_(sim), y_(y) {
    const int p = sim->structure().num_parameters();
    set_num_residuals(p + 1);
    mutable_parameter_block_sizes()->push_back(p);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const int p = sim_->structure().num_parameters();
    const bool want_jac = jacobians != nullptr && jacobians[0] != nullptr;
    double ssr = 0.0;
    const OeStructure& st = sim_->structure();
    const Eigen::Map<const Eigen::VectorXd> phi(parameters[0], p);
    Eigen::MatrixXd t;
    const Eigen::VectorXd theta = search_to_theta(st, phi, want_jac ? &t : nullptr);
    if (!want_jac) {
      if (!sim_->accumulate(theta.data(), *y_, &ssr, nullptr, nullptr)) return false;
      for (int i = 0; i < p; ++i) residuals[i] = 0.0;
      residuals[p] = std::sqrt(ssr);
      return true;
    }
    Eigen::MatrixXd jtj;
    Eigen::VectorXd jtr;
    if (!sim_->accumulate(theta.data(), *y_, &ssr, &jtj, &jtr)) return false;
    if (uses_sections(st)) {
      jtj = t.transpose() * jtj * t;
      jtr = t.transpose() * jtr;
    }
    Eigen::VectorXd d(p);  // Jacobi scaling
    for (int i = 0; i < p; ++i) d(i) = jtj(i, i) > 0.0 ? 1.0 / std::sqrt(jtj(i, i)) : 1.0;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(d.asDiagonal() * jtj * d.asDiagonal());
    if (eig.info() != Eigen::Success) return false;
    const double floor = std::max(eig.eigenvalues().maxCoeff(), 1e-300) * 1e-14;
    const Eigen::VectorXd lam = eig.eigenvalues().cwiseMax(floor);
    const Eigen::MatrixXd& v = eig.eigenvectors();
    // J~ = Lambda^1/2 V^T D^-1, r~_top = Lambda^-1/2 V^T D J^T r.
    const Eigen::MatrixXd jt = lam.cwiseSqrt().asDiagonal() * v.transpose() * d.cwiseInverse().asDiagonal();
    const Eigen::VectorXd rt = lam.cwiseSqrt().cwiseInverse().asDiagonal() * v.transpose() * (d.asDiagonal() * jtr);
    for (int i = 0; i < p; ++i) residuals[i] = rt(i);
    residuals[p] = std::sqrt(std::max(0.0, ssr - rt.squaredNorm()));
    double* jac = jacobians[0];  // row-major (p + 1) x p
    for (int i = 0; i < p; ++i) {
      for (int j = 0; j < p; ++j) jac[i * p + j] = jt(i, j);
    }
    for (int j = 0; j < p; ++j) jac[p * p + j] = 0.0;
    return true;
  }

 private:
  const OeSimulator* sim_;
  const Eigen::VectorXd* y_;
};

}  // namespace

Result<OeFitResult> fit_output_error(const OeSimulator& sim, const Eigen::VectorXd& y, const Eigen::VectorXd& theta0,
                                     const OeFitOptions& options) {
  const int p = sim.structure().num_parameters();
  if (theta0.size() != p || !theta0.allFinite()) {
    return fail(ErrorCode::kDidNotConverge, "output-error fit: the start is not finite");
  }
  {
    double ssr = 0.0;
    if (!sim.accumulate(theta0.data(), y, &ssr, nullptr, nullptr)) {
      return fail(ErrorCode::kDidNotConverge, "output-error fit: the start has unstable poles");
    }
  }
  const OeStructure& st = sim.structure();
  auto phi0 = theta_to_search(st, theta0);
  if (!phi0) return fail(ErrorCode::kDidNotConverge, "output-error fit: the start has unstable poles");
  Eigen::VectorXd phi = *phi0;
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  problem.AddResidualBlock(new OutputErrorCost(&sim, &y), nullptr, phi.data());

  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = options.function_tolerance;
  so.gradient_tolerance = options.gradient_tolerance;
  so.parameter_tolerance = options.parameter_tolerance;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (summary.termination_type == ceres::FAILURE || !phi.allFinite()) {
    return fail(ErrorCode::kDidNotConverge, "output-error fit: " + summary.message);
  }

  OeFitResult out;
  const Eigen::VectorXd theta = search_to_theta(st, phi, &out.search_jacobian);
  out.theta = theta;
  out.y_sim = sim.simulate(theta);
  Eigen::VectorXd jtr;
  if (out.y_sim.size() == 0 || !sim.accumulate(theta.data(), y, &out.ssr, &out.jtj, &jtr)) {
    return fail(ErrorCode::kDidNotConverge, "output-error fit: the result is not stable");
  }
  out.cost = 0.5 * out.ssr;
  out.jtj_search = out.search_jacobian.transpose() * out.jtj * out.search_jacobian;
  out.iterations = static_cast<int>(summary.iterations.size()) - 1;
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  return out;
}

Result<OeFitResult> fit_output_error(const Dataset& data, const OeStructure& structure, const Eigen::VectorXd& theta0,
                                     const OeFitOptions& options) {
  const OeSimulator sim(structure, data.u, data.sample_time_s);
  return fit_output_error(sim, data.y, theta0, options);
}

}  // namespace sea::identify
