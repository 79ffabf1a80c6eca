// Every document io writes comes back as it went: write -> read gives every field of its FieldList (and the
// fields its code writes beside the list) equal, and the writer is canonical: read(written) -> write gives the
// same bytes. The configs (chirp, sim, design) have no writer; their readers are checked against the shipped
// files in their own tests.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <vector>

#include "sea/base/fields.hpp"
#include "sea/design/design.hpp"
#include "sea/io/controller_json.hpp"
#include "sea/io/model_json.hpp"
#include "support/plant_fixtures.hpp"

namespace sea::io {
namespace {

namespace paper = test::paper;

// Every field of the FieldList equal (nested records field by field); a difference names the dotted field.
template <class R>
void expect_fields_equal(const R& a, const R& b, const std::string& prefix = "") {
  base::for_each_field_of<R>([&](auto f) {
    using M = typename decltype(f)::member_type;
    const std::string name = prefix + f.name;
    if constexpr (base::HasFieldList<M>) {
      expect_fields_equal(a.*(f.member), b.*(f.member), name + ".");
    } else {
      EXPECT_EQ(a.*(f.member), b.*(f.member)) << name;
    }
  });
}

// The writer is canonical: `doc` written, read back, equal (by `expect_equal`) and written again gives the
// same bytes. Returns the text.
template <class Doc, class Parse, class Equal>
std::string expect_written_back_the_same(const Doc& doc, Parse parse, Equal expect_equal) {
  const std::string text = to_json_text(doc);
  auto back = parse(text, "written.json");
  EXPECT_TRUE(back) << back.error().message;
  if (!back) return text;
  expect_equal(*back, doc);
  EXPECT_EQ(to_json_text(*back), text);
  return text;
}

// Every field away from its default, so that a field the writer or the reader forgot shows.
ModelDocument full_model() {
  return ModelDocument{.num = {paper::kB0},
                       .den = {1.0, paper::kA1, paper::kA0},
                       .input_delay_s = 0.002,
                       .sample_time_s = 0.001,
                       .parameters = {{"b0", paper::kB0, 0.001}, {"a1", paper::kA1, 0.05}, {"a0", paper::kA0, 0.1}},
                       .covariance = {{1e-6, 2e-6, 3e-6}, {2e-6, 2.5e-3, 1e-4}, {3e-6, 1e-4, 1e-2}},
                       .noise_std = 4e-4,
                       .metrics = {97.25,
                                   1.6e-7,
                                   1.61e-7,
                                   -123456.0,
                                   -123455.9,
                                   -123400.0,
                                   {30, 0.95, 0.0105, 0.004, false, 0.02, true},
                                   "val.csv",
                                   96.0,
                                   2e-7},
                       .data = {"log.csv",
                                60000,
                                {"estimate", 0.1, -0.2, 1.5, 0.01, 0.02},
                                {true, {0.1, -0.3}, "log.csv", "estimated: the log starts moving"}},
                       .method = {"srivc+oe", 7, true},
                       .tool_version = "0.1.0",
                       .friction = std::nullopt};
}

TEST(DocumentRoundTrip, AModelComesBackFieldForFieldAndWritesTheSameBytes) {
  const ModelDocument m = full_model();
  expect_written_back_the_same(m, parse_model, [](const ModelDocument& back, const ModelDocument& want) {
    expect_fields_equal(back, want);
    ASSERT_EQ(back.parameters.size(), want.parameters.size());
    for (std::size_t i = 0; i < want.parameters.size(); ++i) {
      EXPECT_EQ(back.parameters[i].name, want.parameters[i].name);
      EXPECT_EQ(back.parameters[i].value, want.parameters[i].value);
      EXPECT_EQ(back.parameters[i].std, want.parameters[i].std);
    }
    EXPECT_EQ(back.metrics.validation_file, want.metrics.validation_file);
    EXPECT_EQ(back.metrics.validation_fit_percent, want.metrics.validation_fit_percent);
    EXPECT_EQ(back.metrics.validation_mse, want.metrics.validation_mse);
  });
}

TEST(DocumentRoundTrip, AHandWrittenModelIsWrittenInTheCanonicalFormOnce) {
  // Keys in any order, defaults left out, no validation block: the writer adds the defaults, then is stable.
  const std::string hand = R"({"version": 1, "format": "sea-model", )" + paper::kNumDenJson + "}";
  auto first = parse_model(hand, "hand.json");
  ASSERT_TRUE(first) << first.error().message;
  const std::string text = expect_written_back_the_same(
      *first, parse_model, [](const auto& a, const auto& b) { expect_fields_equal(a, b); });
  EXPECT_EQ(text.find("validation"), std::string::npos);
}

ControllerDocument full_controller() {
  const lti::TransferFunction g = test::paper_plant();
  design::DesignOptions o;
  o.input_delay_s = 0.002;
  auto d = design::design_controller(g, o);
  EXPECT_TRUE(d) << d.error().message;
  ControllerDocument doc = make_controller_document(*d, 150);
  doc.tool_version = "0.1.0";
  doc.model_file = "model.json";
  doc.model_fnv1a64 = fnv1a64_hex("model bytes");
  doc.has_prediction = true;
  PredictedRun& p = doc.predicted;
  p.duration_s = 6.0;
  p.disturbance_amplitude = 200.0;
  p.disturbance_start_s = 1.0;
  p.reference_amplitude = 0.5;
  p.reference_start_s = 0.25;
  p.input_delay_s = 0.002;
  p.metrics = {0.07, 0.02, 0.001, 900.0, 4.4, 300.0, 0.02, 0.0};
  p.full_state_metrics = {0.3184, 0.1, 0.002, 950.0, 26.9, 310.0, 0.03, 0.001};
  p.seeds = 10;
  p.first_seed = 3;
  p.low = {0.056, 0.018, 0.0009, 880.0, 3.9, 290.0, 0.018, 0.0};
  p.high = {0.084, 0.022, 0.0011, 920.0, 4.9, 310.0, 0.022, 0.0};
  p.mean_d_e = 166.0;
  p.mean_d_e_low = 165.9;
  p.mean_d_e_high = 166.3;
  p.mean_d_e_steady = 199.5;
  return doc;
}

void expect_controllers_equal(const ControllerDocument& a, const ControllerDocument& b) {
  expect_fields_equal(a, b);
  expect_fields_equal(a.design, b.design, "design.");
  expect_fields_equal(a.limits, b.limits, "limits.");
  EXPECT_EQ(a.has_prediction, b.has_prediction);
  expect_fields_equal(a.predicted, b.predicted, "predicted.");
  EXPECT_EQ(a.predicted.seeds, b.predicted.seeds);
  EXPECT_EQ(a.predicted.first_seed, b.predicted.first_seed);
  expect_fields_equal(a.predicted.low, b.predicted.low, "predicted.band.low.");
  expect_fields_equal(a.predicted.high, b.predicted.high, "predicted.band.high.");
  EXPECT_EQ(a.predicted.mean_d_e_low, b.predicted.mean_d_e_low);
  EXPECT_EQ(a.predicted.mean_d_e_high, b.predicted.mean_d_e_high);
  const auto blob = [](const device::ControllerParams& p) {
    std::vector<uint8_t> bytes(device::kMaxParamBytes);
    bytes.resize(device::encode(p, bytes.data(), bytes.size()));
    return bytes;
  };
  EXPECT_EQ(blob(a.params), blob(b.params)) << "device_params";
}

TEST(DocumentRoundTrip, AVersion2ControllerComesBackFieldForFieldAndWritesTheSameBytes) {
  const ControllerDocument doc = full_controller();
  const std::string text = expect_written_back_the_same(doc, parse_controller, expect_controllers_equal);
  EXPECT_NE(text.find("\"version\": 2"), std::string::npos);
}

TEST(DocumentRoundTrip, AControllerWithoutAPredictionWritesNoPredictedBlock) {
  ControllerDocument doc = full_controller();
  doc.has_prediction = false;
  doc.predicted = {};
  const std::string text = expect_written_back_the_same(doc, parse_controller, expect_controllers_equal);
  EXPECT_EQ(text.find("\"predicted\""), std::string::npos);
}

TEST(DocumentRoundTrip, AVersion1ControllerIsReadAndRewrittenAsVersion2WithTheSameContent) {
  ControllerDocument doc = full_controller();
  doc.predicted.seeds = 0;  // a version 1 file has one realization and no band
  nlohmann::json j = nlohmann::json::parse(to_json_text(doc));
  j["version"] = 1;
  j["predicted"].erase("e_from");
  j["predicted"].erase("input_delay_s");
  j["design"].erase("input_delay_s");
  j["design"].erase("delayed_loop_radius");
  auto v1 = parse_controller(j.dump(2), "v1.json");
  ASSERT_TRUE(v1) << v1.error().message;
  EXPECT_EQ(v1->version, 1);
  EXPECT_EQ(v1->predicted.e_from, "true state");
  const std::string text = expect_written_back_the_same(*v1, parse_controller, expect_controllers_equal);
  EXPECT_NE(text.find("\"version\": 2"), std::string::npos);
}

}  // namespace
}  // namespace sea::io
