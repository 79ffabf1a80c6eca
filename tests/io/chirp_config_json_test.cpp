#include "sea/io/chirp_config_json.hpp"

#include <gtest/gtest.h>

namespace sea::io {
namespace {

TEST(ChirpConfig, TheShippedConfigEqualsTheBuiltInDefaults) {
  auto cfg = read_chirp_config("configs/chirp.json");
  ASSERT_TRUE(cfg.has_value()) << cfg.error().message;
  const device::ChirpParams d = ChirpConfig::default_chirp();
  EXPECT_EQ(cfg->chirp.f0_hz, d.f0_hz);
  EXPECT_EQ(cfg->chirp.f1_hz, d.f1_hz);
  EXPECT_EQ(cfg->chirp.duration_s, d.duration_s);
  EXPECT_EQ(cfg->chirp.amplitude, d.amplitude);
  EXPECT_EQ(cfg->chirp.sample_rate_hz, d.sample_rate_hz);
  EXPECT_EQ(cfg->chirp.decimate, d.decimate);
  EXPECT_EQ(cfg->baud, 921600u);
  EXPECT_EQ(device::validate(cfg->chirp), device::ChirpError::kOk);
  EXPECT_EQ(cfg->u_unit, "N");
}

TEST(ChirpConfig, AnEmptyObjectIsTheDefaults) {
  auto cfg = parse_chirp_config("{}", "test");
  ASSERT_TRUE(cfg.has_value());
  EXPECT_EQ(cfg->chirp.duration_s, 60.0f);
}

TEST(ChirpConfig, RefusesAnUnknownKeyNamingIt) {
  auto cfg = parse_chirp_config(R"({"chirp": {"f1_hzz": 3}})", "c.json");
  ASSERT_FALSE(cfg.has_value());
  EXPECT_EQ(cfg.error().code, ErrorCode::kInvalid);
  EXPECT_NE(cfg.error().message.find("c.json: key 'chirp.f1_hzz'"), std::string::npos) << cfg.error().message;
}

TEST(ChirpConfig, RefusesAKeyGivenTwice) {
  auto cfg = parse_chirp_config("{\"chirp\": {\"f1_hz\": 3,\n \"f1_hz\": 30}}", "c.json");
  ASSERT_FALSE(cfg.has_value());
  EXPECT_EQ(cfg.error().message,
            "c.json: key 'chirp.f1_hz' appears twice (again at line 2, column 2; a key may be "
            "given once)");
}

TEST(ChirpConfig, RefusesAZeroDecimation) {
  auto cfg = parse_chirp_config(R"({"chirp": {"decimate": 0}})", "c.json");
  ASSERT_FALSE(cfg.has_value());
  EXPECT_NE(cfg.error().message.find("chirp.decimate"), std::string::npos);
}

TEST(ChirpConfig, RefusesTextWhereANumberBelongs) {
  auto cfg = parse_chirp_config(R"({"chirp": {"amplitude": "big"}})", "c.json");
  ASSERT_FALSE(cfg.has_value());
  EXPECT_NE(cfg.error().message.find("chirp.amplitude"), std::string::npos);
}

TEST(ChirpConfig, ReportsBrokenJson) {
  auto cfg = parse_chirp_config("{\"chirp\": ", "c.json");
  ASSERT_FALSE(cfg.has_value());
  EXPECT_EQ(cfg.error().code, ErrorCode::kParse);
}

// Regression (found by tests/fuzz/chirp_config_fuzz): a number too large for a double made nlohmann throw
// out_of_range, which the reader did not catch: sea-chirp aborted instead of exiting 3.
TEST(ChirpConfig, RefusesANumberTooLargeForADouble) {
  auto cfg = parse_chirp_config("{\"chirp\": {\"duration_s\": 1e99999}}", "c.json");
  ASSERT_FALSE(cfg.has_value());
  EXPECT_EQ(cfg.error().code, ErrorCode::kParse);
  EXPECT_EQ(cfg.error().message.rfind("c.json: not valid JSON", 0), 0u) << cfg.error().message;
}

TEST(ChirpConfig, IgnoresDocumentationKeys) {
  auto cfg = parse_chirp_config(R"({"_about": "x", "chirp": {"_doc": {"a": 1}, "f1_hz": 5}})", "c");
  ASSERT_TRUE(cfg.has_value()) << cfg.error().message;
  EXPECT_EQ(cfg->chirp.f1_hz, 5.0f);
}

// Showing a 100000-deep value in the message used nlohmann's recursive dump(), which overflowed the stack.
TEST(ChirpConfig, RefusesAVeryDeeplyNestedValueWithoutCrashing) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  auto cfg = parse_chirp_config("{\"chirp\": {\"f0_hz\": " + deep + "}}", "c.json");
  ASSERT_FALSE(cfg.has_value());
  EXPECT_EQ(cfg.error().message, "c.json: key 'chirp.f0_hz': expected a number, got [[[...]]]");
}

}  // namespace
}  // namespace sea::io
