#include "sea/design/observer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "design_test_support.hpp"
#include "sea/lti/discretize.hpp"
#include "sea/lti/realization.hpp"

namespace sea::design {
namespace {

TEST(Observer, CurrentEstimatorErrorPolesLandWhereAsked) {
  const double t = 1e-3;
  const auto pd = lti::c2d_zoh(lti::controllable_canonical(testing::paper_plant()), t);
  auto l = observer_gain(pd, {{-40.0, 0.0}, {-50.0, 0.0}});
  ASSERT_TRUE(l) << l.error().message;
  const Eigen::MatrixXd err = pd.A - (*l) * pd.C * pd.A;
  Eigen::VectorXcd eig = err.eigenvalues();
  std::vector<double> mags{std::abs(eig(0)), std::abs(eig(1))};
  std::sort(mags.begin(), mags.end());
  EXPECT_NEAR(mags[0], std::exp(-50.0 * t), 1e-9);
  EXPECT_NEAR(mags[1], std::exp(-40.0 * t), 1e-9);
}

TEST(Observer, DefaultPolesAreFasterThanTheLoop) {
  Eigen::VectorXcd p(2);
  p << -4.0, -5.0;
  const auto o = default_observer_poles(p, 10.0);
  EXPECT_DOUBLE_EQ(o[0].real(), -40.0);
  EXPECT_DOUBLE_EQ(o[1].real(), -50.0);
}

TEST(Observer, RefusesTheWrongPoleCount) {
  const auto pd = lti::c2d_zoh(lti::controllable_canonical(testing::paper_plant()), 1e-3);
  EXPECT_FALSE(observer_gain(pd, {{-40.0, 0.0}}));
  EXPECT_FALSE(observer_gain(pd, {{-40.0, 0.0}, {1.0, 0.0}}));
}

TEST(Observer, DerivativePoleFollowsTheCutoff) {
  EXPECT_NEAR(derivative_pole(50.0, 1e-3), std::exp(-2.0 * 3.14159265358979 * 0.05), 1e-12);
}

}  // namespace
}  // namespace sea::design
