#include "sea/io/controller_json.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

#include "sea/design/design.hpp"

namespace sea::io {
namespace {

ControllerDocument paper_document() {
  lti::TransferFunction g;
  g.num = Eigen::VectorXd::Constant(1, 0.6945);
  g.den = Eigen::Vector3d(1.0, 21.57, 49.95);
  auto d = design::design_controller(g, {});
  EXPECT_TRUE(d);
  ControllerDocument doc = make_controller_document(*d);
  doc.tool_version = "test";
  doc.model_file = "model.json";
  doc.model_fnv1a64 = fnv1a64_hex("abc");
  doc.has_prediction = true;
  doc.predicted.duration_s = 6.0;
  doc.predicted.metrics.max_abs_e = 0.3184;
  doc.predicted.metrics.hf_rms_u = 26.9;
  doc.predicted.mean_d_e = 166.0;
  return doc;
}

std::vector<uint8_t> blob(const device::ControllerParams& p) {
  std::vector<uint8_t> b(device::kMaxParamBytes);
  b.resize(device::encode(p, b.data(), b.size()));
  return b;
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("sea_controller_json_" + name)).string();
}

TEST(ControllerJson, RoundTripKeepsTheDeviceParametersBitForBit) {
  const ControllerDocument doc = paper_document();
  auto back = parse_controller(to_json_text(doc), "mem.json");
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(blob(back->params), blob(doc.params));
  EXPECT_EQ(back->design.k, doc.design.k);
  EXPECT_EQ(back->design.switching, "sign");
  EXPECT_EQ(back->design.dmax_policy, "dob-ratio");
  EXPECT_DOUBLE_EQ(back->design.q_cutoff_hz, 5.0);
  EXPECT_EQ(back->model_fnv1a64, doc.model_fnv1a64);
  EXPECT_TRUE(back->has_prediction);
  EXPECT_DOUBLE_EQ(back->predicted.metrics.max_abs_e, 0.3184);
  EXPECT_DOUBLE_EQ(back->predicted.mean_d_e, 166.0);
  EXPECT_DOUBLE_EQ(back->limits.u_max, 1000.0);
  EXPECT_EQ(back->limits.watchdog_ms, 100);
}

TEST(ControllerJson, FnvHashHasTheReferenceValue) {
  // FNV-1a 64 of "a" is af63dc4c8601ec8c (the published test vector).
  EXPECT_EQ(fnv1a64_hex("a"), "af63dc4c8601ec8c");
}

TEST(ControllerJson, WriteIsAtomicAndReadable) {
  const std::string path = temp_path("ok.json");
  ASSERT_TRUE(write_controller(paper_document(), path));
  auto back = read_controller(path);
  ASSERT_TRUE(back) << back.error().message;
  std::filesystem::remove(path);
}

TEST(ControllerJson, RefusesToWriteParametersTheDeviceWouldRefuse) {
  const std::string path = temp_path("bad.json");
  std::filesystem::remove(path);
  ControllerDocument doc = paper_document();
  doc.params.k[0] = 1000.0f;  // destabilizes the loop
  auto r = write_controller(doc, path);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kInvalid);
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(ControllerJson, ErrorsNameTheFileAndTheField) {
  nlohmann::json j = nlohmann::json::parse(to_json_text(paper_document()));
  j["device_params"]["k"][1] = "twelve";
  auto r = parse_controller(j.dump(), "ctl.json");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("ctl.json"), std::string::npos);
  EXPECT_NE(r.error().message.find("device_params.k[1]"), std::string::npos);

  j = nlohmann::json::parse(to_json_text(paper_document()));
  j["device_params"].erase("switching");
  r = parse_controller(j.dump(), "ctl.json");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("device_params.switching"), std::string::npos);

  j = nlohmann::json::parse(to_json_text(paper_document()));
  j["version"] = 2;
  r = parse_controller(j.dump(), "ctl.json");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("'version'"), std::string::npos);
}

TEST(ControllerJson, RefusesAnUnstableSetByName) {
  nlohmann::json j = nlohmann::json::parse(to_json_text(paper_document()));
  j["device_params"]["k"][0] = 1000.0;
  auto r = parse_controller(j.dump(), "ctl.json");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("not stable"), std::string::npos);
}

TEST(ControllerJson, ReportsNotJsonAndMissingFiles) {
  auto r = parse_controller("{ nope", "x.json");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kParse);
  auto m = read_controller("/nonexistent/controller.json");
  ASSERT_FALSE(m);
  EXPECT_EQ(m.error().code, ErrorCode::kFileNotFound);
}

// Regression (found by tests/fuzz/controller_json_fuzz): a number too large for a double aborted sea-run
// (an uncaught nlohmann out_of_range) instead of exit 3.
TEST(ControllerJson, RefusesANumberTooLargeForADouble) {
  auto r =
      parse_controller("{\"format\": \"sea-controller\", \"version\": 1, \"limits\": {\"u_max\": 1e400}}", "x.json");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kParse);
  EXPECT_NE(r.error().message.find("x.json"), std::string::npos) << r.error().message;
}

// Regression (found by tests/fuzz/controller_json_fuzz under UBSan): an out-of-range order (800) was cast to
// the parameter set's byte before the error was returned (undefined behaviour); now only the error.
TEST(ControllerJson, RefusesAnOrderOutOfRangeByName) {
  nlohmann::json j = nlohmann::json::parse(to_json_text(paper_document()));
  for (const double order : {800.0, -1.0, 1e30}) {
    j["device_params"]["order"] = order;
    auto r = parse_controller(j.dump(), "ctl.json");
    ASSERT_FALSE(r) << order;
    EXPECT_NE(r.error().message.find("device_params.order"), std::string::npos) << r.error().message;
  }
}

}  // namespace
}  // namespace sea::io
