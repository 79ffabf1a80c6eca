// sea-identify --friction on real measured logs with friction (issue 20): a geared DC motor and a geared pendulum
// joint. The UNDCMotor's closed-loop angle records in data/real (MIT), read as voltage u -> angle y
// (`--closed-loop no`: the plant's own input, not the loop), are compared with the source's own friction
// reference, its static gain curve
// (data/real/dc_motor_static_gain.csv: speed 0 for |u| <= 0.315 V, moving at 0.334 V). data/real/README.md,
// "Friction", has the figures and why only the profile record agrees.
//
// The reference as a Coulomb + viscous model: the least-squares line speed = K (|u| - F_c) through the static
// curve's moving points up to the profile record's top speed (543 deg/s: |u| 0.334 ... 1.021 V, 40 points, both
// signs) gives K = 690.3 +- 29.4 deg/s/V and F_c = 0.158 +- 0.022 V (1 sigma of the line fit). The curve is not a
// line (its slope falls from 2000 deg/s/V at the dead zone to 20 at 5 V), so the level read from it depends on
// the speed range; the tolerances below are two combined sigmas (the fit's and the line's) for F_c and 10 % for K.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "sea/io/model_json.hpp"
#include "sea_run_support.hpp"
#include "support/process.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path kData = SEA_SOURCE_DIR "/data/real";

// The static curve's line fit (see the header comment).
constexpr double kRefCoulombV = 0.158;
constexpr double kRefCoulombStdV = 0.022;
constexpr double kRefSpeedGainDegPerSPerV = 690.3;

// The records start at rest (angle 0, voltage 0) and the motor has no spring: levels and initial state are not
// estimated, the delay is 0 (the published model has none).
const std::string kMotorArgs = " --closed-loop no --poles 2 --zeros 0 --offset none --initial-state zero --delay 0";

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

class SeaIdentifyRealFriction : public sea::run_test::ToolInScratchDir {
 protected:
  SeaIdentifyRealFriction() : ToolInScratchDir("sea-identify") {}
  void SetUp() override {
    if (!fs::exists(kData / "dc_motor_profile_closed.csv")) GTEST_SKIP() << "data/real not there";
    ToolInScratchDir::SetUp();
  }
};

TEST_F(SeaIdentifyRealFriction, TheProfileRecordsCoulombLevelAndSpeedGainAgreeWithThePublishedStaticCurve) {
  const auto r = run("'" + (kData / "dc_motor_profile_closed.csv").string() + "'" + kMotorArgs +
                     " --friction coulomb -o '" + path("model.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto m = sea::io::read_model(path("model.json"));
  ASSERT_TRUE(m) << m.error().message;
  ASSERT_TRUE(m->friction) << r.out;
  ASSERT_EQ(m->num.size(), 1U) << r.out;
  ASSERT_EQ(m->den.size(), 3U) << r.out;
  const double b0 = m->num[0], a1 = m->den[1], a0 = m->den[2];
  const double fc = m->friction->law.coulomb_positive, fc_std = m->friction->law_std.coulomb_positive;
  ASSERT_GT(fc_std, 0.0) << r.out;
  EXPECT_LT(std::abs(fc - kRefCoulombV), 2.0 * std::hypot(fc_std, kRefCoulombStdV)) << r.out;
  EXPECT_NEAR(b0 / a1, kRefSpeedGainDegPerSPerV, 0.10 * kRefSpeedGainDegPerSPerV) << r.out;
  // No spring found: over the record's 540 deg the fitted spring term a0/b0 y stays far below the friction.
  EXPECT_LT(std::abs(a0 / b0) * 540.0, 0.01 * fc) << r.out;
}

TEST_F(SeaIdentifyRealFriction, AutoChoosesFrictionOnTheStairsRecordWhereTheMotorSticks) {
  // The motor stands still between the steps with up to 0.71 V applied. Its Coulomb level (0.42 +- 0.03 V) is not
  // asserted: it disagrees with the static curve (README, "Friction").
  const auto r = run("'" + (kData / "dc_motor_stairs_closed.csv").string() + "'" + kMotorArgs + " -o '" +
                     path("model.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "friction:    coulomb: a Coulomb friction model lowers BIC")) << r.out;
  auto m = sea::io::read_model(path("model.json"));
  ASSERT_TRUE(m) << m.error().message;
  ASSERT_TRUE(m->friction) << r.out;
  EXPECT_EQ(m->friction->model, "coulomb");
  EXPECT_GT(m->friction->law.coulomb_positive, 0.0);
}

// A motor has no spring: with `--integrators 1` the friction model is b0 / (s (s + a1)) with a0 = 0 exactly, stuck
// while |u| <= F_c. On the stairs record the linear integrator fit loses its damping (a1 -> 0: stops mimicked as a
// pure double integrator) and the friction fit starts from a grid instead (friction_fit.cpp).
const std::string kIntegratorArgs = kMotorArgs + " --integrators 1";

TEST_F(SeaIdentifyRealFriction, WithItsIntegratorTheStairsRecordGivesThePublishedSpeedGainAndFriction) {
  // Speed gain 713 against the curve's 690.3 +- 29.4 (+3.3 %); F_c 0.567 +- 0.011 V is not asserted: it lies above
  // the curve's breakaway (0.315-0.334 V), as the record holds still at up to 0.71 V (README, "Friction").
  const auto r = run("'" + (kData / "dc_motor_stairs_closed.csv").string() + "'" + kIntegratorArgs + " -o '" +
                     path("model.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "friction:    coulomb: a Coulomb friction model lowers BIC")) << r.out;
  EXPECT_TRUE(contains(r.out, "stuck while |u| <= F_c")) << r.out;
  auto m = sea::io::read_model(path("model.json"));
  ASSERT_TRUE(m) << m.error().message;
  ASSERT_TRUE(m->friction) << r.out;
  ASSERT_EQ(m->den.size(), 3U) << r.out;
  EXPECT_EQ(m->den[2], 0.0);  // the pole at the origin, exactly
  EXPECT_NEAR(m->num[0] / m->den[1], kRefSpeedGainDegPerSPerV, 0.10 * kRefSpeedGainDegPerSPerV) << r.out;
  EXPECT_GT(m->friction->law.coulomb_positive, 0.0);
  EXPECT_GT(m->metrics.fit_percent, 90.0) << r.out;  // 79.85 % with the spring model's a0 free
}

TEST_F(SeaIdentifyRealFriction, WithItsIntegratorTheProfileRecordsFrictionStaysBelowTheStaticBreakaway) {
  // --friction coulomb takes F_c+ != F_c- here (BIC; 0.205 +- 0.013 and 0.226 +- 0.012 V, speed gain 825, +19.5 %:
  // not within the curve's line, which is symmetric); its symmetric model is (friction_integrator_test.cpp). What
  // holds for the tool: both levels above zero and below the breakaway the static curve shows (0.315 V), no spring.
  const auto r = run("'" + (kData / "dc_motor_profile_closed.csv").string() + "'" + kIntegratorArgs +
                     " --friction coulomb -o '" + path("model.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto m = sea::io::read_model(path("model.json"));
  ASSERT_TRUE(m) << m.error().message;
  ASSERT_TRUE(m->friction) << r.out;
  ASSERT_EQ(m->den.size(), 3U) << r.out;
  EXPECT_EQ(m->den[2], 0.0);
  for (double fc : {m->friction->law.coulomb_positive, m->friction->law.coulomb_negative}) {
    EXPECT_GT(fc, 0.05) << r.out;
    EXPECT_LT(fc, 0.315) << r.out;
  }
  EXPECT_GT(m->metrics.fit_percent, 97.0) << r.out;  // 94.65 % with the spring model's a0 free
}

TEST_F(SeaIdentifyRealFriction, TheSymmetricFrictionFlagGivesTheStaticCurvesLevelAndSpeedGainWithItsIntegrator) {
  // The static curve is symmetric (its line per sign: F_c 0.155 / 0.160 V, K 690.4 / 690.3), so a user who has it
  // says so: `--friction-symmetry symmetric` with the friction left to `auto`. The tool then chooses a Coulomb model
  // itself (BIC), keeps Coulomb over Stribeck, and finds F_c 0.135 +- 0.012 V and speed gain 716 deg/s/V.
  const auto r = run("'" + (kData / "dc_motor_profile_closed.csv").string() + "'" + kIntegratorArgs +
                     " --friction-symmetry symmetric -o '" + path("model.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "friction:    coulomb: a Coulomb friction model lowers BIC")) << r.out;
  EXPECT_TRUE(contains(r.out, "symmetric (--friction-symmetry symmetric)")) << r.out;
  auto m = sea::io::read_model(path("model.json"));
  ASSERT_TRUE(m) << m.error().message;
  ASSERT_TRUE(m->friction) << r.out;
  ASSERT_EQ(m->den.size(), 3U) << r.out;
  EXPECT_EQ(m->den[2], 0.0);
  const auto& law = m->friction->law;
  EXPECT_EQ(law.coulomb_positive, law.coulomb_negative);
  const double fc_std = m->friction->law_std.coulomb_positive;
  ASSERT_GT(fc_std, 0.0) << r.out;
  EXPECT_LT(std::abs(law.coulomb_positive - kRefCoulombV), std::hypot(fc_std, kRefCoulombStdV)) << r.out;
  EXPECT_NEAR(m->num[0] / m->den[1], kRefSpeedGainDegPerSPerV, 0.10 * kRefSpeedGainDegPerSPerV) << r.out;
}

TEST_F(SeaIdentifyRealFriction, ASymmetryWithoutFrictionIsAUsageError) {
  const auto r = run("'" + (kData / "dc_motor_profile_closed.csv").string() + "'" + kIntegratorArgs +
                     " --friction none --friction-symmetry symmetric");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "--friction-symmetry symmetric: there is no friction to shape with --friction none"))
      << r.err;
}

// The DFKI torque-limited simple pendulum (BSD 3-Clause): a geared joint (T-Motor AK80-6, 6:1) swung up under PD
// control, with the source's own identification of that record (J, m_cx, F_v, F_c, offset; no uncertainty
// stated). The shipped u is the torque less the published gravity term, so the plant u -> q is J q'' + F_v q' +
// friction = u - offset: b0 = 1/J, a0 = 0. What holds is the inertia; the friction does not (README, "Friction").
TEST_F(SeaIdentifyRealFriction, ThePendulumsInertiaAgreesWithThePublishedIdentificationAndFrictionIsChosen) {
  constexpr double kRefInertiaKgM2 = 0.06259;
  const auto r =
      run("'" + (kData / "pendulum_swingup_pd.csv").string() +
          "' --input-col u --output-col q --time-tol 0.15 --poles 2 --zeros 0 -o '" + path("model.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "friction:    coulomb: a Coulomb friction model lowers BIC")) << r.out;
  auto m = sea::io::read_model(path("model.json"));
  ASSERT_TRUE(m) << m.error().message;
  ASSERT_TRUE(m->friction) << r.out;
  ASSERT_EQ(m->num.size(), 1U) << r.out;
  double b0_std = 0.0;
  for (const auto& p : m->parameters) {
    if (p.name == "b0") b0_std = p.std;
  }
  ASSERT_GT(b0_std, 0.0) << r.out;
  EXPECT_LT(std::abs(m->num[0] - 1.0 / kRefInertiaKgM2), 2.0 * b0_std) << r.out;
  EXPECT_GT(m->friction->law.coulomb_positive, 0.0);
}

}  // namespace
