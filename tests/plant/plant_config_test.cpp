#include "sea/plant/plant_config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "support/paper.hpp"

namespace paper = sea::test::paper;

namespace sea::plant {
namespace {

TEST(PlantConfig, PaperHasThePapersTransferFunctionAndNoNonIdealities) {
  const PlantConfig c = PlantConfig::paper();
  EXPECT_NEAR(c.b0(), paper::kB0, 1e-15);
  EXPECT_NEAR(c.a1(), paper::kA1, 1e-13);
  EXPECT_NEAR(c.a0(), paper::kA0, 1e-13);
  EXPECT_EQ(c.u_max, 0.0);
  EXPECT_FALSE(c.friction.active());
  EXPECT_EQ(c.noise_std, 0.0);
  EXPECT_EQ(c.adc_bits, 0);
  EXPECT_FALSE(c.one_sample_delay);
  EXPECT_EQ(c.fast_mode_hz, 0.0);
  EXPECT_EQ(c.disturbance.kind, DisturbanceKind::kNone);
  EXPECT_TRUE(c.validate());
}

TEST(PlantConfig, FromTransferFunctionGivesPhysicalUnits) {
  // m x'' + b x' + k x = f: m = 1 / b0, so the paper's SEA has a 1.44 kg screw mass.
  const PlantConfig c = PlantConfig::from_transfer_function(2.0, 10.0, 400.0);
  EXPECT_DOUBLE_EQ(c.mass_kg, 0.5);
  EXPECT_DOUBLE_EQ(c.damping_n_s_per_m, 5.0);
  EXPECT_DOUBLE_EQ(c.stiffness_n_per_m, 200.0);
  EXPECT_DOUBLE_EQ(c.input_gain, 1.0);
  EXPECT_DOUBLE_EQ(c.output_gain, 1.0);
}

TEST(PlantConfig, FromTransferFunctionKeepsTheSignOfANegativeGain) {
  const PlantConfig c = PlantConfig::from_transfer_function(-3.0, 4.0, 5.0);
  EXPECT_GT(c.mass_kg, 0.0);
  EXPECT_DOUBLE_EQ(c.b0(), -3.0);
  EXPECT_TRUE(c.validate());
}

TEST(PlantConfig, ValidateNamesTheFirstBadField) {
  PlantConfig c = PlantConfig::paper();
  c.mass_kg = 0.0;
  ASSERT_FALSE(c.validate());
  EXPECT_NE(c.validate().error().message.find("mass_kg"), std::string::npos);

  c = PlantConfig::paper();
  c.noise_std = -1.0;
  ASSERT_FALSE(c.validate());
  EXPECT_NE(c.validate().error().message.find("noise_std"), std::string::npos);

  c = PlantConfig::paper();
  c.adc_bits = 12;
  c.adc_range = 0.0;
  ASSERT_FALSE(c.validate());
  EXPECT_NE(c.validate().error().message.find("adc_range"), std::string::npos);

  c = PlantConfig::paper();
  c.adc_bits = 40;
  ASSERT_FALSE(c.validate());
  EXPECT_NE(c.validate().error().message.find("adc_bits"), std::string::npos);

  c = PlantConfig::paper();
  c.damping_n_s_per_m = std::numeric_limits<double>::quiet_NaN();
  ASSERT_FALSE(c.validate());
  EXPECT_NE(c.validate().error().message.find("damping_n_s_per_m is not a finite"), std::string::npos);

  c = PlantConfig::paper();
  c.disturbance.kind = DisturbanceKind::kSine;
  c.disturbance.frequency_hz = 0.0;
  ASSERT_FALSE(c.validate());
  EXPECT_NE(c.validate().error().message.find("disturbance.frequency_hz"), std::string::npos);

  c = PlantConfig::paper();
  c.fast_mode_hz = 80.0;
  c.fast_mode_damping = 0.0;
  ASSERT_FALSE(c.validate());
  EXPECT_NE(c.validate().error().message.find("fast_mode_damping"), std::string::npos);
}

TEST(PlantConfig, ValidateNamesABadBacklashDampingOrDriftField) {
  auto message = [](const PlantConfig& c) {
    auto r = c.validate();
    return r ? std::string("ok") : r.error().message;
  };
  PlantConfig c = PlantConfig::paper();
  c.backlash_m = -1e-3;
  EXPECT_NE(message(c).find("backlash_m"), std::string::npos) << message(c);
  c = PlantConfig::paper();
  c.damping_negative_n_s_per_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(c).find("damping_negative_n_s_per_m"), std::string::npos) << message(c);
  c = PlantConfig::paper();
  c.drift_std_y_per_sqrt_s = -0.1;
  EXPECT_NE(message(c).find("drift_std_y_per_sqrt_s"), std::string::npos) << message(c);
  c = PlantConfig::paper();
  c.sensor_steps = {{1.0, 0.5}, {-1.0, 0.5}};
  EXPECT_NE(message(c).find("sensor_steps[1].t_s"), std::string::npos) << message(c);
  c.sensor_steps = {{1.0, std::numeric_limits<double>::infinity()}};
  EXPECT_NE(message(c).find("sensor_steps[0].size_y"), std::string::npos) << message(c);
  c.sensor_steps = {{1.0, 0.5}};
  c.backlash_m = 0.01;
  c.damping_negative_n_s_per_m = 3.0;
  c.drift_std_y_per_sqrt_s = 0.01;
  EXPECT_TRUE(c.validate());
  EXPECT_TRUE(c.piecewise());
}

}  // namespace
}  // namespace sea::plant
