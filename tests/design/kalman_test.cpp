// The Kalman ESO's design: the doubling DARE solver against the Riccati equation and scalar closed forms, the
// gain and innovation variance it gives, the jump detector's threshold against its formula, and the ESO wired
// into design_controller() and the comparison table.
#include "sea/design/kalman.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "design_test_support.hpp"
#include "sea/design/design.hpp"
#include "sea/lti/discretize.hpp"

namespace sea::design {
namespace {

Eigen::MatrixXd m1(double v) { return Eigen::MatrixXd::Constant(1, 1, v); }

TEST(KalmanDare, ScalarRandomWalkMatchesItsClosedForm) {
  // x+ = x + w, y = x + v: P = (q + sqrt(q^2 + 4 q r)) / 2 (prior), K = P / (P + r).
  for (const double q : {1e-6, 1e-2, 3.0}) {
    const double r = 0.04;
    auto s = solve_filter_dare(m1(1.0), m1(1.0), m1(q), m1(r));
    ASSERT_TRUE(s) << s.error().message;
    const double want = 0.5 * (q + std::sqrt(q * q + 4.0 * q * r));
    EXPECT_NEAR(s->p(0, 0), want, 1e-12 * want) << q;
  }
}

TEST(KalmanDare, ScalarStableModeMatchesItsClosedForm) {
  // x+ = a x + w: P^2 + (r (1 - a^2) - q) P - q r = 0, the positive root.
  const double a = 0.9;
  const double q = 0.5;
  const double r = 2.0;
  auto s = solve_filter_dare(m1(a), m1(1.0), m1(q), m1(r));
  ASSERT_TRUE(s);
  const double b = r * (1.0 - a * a) - q;
  const double want = 0.5 * (-b + std::sqrt(b * b + 4.0 * q * r));
  EXPECT_NEAR(s->p(0, 0), want, 1e-12 * want);
}

TEST(KalmanEsoDesign, ThePapersAugmentedModelSatisfiesTheRiccatiEquationAndIsStable) {
  const lti::TransferFunction g = testing::paper_plant();
  auto d = design_controller(g, DesignOptions{});
  ASSERT_TRUE(d);
  const double r = 0.002 * 0.002 + std::pow(20.0 / 4096.0, 2) / 12.0;
  for (const double q : {1e1, 1e3, 1e5}) {
    auto e = kalman_eso(d->plant_d, r, q);
    ASSERT_TRUE(e) << e.error().message;
    Eigen::MatrixXd qa = Eigen::MatrixXd::Zero(3, 3);
    qa(2, 2) = q * 1e-3;
    EXPECT_LE(filter_dare_residual(e->a_aug, e->c_aug, qa, m1(r), e->p), 1e-9) << q;
    EXPECT_LE((e->p - e->p.transpose()).norm(), 1e-12 * e->p.norm());
    // The gain is P c' / S and S = c P c' + R.
    EXPECT_NEAR(e->innovation_var, (e->c_aug * e->p * e->c_aug.transpose())(0, 0) + r, 1e-18);
    const Eigen::VectorXd l = e->p * e->c_aug.transpose() / e->innovation_var;
    EXPECT_LE((e->l - l).norm(), 1e-12 * l.norm());
    for (Eigen::Index i = 0; i < e->error_eigs.size(); ++i) EXPECT_LT(std::abs(e->error_eigs(i)), 1.0) << q;
    EXPECT_GT(e->l(2), 0.0);  // d is corrected in the direction of the innovation (c b_d > 0)
  }
  // A faster disturbance model corrects d harder.
  EXPECT_GT(kalman_eso(d->plant_d, r, 1e5)->l(2), kalman_eso(d->plant_d, r, 1e3)->l(2));
}

TEST(KalmanDare, RefusesWhatHasNoStabilizingSolution) {
  EXPECT_FALSE(solve_filter_dare(m1(1.0), m1(1.0), m1(1.0), m1(0.0)));   // R not > 0
  EXPECT_FALSE(solve_filter_dare(m1(1.01), m1(0.0), m1(1.0), m1(1.0)));  // unstable and unobserved
  auto d = design_controller(testing::paper_plant(), DesignOptions{});
  ASSERT_TRUE(d);
  EXPECT_FALSE(kalman_eso(d->plant_d, 0.0, 1e3));
  EXPECT_FALSE(kalman_eso(d->plant_d, 1e-6, -1.0));
}

TEST(KalmanEsoDesign, RefusesADisturbanceThatDoesNotShowInY) {
  // (s + z) / (s^2 + 3 s + 2) at 1 kHz: its DC gain is z / 2, so a constant d hides from y as z -> 0. Below 1e-9 of
  // the plant's scale the ESO is refused by name (the doubling failed or converged by chance there); a zero at
  // -1e-3 rad/s is slow but detectable.
  const auto plant = [](double z) {
    lti::TransferFunction g;
    g.num = Eigen::Vector2d(1.0, z);
    g.den = Eigen::Vector3d(1.0, 3.0, 2.0);
    return lti::c2d_zoh(g, 1e-3);
  };
  const double r = 0.002 * 0.002;
  for (const double z : {0.0, 1e-14, 1e-11, 1e-10}) {
    auto e = kalman_eso(plant(z), r, 10.0);
    ASSERT_FALSE(e) << z;
    EXPECT_EQ(e.error().code, ErrorCode::kInvalidModel);
    EXPECT_EQ(e.error().message.rfind("the input disturbance is not detectable from y (the plant's DC gain is ", 0), 0u)
        << e.error().message;
  }
  auto slow = kalman_eso(plant(1e-3), r, 10.0);
  ASSERT_TRUE(slow) << slow.error().message;
  for (Eigen::Index i = 0; i < slow->error_eigs.size(); ++i) EXPECT_LT(std::abs(slow->error_eigs(i)), 1.0);
}

TEST(GlrThreshold, GivesTheRequestedFalseAlarmRateUnderTheUnionBound) {
  EXPECT_NEAR(chi2_1_tail(3.841458820694124), 0.05, 1e-12);
  EXPECT_NEAR(chi2_1_tail(6.634896601021214), 0.01, 1e-12);
  for (const double per_hour : {0.01, 1.0, 100.0}) {
    const double h = glr_threshold(per_hour, 54, 1000.0);
    EXPECT_NEAR(3600.0 * 1000.0 * 54 * chi2_1_tail(h), per_hour, 1e-9 * per_hour) << per_hour;
  }
  EXPECT_GT(glr_threshold(0.01, 54, 1000.0), glr_threshold(1.0, 54, 1000.0));
  EXPECT_GT(glr_threshold(1.0, 54, 10000.0), glr_threshold(1.0, 54, 1000.0));
}

TEST(KalmanEsoDesign, TheSelectedEsoCarriesItsGainsAndTheDetectorAndValidates) {
  DesignOptions o;
  o.estimator = device::Estimator::kKalmanEso;
  o.dob = false;
  o.noise_std = 0.002;
  o.adc_step = 20.0 / 4096.0;
  o.eso_intensity = 2e3;
  o.switching = device::Switching::kImplicit;
  o.d_floor = 20.0;
  auto d = design_controller(testing::paper_plant(), o);
  ASSERT_TRUE(d) << d.error().message;
  const device::ControllerParams& p = d->params;
  EXPECT_EQ(device::validate(p), device::ParamError::kOk);
  EXPECT_EQ(p.estimator, device::Estimator::kKalmanEso);
  EXPECT_FALSE(p.dob_enabled);
  EXPECT_FLOAT_EQ(p.observer_l[0], static_cast<float>(d->eso.l(0)));
  EXPECT_FLOAT_EQ(p.observer_l[1], static_cast<float>(d->eso.l(1)));
  EXPECT_FLOAT_EQ(p.eso_l_d, static_cast<float>(d->eso.l(2)));
  EXPECT_NEAR(d->eso.measurement_var, 0.002 * 0.002 + std::pow(20.0 / 4096.0, 2) / 12.0, 1e-15);
  EXPECT_TRUE(p.glr_enabled);
  EXPECT_EQ(p.glr_window, 64);
  EXPECT_EQ(p.glr_min_onset, 15);
  // The larger of the false-alarm level (about 36) and the size-precision level 1 / 0.12^2.
  EXPECT_FLOAT_EQ(p.glr_threshold, static_cast<float>(1.0 / (0.12 * 0.12)));
  o.glr_size_precision = 0.5;
  EXPECT_FLOAT_EQ(design_controller(testing::paper_plant(), o)->params.glr_threshold,
                  static_cast<float>(glr_threshold(0.1, 49, 1000.0)));
  EXPECT_FLOAT_EQ(p.glr_innovation_var, static_cast<float>(d->eso.innovation_var));
  // The paper's rows of the table keep their observer and DOB.
  for (const auto& v : comparison_variants()) {
    const device::ControllerParams pv = variant_params(*d, v);
    EXPECT_EQ(device::validate(pv), device::ParamError::kOk) << v.name;
    EXPECT_EQ(pv.estimator == device::Estimator::kKalmanEso, v.eso) << v.name;
  }
}

TEST(KalmanEsoDesign, RefusesTheEsoWithTheDobOrWithoutNoise) {
  DesignOptions o;
  o.estimator = device::Estimator::kKalmanEso;
  o.noise_std = 0.002;
  auto with_dob = design_controller(testing::paper_plant(), o);
  ASSERT_FALSE(with_dob);
  EXPECT_NE(with_dob.error().message.find("dob.enabled"), std::string::npos);
  o.dob = false;
  o.noise_std = 0.0;
  auto no_noise = design_controller(testing::paper_plant(), o);
  ASSERT_FALSE(no_noise);
  EXPECT_NE(no_noise.error().message.find("noise"), std::string::npos);
  o.noise_std = 0.002;
  o.glr_window = 65;
  EXPECT_FALSE(design_controller(testing::paper_plant(), o));
  o.glr_window = 64;
  o.glr_min_onset = 64;
  EXPECT_FALSE(design_controller(testing::paper_plant(), o));
}

}  // namespace
}  // namespace sea::design
