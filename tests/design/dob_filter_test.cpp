#include "sea/design/dob_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "design_test_support.hpp"
#include "sea/lti/discretize.hpp"
#include "sea/lti/polynomial.hpp"
#include "sea/lti/realization.hpp"

namespace sea::design {
namespace {

using testing::paper_plant;

TEST(DobFilter, ButterworthQIsThePapersEquation14) {
  const lti::TransferFunction q = butterworth_q(2, 5.0);
  const double wc = 2.0 * std::numbers::pi * 5.0;
  ASSERT_EQ(q.den.size(), 3);
  EXPECT_NEAR(q.den(0), 1.0, 1e-12);
  EXPECT_NEAR(q.den(1), 1.41421356 * wc, 1e-6);
  EXPECT_NEAR(q.den(2), wc * wc, 1e-9);
  EXPECT_NEAR(q.num(0), wc * wc, 1e-9);
  EXPECT_NEAR(std::abs(q.eval({0.0, wc})), std::sqrt(0.5), 1e-9);  // -3 dB at the cutoff
}

TEST(DobFilter, DiscreteDobEstimatesAHeldDisturbanceExactlyOnTheNominalPlant) {
  const double t = 1e-3;
  auto dob = discretize_dob(paper_plant(), 2, 5.0, t);
  ASSERT_TRUE(dob) << dob.error().message;
  // Q_d(1) = 1, and (Q_d / P_d) P_d = Q_d at every frequency: d_e = Q_d d for the sampled nominal plant.
  EXPECT_NEAR(eval_discrete(dob->q_d, 0.0, t).real(), 1.0, 1e-9);
  const lti::TransferFunction pd =
      lti::to_transfer_function(lti::c2d_zoh(lti::controllable_canonical(paper_plant()), t));
  for (double w : {1.0, 30.0, 500.0, 3000.0}) {
    const auto lhs = eval_discrete(dob->q_over_pd, w, t) * eval_discrete(pd, w, t);
    const auto rhs = eval_discrete(dob->q_d, w, t);
    EXPECT_NEAR(std::abs(lhs - rhs), 0.0, 1e-6 * (1.0 + std::abs(rhs))) << "w = " << w;
  }
  // Close to the continuous Q(s) below the cutoff (only the sampling zero differs).
  const lti::TransferFunction q = butterworth_q(2, 5.0);
  for (double w : {1.0, 10.0, 31.4}) {
    EXPECT_NEAR(std::abs(eval_discrete(dob->q_d, w, t)), std::abs(q.eval({0.0, w})), 0.01) << "w = " << w;
  }
}

TEST(DobFilter, NeverInvertsTheSamplingZero) {
  // The poles of Q_d / P_d are Q's poles mapped by exp(pT), not the plant's zeros (the ZOH zero near -1).
  const double t = 1e-3;
  auto dob = discretize_dob(paper_plant(), 2, 5.0, t);
  ASSERT_TRUE(dob);
  const Eigen::VectorXcd poles = lti::poly_roots(dob->q_over_pd.den);
  for (Eigen::Index i = 0; i < poles.size(); ++i) {
    EXPECT_GT(poles(i).real(), 0.9);
    EXPECT_LT(std::abs(poles(i)), 1.0);
  }
  // Q_d is strictly proper (one sample delay at least): d_e uses u up to k-1.
  EXPECT_LT(lti::poly_trim(dob->q_d.num).size(), dob->q_d.den.size());
}

TEST(DobFilter, DeviceSectionsMatchTheTransferFunctions) {
  const double t = 1e-3;
  auto dob = discretize_dob(paper_plant(), 2, 5.0, t);
  ASSERT_TRUE(dob);
  // The sections hold float coefficients (the device's precision). Near DC, Q_d/P_d is the small difference of
  // its numerator coefficients (the plant's poles sit at 0.998 and 0.979), so rounding to float costs ~0.2 % of
  // its gain there; harmless, since near DC the plant's net input u + d is small whenever the DOB works.
  for (double w : {0.5, 31.4, 1000.0}) {
    const std::complex<double> z = std::polar(1.0, w * t);
    const auto qpn = eval_discrete(dob->q_over_pd, w, t);
    EXPECT_NEAR(std::abs(sos_response(dob->q_over_pn, w, t) - qpn), 0.0, 5e-3 * std::abs(qpn));
    const auto zq = z * eval_discrete(dob->q_d, w, t);
    EXPECT_NEAR(std::abs(sos_response(dob->q_u, w, t) - zq), 0.0, 1e-4 * (1e-3 + std::abs(zq)));
  }
}

TEST(DobFilter, FourthOrderFilterSplitsIntoTwoSections) {
  auto dob = discretize_dob(paper_plant(), 4, 10.0, 1e-3);
  ASSERT_TRUE(dob) << dob.error().message;
  EXPECT_EQ(dob->q_u.n_sections, 2);
  EXPECT_EQ(dob->q_over_pn.n_sections, 2);
  for (double w : {1.0, 62.8, 300.0}) {
    const auto ref = eval_discrete(dob->q_over_pd, w, 1e-3);
    EXPECT_NEAR(std::abs(sos_response(dob->q_over_pn, w, 1e-3) - ref), 0.0, 5e-3 * std::abs(ref));
  }
}

TEST(DobFilter, RefusesACutoffAtOrAboveNyquist) {
  auto dob = discretize_dob(paper_plant(), 2, 500.0, 1e-3);
  ASSERT_FALSE(dob);
  EXPECT_EQ(dob.error().code, ErrorCode::kInvalidOption);
}

}  // namespace
}  // namespace sea::design
