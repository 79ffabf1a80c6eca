// The controller's friction compensation feed-forward (controller_params.hpp: coulomb_positive, coulomb_negative,
// friction_band): its shape against the estimated velocity, its sign whatever the sensor's, what the estimators
// are fed, and validate's refusals.
#include <gtest/gtest.h>

#include <cmath>

#include "sea/device/controller.hpp"
#include "support/device_fixtures.hpp"
#include "support/paper.hpp"

namespace sea::device {
namespace {

// The paper's state feedback (no ISMC, no DOB: u = u0 + u_f) with friction 15 (+v) / 10 (-v) and a band of 0.1.
ControllerParams compensated() {
  ControllerParams p = test::paper_state_feedback();
  p.coulomb_positive = 15.0f;
  p.coulomb_negative = 10.0f;
  p.friction_band = 0.1f;
  return p;
}

// One full-state step at x = (0, x2) from a reset at rest: the feed-forward for the velocity v = |c0| x2.
ControllerOutput step_at_velocity(const ControllerParams& p, float v) {
  ControllerState st;
  controller_reset(p, &st, 0.0f, 0.0f);
  const float x[2] = {0.0f, v / std::fabs(p.c[0])};
  return controller_step_full_state(p, &st, 0.0f, 0.0f, x);
}

TEST(FrictionCompensation, CompensatedParametersValidate) { EXPECT_EQ(validate(compensated()), ParamError::kOk); }

TEST(FrictionCompensation, IsZeroInsideTheBandRampsAndIsFullFromTwiceTheBand) {
  const ControllerParams p = compensated();
  struct Case {
    float v, u_f;
  };
  for (const Case c : {Case{0.0f, 0.0f}, Case{0.05f, 0.0f}, Case{-0.1f, 0.0f}, Case{0.15f, 7.5f}, Case{0.2f, 15.0f},
                       Case{3.0f, 15.0f}, Case{-0.15f, -5.0f}, Case{-0.25f, -10.0f}}) {
    const ControllerOutput out = step_at_velocity(p, c.v);
    EXPECT_NEAR(out.u_f, c.u_f, 1e-4f) << "v = " << c.v;
    EXPECT_FLOAT_EQ(out.u, out.u0 + out.u_f) << "v = " << c.v;
  }
}

TEST(FrictionCompensation, IsOffWithBothLevelsZero) {
  ControllerParams p = compensated();
  p.coulomb_positive = 0.0f;
  p.coulomb_negative = 0.0f;
  p.friction_band = 0.0f;
  ASSERT_EQ(validate(p), ParamError::kOk);
  EXPECT_EQ(step_at_velocity(p, 1.0f).u_f, 0.0f);
}

// The velocity is the mass's (y' sign(b0)): a sensor mounted the other way round (c0 < 0) changes y's sign, not
// the state's, so the same state gets the same compensation.
TEST(FrictionCompensation, FollowsTheMassVelocityWhateverTheSensorSign) {
  ControllerParams p = compensated();
  const float u_f = step_at_velocity(p, 0.3f).u_f;
  p.c[0] = -p.c[0];
  EXPECT_FLOAT_EQ(step_at_velocity(p, 0.3f).u_f, u_f);
  EXPECT_FLOAT_EQ(u_f, 15.0f);
}

// The friction the feed-forward cancels is not a disturbance to the observer, the DOB or the ESO: they are fed the
// applied u less u_f, after the step and after the device limited u further.
TEST(FrictionCompensation, TheEstimatorsAreFedTheAppliedInputLessTheFeedforward) {
  ControllerParams p = compensated();
  p.u_max = 20.0f;
  ControllerState st;
  controller_reset(p, &st, 0.0f, 0.0f);
  const float x[2] = {0.0f, 1.0f};  // fast: full compensation, 15
  const ControllerOutput out = controller_step_full_state(p, &st, 0.0f, 0.0f, x);
  ASSERT_FLOAT_EQ(out.u_f, 15.0f);
  EXPECT_FLOAT_EQ(st.u, out.u - 15.0f);
  controller_set_applied(&st, 4.0f);
  EXPECT_FLOAT_EQ(st.u, 4.0f - 15.0f);
}

TEST(FrictionCompensation, SaturatesWithTheRestOfTheCommand) {
  ControllerParams p = compensated();
  p.u_max = 12.0f;
  const ControllerOutput out = step_at_velocity(p, 1.0f);  // u0 = k2 x2 = 12.57 / 0.6945 * 1 ~ 18.1, u_f = 15
  EXPECT_TRUE(out.saturated);
  EXPECT_EQ(out.u, 12.0f);
}

TEST(FrictionCompensation, ValidateRefusesANegativeLevelABandNotPositiveOrAFirstOrderPlant) {
  ControllerParams p = compensated();
  p.coulomb_negative = -1.0f;
  EXPECT_EQ(validate(p), ParamError::kBadGain);
  p = compensated();
  p.coulomb_positive = 0.0f;
  p.friction_band = 0.0f;  // one level still on
  EXPECT_EQ(validate(p), ParamError::kBadGain);
  p = compensated();
  p.friction_band = NAN;
  EXPECT_EQ(validate(p), ParamError::kNonFinite);
  ControllerParams first = test::first_order_controller();
  first.coulomb_positive = 1.0f;
  first.coulomb_negative = 1.0f;
  first.friction_band = 0.1f;
  EXPECT_EQ(validate(first), ParamError::kNotMeasurable);
}

TEST(FrictionCompensation, TheLevelsAndTheBandSurviveTheBlob) {
  const ControllerParams p = compensated();
  uint8_t buf[kMaxParamBytes];
  ASSERT_EQ(encode(p, buf, sizeof buf), kParamBytes);
  ControllerParams q;
  ASSERT_EQ(decode(buf, kParamBytes, &q), ParamError::kOk);
  EXPECT_EQ(q.coulomb_positive, 15.0f);
  EXPECT_EQ(q.coulomb_negative, 10.0f);
  EXPECT_EQ(q.friction_band, 0.1f);
}

}  // namespace
}  // namespace sea::device
