// The output-error model of the fit and its exact sampled simulation with derivatives.
// OeStructure says what is fitted: n poles, m zeros, an integer input delay d and whether the
// initial state is a parameter. theta = [b_m ... b_0, a_{n-1} ... a_0, (x0_1 ... x0_n)] for G(s) =
// (b_m s^m + ... + b_0) / (s^n + a_{n-1} s^{n-1} + ... + a_0), realized in the controllable
// canonical form of lti::controllable_canonical (A companion with last row -a, B = e_n, C = [b_0
// ... b_m 0 ...]). OeSimulator computes y_sim[k] = C x[k], x[k+1] = Ad x[k] + Bd u[k-d] (u = 0
// before the record) with (Ad, Bd) the EXACT zero-order-hold discretization, and, when asked, the
// exact Jacobian d y_sim / d theta: the sensitivities dx/da_i obey a continuous linear system
// driven by the same held input, so discretizing the state together with its sensitivities by one
// matrix exponential gives the derivative of the sampled simulation itself (not an approximation of
// it). The loop is templated on n (1..8) and keeps everything in fixed-size arrays.
// Levels: with estimate_output_level the model output is y_sim = C x + y_level (the output's level,
// which a log rarely has at exactly zero); with estimate_input_level the system rested at the input
// u_level before the record (u_level, not u[0], is its equilibrium: a log that starts with the
// excitation has no rest period to read it from), so the model is driven by u - u_level. Both enter
// theta after x0: [b, a, (x0), (y_level), (u_level)]. m = n is a direct feedthrough (an
// accelerometer's output, or a force sensor's). Integrators: with integrators = K (0..2) the den is s^K A_rest(s):
// its K lowest coefficients a_{K-1} ... a_0 are fixed at zero and left out of theta, so theta = [b_m ... b_0,
// a_{n-1} ... a_K, (x0: n values), (levels)]; the simulator discretizes the whole companion matrix (singular, which
// the matrix exponential of the augmented system handles exactly) and only A_rest must be stable and within
// Nyquist. With K > 0 an initial state also holds the output's level (the integrator's state is a constant
// output), so a structure with both drops y_level (normalized()). What it is not: no noise model, no MIMO.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "sea/lti/transfer_function.hpp"

namespace sea::identify {

// The highest order the simulator (and so the fit) handles.
inline constexpr int kMaxOrder = 8;

struct OeStructure {
  int poles = 2;
  int zeros = 0;
  int delay_samples = 0;
  bool estimate_initial_state = false;
  bool estimate_output_level = false;
  bool estimate_input_level = false;
  int integrators = 0;  // K poles fixed at s = 0 (0..kMaxIntegrators, < poles)

  int num_b() const { return zeros + 1; }
  int num_a() const { return poles - integrators; }  // the fitted den coefficients (A_rest's)
  int num_x0() const { return estimate_initial_state ? poles : 0; }
  int num_levels() const { return (estimate_output_level ? 1 : 0) + (estimate_input_level ? 1 : 0); }
  // The dynamics' parameters (b and a): the ones a transfer function keeps.
  int num_model() const { return num_b() + num_a(); }
  int num_parameters() const { return num_b() + num_a() + num_x0() + num_levels(); }
  // Index of y_level / u_level in theta (-1 when not estimated).
  int output_level_index() const { return estimate_output_level ? num_model() + num_x0() : -1; }
  int input_level_index() const {
    return estimate_input_level ? num_model() + num_x0() + (estimate_output_level ? 1 : 0) : -1;
  }
};

// The most poles at the origin a structure may fix.
inline constexpr int kMaxIntegrators = 2;

// The structure with y_level dropped when an initial state and an integrator are both estimated (the integrator's
// initial state is the output's constant level: the two would be one direction of J).
OeStructure normalized(OeStructure s);

// Monic A_rest(s) = [1 a_{n-1} ... a_K] of theta, and the whole den s^K A_rest(s) of a rest polynomial.
Eigen::VectorXd rest_den(const OeStructure& s, const Eigen::VectorXd& theta);
Eigen::VectorXd with_integrators(const Eigen::VectorXd& rest, int integrators);

// "b1", "b0", "a1", "a0", "x0_1", "x0_2", "y_level", "u_level" in theta order.
std::vector<std::string> parameter_names(const OeStructure& s);

// The transfer function of theta (den monic [1 a_{n-1} ... a_0], num [b_m ... b_0]).
lti::TransferFunction theta_to_tf(const OeStructure& s, const Eigen::VectorXd& theta);

// theta from a transfer function (normalized to a monic den first; num padded/trimmed to m+1
// coefficients; with integrators the den's K lowest coefficients, zero for a den s^K A_rest, are dropped) and an
// initial state (zeros when x0 is empty and the structure estimates it).
Eigen::VectorXd tf_to_theta(const OeStructure& s, const lti::TransferFunction& g, const Eigen::VectorXd& x0 = {});

// Monic den [1 a_{n-1} ... a_0]: true when every root has a negative real part.
bool is_stable(const Eigen::VectorXd& den_monic);

// The same polynomial with every root in the closed right half plane mirrored to the left
// (real part -> -|real part|, an exact zero root moved to -min_rate_rad_s).
Eigen::VectorXd stabilize(const Eigen::VectorXd& den_monic, double min_rate_rad_s);

// The same polynomial with every root faster than max_rad_s pulled in to that magnitude (its angle
// kept): a start for a simulator, which refuses poles beyond the Nyquist frequency.
Eigen::VectorXd limit_poles(const Eigen::VectorXd& den_monic, double max_rad_s);

// lti::expm_balanced (Osborne's balancing, exact powers of two) above kBalanceAboveOrder: a companion
// matrix at 8 poles and 1e3 rad/s has entries from 1 to 1e24, on which scaling and squaring loses
// accuracy; balanced, its entries are all of the poles' size. `order` is the
// companion's n: up to kBalanceAboveOrder the plain expm is used (accurate there, and the balancing
// cost ~20 % of an --orders 1:4 run, which evaluates thousands of exponentials).
inline constexpr int kBalanceAboveOrder = 4;
Eigen::MatrixXd expm_balanced(const Eigen::MatrixXd& m, int order);

class OeSimulator {
 public:
  // u is NOT copied (a 60 000-sample copy per simulator costs more than a fit): it must outlive the
  // simulator. sample_time_s > 0; 1 <= poles <= kMaxOrder, 0 <= zeros <= poles (asserted).
  OeSimulator(const OeStructure& structure, const Eigen::VectorXd& u, double sample_time_s);
  OeSimulator(const OeStructure&, Eigen::VectorXd&&, double) = delete;  // no temporaries

  // Writes y_sim (N values) and, when jacobian != nullptr, the Jacobian d y_sim / d theta as a
  // ROW-MAJOR N x p array (Ceres' layout). Returns false (outputs unspecified) when theta's den is
  // not stable, has a pole beyond the Nyquist frequency pi / T (the data cannot show one), or a
  // value is not finite: the caller treats that point as infeasible.
  bool simulate(const double* theta, double* y_sim, double* jacobian) const;

  // The same pass without storing anything of size N: ssr = sum (y_sim - y)^2 and, when jtj and jtr
  // are not null, J^T J and J^T r with r = y_sim - y (J = d y_sim / d theta). False as simulate().
  bool accumulate(const double* theta, const Eigen::VectorXd& y, double* ssr, Eigen::MatrixXd* jtj,
                  Eigen::VectorXd* jtr) const;

  // Convenience: y_sim as a vector; empty when simulate() returned false.
  Eigen::VectorXd simulate(const Eigen::VectorXd& theta) const;

  // The states of 1/A(s) (so column j is s^j/A(s) u_delayed, j = 0..n-1) for a stable monic den, N
  // x n. The output of B(s)/A(s) with zero initial state is states * [b_0 ... b_m]: global.cpp's
  // linear step.
  Eigen::MatrixXd basis(const Eigen::VectorXd& den_monic) const;

  // The same without storing the basis: X^T X and X^T y for the first m + 1 columns of basis(den),
  // so the least-squares numerator is b_ascending = (X^T X)^-1 X^T y. False when not finite.
  // With a feedthrough (zeros == poles) the last column is u - a^T x, the derivative by b_n. With
  // estimate_output_level a constant column follows, with estimate_initial_state n columns that
  // span the free response (first row of Ad^k): the solution is [b_asc, (level), (free)].
  bool basis_normal_equations(const Eigen::VectorXd& den_monic, const Eigen::VectorXd& y, Eigen::MatrixXd* xtx,
                              Eigen::VectorXd* xty) const;

  const OeStructure& structure() const { return structure_; }
  Eigen::Index num_samples() const { return u_->size(); }
  double sample_time_s() const { return sample_time_s_; }

 private:
  struct Prepared;  // per-evaluation data (discretization, b, x0), defined in the .cpp
  bool prepare(const double* theta, bool with_jac, Prepared* prep) const;

  OeStructure structure_;
  const Eigen::VectorXd* u_;
  double sample_time_s_;
};

}  // namespace sea::identify
