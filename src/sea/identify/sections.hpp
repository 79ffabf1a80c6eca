// The denominator as a product of sections, the coordinates the output-error search runs in. A
// monic A(s) of degree n is written as prod_k (s^2 + c1_k s + c0_k), times (s + c0) when n is odd;
// each section holds one complex pole pair or two real poles, so A is stable exactly when every c
// is positive. The search vector phi is theta with its a block [a_{n-1} .. a_0] replaced by [c1_0,
// c0_0, c1_1, c0_1, .., (c0 of the first-order section)]; b, x0 and the levels stay. Why: at 6-8
// poles the polynomial coefficients are nearly collinear directions of the cost (a root moves by
// 1e-3 of its size when a_0 moves by 1e-12 of its), so a Gauss-Newton step in them is ill-posed
// and J^T J's reciprocal condition falls below what a covariance can be inverted from; each
// section's pair moves its two poles alone. The search uses them from kSectionsFromPoles poles on;
// below, phi = theta: at 3-4 poles the polynomial search reaches the same optima, and in sections an
// over-parametrized structure (a pole-zero pair cancelling on second-order data) wandered longer
// (--orders 1:4 on 60 000 samples: 3.9 s instead of 2.6 s CPU). Results, model.json and the covariance stay polynomial:
// the covariance is computed in phi and mapped by the delta method, cov_theta = T cov_phi T^T with T = d theta / d phi
// (exact for this linearization, and well defined where T is invertible, i.e. no two sections share a pole).
#pragma once

#include <Eigen/Dense>
#include <optional>

#include "sea/identify/oe_model.hpp"

namespace sea::identify {

inline constexpr int kSectionsFromPoles = 5;
inline bool uses_sections(const OeStructure& s) { return s.num_a() >= kSectionsFromPoles; }

// Monic den [1 a_{n-1} .. a_0] from the section coefficients c (n values, the layout above); with
// jacobian != nullptr also d [a_{n-1} .. a_0] / d c (n x n).
Eigen::VectorXd sections_to_den(const Eigen::VectorXd& c, Eigen::MatrixXd* jacobian = nullptr);

// The sections of a monic den with every root in the open left half plane: complex pairs first
// (slowest first), then the real roots paired by size (the slowest alone when n is odd). nullopt
// when a root is not in the open left half plane or not finite.
std::optional<Eigen::VectorXd> den_to_sections(const Eigen::VectorXd& den_monic);

// phi of theta for the structure (nullopt when its den is not stable) and back, with T = d theta
// / d phi (p x p) when t != nullptr.
std::optional<Eigen::VectorXd> theta_to_search(const OeStructure& s, const Eigen::VectorXd& theta);
Eigen::VectorXd search_to_theta(const OeStructure& s, const Eigen::VectorXd& phi, Eigen::MatrixXd* t = nullptr);

// T = d theta / d phi at theta (identity below kSectionsFromPoles or for an unstable den).
Eigen::MatrixXd search_jacobian(const OeStructure& s, const Eigen::VectorXd& theta);

}  // namespace sea::identify
