// configs/design.json's reader (moved into io from sea-design): the shipped file is the paper's design, every
// key reads into its option, and bad keys or values are one-line errors naming the dotted key.
#include "sea/io/design_config_json.hpp"

#include <gtest/gtest.h>

#include <complex>
#include <string>

#include "sea/design/design.hpp"
#include "support/paper.hpp"

namespace paper = sea::test::paper;

namespace sea::io {
namespace {

std::string error_of(const std::string& text) {
  const auto c = parse_design_config(text, "d.json");
  return c ? std::string() : c.error().message;
}

TEST(DesignConfigJson, TheShippedConfigIsThePapersDesign) {
  const auto c = read_design_config("configs/design.json");
  ASSERT_TRUE(c) << c.error().message;
  const DesignConfig d = default_design_config();
  const design::DesignOptions& o = c->options;
  ASSERT_EQ(o.poles.size(), 2u);
  EXPECT_EQ(o.poles[0], std::complex<double>(-4.0, 0.0));
  EXPECT_EQ(o.poles[1], std::complex<double>(-5.0, 0.0));
  EXPECT_EQ(o.sample_rate_hz, 1000.0);
  EXPECT_EQ(o.estimator, device::Estimator::kObserver);
  EXPECT_EQ(o.switching, device::Switching::kSign);
  EXPECT_EQ(o.dmax_policy, device::DmaxPolicy::kDobRatio);
  EXPECT_DOUBLE_EQ(o.dob_ratio, 0.15);
  EXPECT_DOUBLE_EQ(o.q_cutoff_hz, 5.0);
  EXPECT_EQ(o.u_max, d.options.u_max);
  EXPECT_EQ(o.y_max, d.options.y_max);
  ASSERT_FALSE(c->scenarios.empty());
  EXPECT_EQ(c->watchdog_ms, 100);
}

TEST(DesignConfigJson, TheRecommendedConfigParsesAndDesignsThePapersPlant) {
  const auto c = read_design_config("configs/design-recommended.json");
  ASSERT_TRUE(c) << c.error().message;
  const design::DesignOptions& o = c->options;
  // What it changes against the paper's design: the Kalman ESO with the jump detector instead of the DOB, ISMC
  // with the saturation law and a fixed D of 60.
  EXPECT_EQ(o.estimator, device::Estimator::kKalmanEso);
  EXPECT_FALSE(o.dob);
  EXPECT_TRUE(o.glr);
  EXPECT_DOUBLE_EQ(o.eso_intensity, 10.0);
  EXPECT_EQ(o.switching, device::Switching::kSaturation);
  EXPECT_EQ(o.dmax_policy, device::DmaxPolicy::kFixed);
  EXPECT_DOUBLE_EQ(o.d_max, 60.0);
  // The rest is the paper's.
  const auto paper = read_design_config("configs/design.json");
  ASSERT_TRUE(paper) << paper.error().message;
  EXPECT_EQ(o.poles, paper->options.poles);
  EXPECT_EQ(o.sample_rate_hz, paper->options.sample_rate_hz);
  EXPECT_DOUBLE_EQ(o.dob_ratio, paper->options.dob_ratio);
  EXPECT_EQ(c->scenarios.size(), paper->scenarios.size());
  lti::TransferFunction g;
  g.num = Eigen::VectorXd::Constant(1, paper::kB0);
  g.den = Eigen::Vector3d(1.0, paper::kA1, paper::kA0);
  // The ESO needs the sensor noise: the virtual SEA's identified noise_std.
  design::DesignOptions with_noise = o;
  with_noise.noise_std = 0.00245;
  const auto d = design::design_controller(g, with_noise);
  ASSERT_TRUE(d) << d.error().message;
  EXPECT_EQ(d->params.estimator, device::Estimator::kKalmanEso);
  EXPECT_FALSE(d->params.dob_enabled);
  EXPECT_EQ(d->params.switching, device::Switching::kSaturation);
  EXPECT_FLOAT_EQ(d->params.d_max, 60.0f);
  EXPECT_FALSE(design::design_controller(g, o)) << "no noise figure: the ESO cannot be designed";
}

TEST(DesignConfigJson, AnEmptyObjectIsTheDefaults) {
  const auto c = parse_design_config("{}", "d.json");
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->scenarios.size(), default_design_config().scenarios.size());
  EXPECT_TRUE(c->options.poles.empty());
  EXPECT_FALSE(c->options.q_auto);
}

TEST(DesignConfigJson, ReadsComplexPolesAutoCutoffScenariosAndEnums) {
  const auto c = parse_design_config(R"({
    "nominal": {"poles_rad_s": [[-3, 2], [-3, -2]]},
    "estimator": {"kind": "derivative"},
    "ismc": {"switching": "implicit"},
    "d_max": {"policy": "fixed", "fixed_u": 250},
    "dob": {"q_cutoff_hz": "auto", "q_order": 2.0},
    "robustness": {"extra_mode_hz": 80},
    "limits": {"watchdog_ms": 250},
    "scenarios": [{"name": "sine", "measurement": "y", "seed": 7,
                   "disturbance": {"kind": "sine", "amplitude": 50, "frequency_hz": 2},
                   "reference": {"amplitude_y": 1, "start_s": 0.5}}],
    "prediction": {"perturbed_plants": false},
    "tune": {"q_max_hz": 20}})",
                                     "d.json");
  ASSERT_TRUE(c) << c.error().message;
  const design::DesignOptions& o = c->options;
  ASSERT_EQ(o.poles.size(), 2u);
  EXPECT_EQ(o.poles[0], std::complex<double>(-3.0, 2.0));
  EXPECT_EQ(o.estimator, device::Estimator::kFilteredDerivative);
  EXPECT_EQ(o.switching, device::Switching::kImplicit);
  EXPECT_EQ(o.dmax_policy, device::DmaxPolicy::kFixed);
  EXPECT_EQ(o.d_max, 250.0);
  EXPECT_TRUE(o.q_auto);
  EXPECT_EQ(o.q_order, 2);
  EXPECT_EQ(o.extra_dynamics.den.size(), 3);
  EXPECT_EQ(c->watchdog_ms, 250);
  ASSERT_EQ(c->scenarios.size(), 1u);
  const design::Scenario& s = c->scenarios[0];
  EXPECT_EQ(s.name, "sine");
  EXPECT_FALSE(s.full_state);
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.disturbance.kind, plant::DisturbanceKind::kSine);
  EXPECT_EQ(s.disturbance.frequency_hz, 2.0);
  EXPECT_EQ(s.reference_start_s, 0.5);
  EXPECT_FALSE(c->perturbed_plants);
  EXPECT_EQ(c->tune.q_max_hz, 20.0);
}

TEST(DesignConfigJson, ErrorsNameTheDottedKeyAndWhatWasExpected) {
  EXPECT_EQ(error_of(R"({"dob": {"q_cutof_hz": 5}})"),
            "d.json: key 'dob.q_cutof_hz': unknown key (expected one of: enabled, q_cutoff_hz, q_order, force, "
            "auto_min_cutoff_hz)");
  EXPECT_EQ(error_of(R"({"dob": {"q_order": 7}})"), "d.json: key 'dob.q_order': expected an integer 0..4, got 7");
  EXPECT_EQ(error_of(R"({"dob": {"q_cutoff_hz": "fast"}})"),
            "d.json: key 'dob.q_cutoff_hz': expected \"auto\" or a number >= 1e-06, got \"fast\"");
  EXPECT_EQ(error_of(R"({"nominal": {"poles_rad_s": [-4, [1]]}})"),
            "d.json: key 'nominal.poles_rad_s[1]': expected a number or [re, im], got [1]");
  EXPECT_EQ(error_of(R"({"ismc": {"switching": "tanh"}})"),
            "d.json: key 'ismc.switching': expected \"sign\", \"saturation\" or \"implicit\", got \"tanh\"");
  EXPECT_EQ(error_of(R"({"scenarios": []})"),
            "d.json: key 'scenarios': expected a non-empty array of scenarios, got []");
  EXPECT_EQ(error_of(R"({"scenarios": [{"duration_s": 0}]})"),
            "d.json: key 'scenarios[0].duration_s': expected a number in [0.01, 3600], got 0");
  EXPECT_EQ(error_of(R"({"scenarios": [{}, {"disturbance": {"kind": "step", "hold": 1}}]})")
                .rfind("d.json: key 'scenarios[1].disturbance.hold': unknown key", 0),
            0u);
  EXPECT_EQ(error_of(R"({"format": "sea-sim"})"), "d.json: key 'format': expected \"sea-design\", got \"sea-sim\"");
  EXPECT_EQ(error_of("[]"), "d.json: expected a JSON object {...} at the top level");
}

TEST(DesignConfigJson, TheTunesEsoBoxIsReadFromItsKeysAndDefaultsToTuneOptions) {
  const auto d = parse_design_config("{}", "d.json");
  ASSERT_TRUE(d) << d.error().message;
  const design::TuneOptions defaults;
  EXPECT_EQ(d->tune.eso_intensity_min, defaults.eso_intensity_min);
  EXPECT_EQ(d->tune.eso_intensity_max, defaults.eso_intensity_max);
  EXPECT_EQ(d->tune.eso_d_min, defaults.eso_d_min);
  EXPECT_EQ(d->tune.eso_d_max, defaults.eso_d_max);
  const auto c = parse_design_config(
      R"({"tune": {"eso_intensity_min": 2, "eso_intensity_max": 50, "eso_dmax_min_u": 40, "eso_dmax_max_u": 90}})",
      "d.json");
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->tune.eso_intensity_min, 2.0);
  EXPECT_EQ(c->tune.eso_intensity_max, 50.0);
  EXPECT_EQ(c->tune.eso_d_min, 40.0);
  EXPECT_EQ(c->tune.eso_d_max, 90.0);
  // One edge alone moves within the other's default.
  const auto lo = parse_design_config(R"({"tune": {"eso_dmax_min_u": 100}})", "d.json");
  ASSERT_TRUE(lo) << lo.error().message;
  EXPECT_EQ(lo->tune.eso_d_min, 100.0);
  EXPECT_EQ(lo->tune.eso_d_max, defaults.eso_d_max);
}

TEST(DesignConfigJson, ABadEsoBoundIsAnErrorNamingItsKey) {
  EXPECT_EQ(error_of(R"({"tune": {"eso_intensity_min": 0}})"),
            "d.json: key 'tune.eso_intensity_min': expected a number in [1e-12, 1e+15], got 0");
  EXPECT_EQ(error_of(R"({"tune": {"eso_dmax_max_u": -5}})"),
            "d.json: key 'tune.eso_dmax_max_u': expected a number >= 0, got -5");
  EXPECT_EQ(error_of(R"({"tune": {"eso_intensity_max": "big"}})"),
            "d.json: key 'tune.eso_intensity_max': expected a number in [1e-12, 1e+15], got \"big\"");
  EXPECT_EQ(error_of(R"({"tune": {"eso_intensity_min": 100, "eso_intensity_max": 10}})"),
            "d.json: key 'tune.eso_intensity_max': expected a number above tune.eso_intensity_min = 100, got 10");
  EXPECT_EQ(error_of(R"({"tune": {"eso_dmax_min_u": 80, "eso_dmax_max_u": 80}})"),
            "d.json: key 'tune.eso_dmax_max_u': expected a number above tune.eso_dmax_min_u = 80, got 80");
  EXPECT_EQ(error_of(R"({"tune": {"eso_dmax_min_u": 300}})"),
            "d.json: key 'tune.eso_dmax_min_u': expected a number below tune.eso_dmax_max_u = 250 (its default), got "
            "300");
  EXPECT_EQ(
      error_of(R"({"tune": {"eso_intensity_mni": 1}})").rfind("d.json: key 'tune.eso_intensity_mni': unknown key", 0),
      0u);
}

TEST(DesignConfigJson, ReadsTheFrictionCompensationSwitchByName) {
  EXPECT_EQ(default_design_config().options.friction_compensation, design::FrictionCompensation::kAuto);
  auto c = parse_design_config(R"({"friction_compensation": "off"})", "d.json");
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->options.friction_compensation, design::FrictionCompensation::kOff);
  EXPECT_EQ(error_of(R"({"friction_compensation": "yes"})"),
            "d.json: key 'friction_compensation': expected \"auto\", \"on\" or \"off\", got \"yes\"");
}

TEST(DesignConfigJson, BadTextAndMissingFilesAreTheirOwnErrors) {
  const auto huge = parse_design_config(R"({"dob": {"q_cutoff_hz": 1e99999}})", "d.json");
  ASSERT_FALSE(huge);
  EXPECT_EQ(huge.error().code, ErrorCode::kParse);
  EXPECT_EQ(huge.error().message.rfind("d.json: not valid JSON", 0), 0u) << huge.error().message;
  const auto missing = read_design_config("/nonexistent/design.json");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ErrorCode::kFileNotFound);
}

TEST(DesignConfigJson, AVeryDeeplyNestedValueIsAnErrorNotACrash) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  const std::string e = error_of("{\"tune\": {\"q_min_hz\": " + deep + "}}");
  EXPECT_EQ(e.rfind("d.json: key 'tune.q_min_hz': expected a number", 0), 0u) << e.substr(0, 200);
}

}  // namespace
}  // namespace sea::io
