#include "sea/io/controller_json.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "sea/design/design.hpp"
#include "support/device_fixtures.hpp"
#include "support/plant_fixtures.hpp"

namespace sea::io {
namespace {

ControllerDocument paper_document() {
  const lti::TransferFunction g = sea::test::paper_plant();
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
  j["version"] = kControllerVersion + 1;
  r = parse_controller(j.dump(), "ctl.json");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("'version'"), std::string::npos);
  EXPECT_NE(r.error().message.find("versions 1 to 2"), std::string::npos) << r.error().message;
}

TEST(ControllerJson, RoundTripKeepsThePredictionsBandAndDelay) {
  ControllerDocument doc = paper_document();
  doc.design.input_delay_s = 0.03;
  doc.predicted.input_delay_s = 0.03;
  doc.predicted.seeds = 10;
  doc.predicted.first_seed = 1;
  doc.predicted.low.max_abs_e = 0.056;
  doc.predicted.high.max_abs_e = 0.084;
  doc.predicted.low.hf_rms_u = 3.9;
  doc.predicted.high.hf_rms_u = 4.9;
  doc.predicted.mean_d_e_low = 165.9;
  doc.predicted.mean_d_e_high = 166.3;
  const std::string text = to_json_text(doc);
  EXPECT_NE(text.find("\"version\": 2"), std::string::npos);
  auto back = parse_controller(text, "mem.json");
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->version, 2);
  EXPECT_EQ(back->predicted.seeds, 10);
  EXPECT_EQ(back->predicted.e_from, "measured y");
  EXPECT_DOUBLE_EQ(back->predicted.low.max_abs_e, 0.056);
  EXPECT_DOUBLE_EQ(back->predicted.high.max_abs_e, 0.084);
  EXPECT_DOUBLE_EQ(back->predicted.high.hf_rms_u, 4.9);
  EXPECT_DOUBLE_EQ(back->predicted.mean_d_e_low, 165.9);
  EXPECT_DOUBLE_EQ(back->predicted.mean_d_e_high, 166.3);
  EXPECT_DOUBLE_EQ(back->predicted.input_delay_s, 0.03);
  EXPECT_DOUBLE_EQ(back->design.input_delay_s, 0.03);
}

TEST(ControllerJson, KeepsTheDelaysTheDobTestWasMadeWithAndSaysWhenAnOlderFileHasNone) {
  // sea-run's re-identification repeats the DOB's robust-stability test with the delays the design used.
  design::DesignOptions o;
  o.computation_delay_s = 0.002;
  o.extra_delay_s = 0.004;
  auto d = design::design_controller(sea::test::paper_plant(), o);
  ASSERT_TRUE(d);
  const std::string text = to_json_text(make_controller_document(*d));
  auto back = parse_controller(text, "mem.json");
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_TRUE(back->design.delays_recorded);
  EXPECT_DOUBLE_EQ(back->design.computation_delay_s, 0.002);
  EXPECT_DOUBLE_EQ(back->design.extra_delay_s, 0.004);

  nlohmann::json j = nlohmann::json::parse(text);
  j["design"].erase("computation_delay_s");
  j["design"].erase("extra_delay_s");
  auto old = parse_controller(j.dump(), "old.json");
  ASSERT_TRUE(old) << old.error().message;
  EXPECT_FALSE(old->design.delays_recorded);
  EXPECT_EQ(old->design.computation_delay_s, 0.0);

  j["design"]["extra_delay_s"] = -0.001;
  auto bad = parse_controller(j.dump(), "bad.json");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("extra_delay_s"), std::string::npos) << bad.error().message;
}

TEST(ControllerJson, StillReadsAVersion1FileAsOneRealizationWithoutABand) {
  nlohmann::json j = nlohmann::json::parse(to_json_text(paper_document()));
  j["version"] = 1;
  j["predicted"].erase("band");
  j["predicted"].erase("e_from");
  j["predicted"].erase("input_delay_s");
  j["design"].erase("input_delay_s");
  j["design"].erase("delayed_loop_radius");
  auto r = parse_controller(j.dump(), "old.json");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->version, 1);
  EXPECT_TRUE(r->has_prediction);
  EXPECT_EQ(r->predicted.seeds, 0);
  EXPECT_EQ(r->predicted.e_from, "true state");
  EXPECT_DOUBLE_EQ(r->predicted.metrics.max_abs_e, 0.3184);
}

TEST(ControllerJson, RefusesABandWithoutItsSeedsOrBounds) {
  ControllerDocument doc = paper_document();
  doc.predicted.seeds = 10;
  nlohmann::json j = nlohmann::json::parse(to_json_text(doc));
  j["predicted"]["band"].erase("high");
  auto r = parse_controller(j.dump(), "b.json");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("predicted.band.high"), std::string::npos) << r.error().message;
  j = nlohmann::json::parse(to_json_text(doc));
  j["predicted"]["band"]["seeds"] = 0;
  r = parse_controller(j.dump(), "b.json");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("predicted.band.seeds"), std::string::npos) << r.error().message;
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

// A hand-made parameter set the device accepts (every field set, exact binary32 values where it matters): the
// paper's controller fixture with a hand-made model, a derivative pole, saturation switching and a DOB-ratio D.
device::ControllerParams golden_params() {
  device::ControllerParams p = sea::test::paper_controller();
  p.a_d[0] = {1.0f, 0.001f, 0.0f, 0.0f};
  p.a_d[1] = {-0.05f, 0.978f, 0.0f, 0.0f};
  p.b_d = {0.0f, 0.001f, 0.0f, 0.0f};
  p.deriv_pole = 0.25f;
  p.switching = device::Switching::kSaturation;
  p.dmax_policy = device::DmaxPolicy::kDobRatio;
  p.d_floor = 12.5f;
  p.q_over_pn.n_sections = 2;
  p.q_over_pn.sections[1] = {1.0f, 0.25f, -0.125f, 0.5f, 0.0625f};
  return p;
}

// The device_params object exactly as written before the field visitor took over (keys, names of the enums,
// numbers), and read back to the same blob.
TEST(ControllerJson, DeviceParamsHaveTheirGoldenText) {
  ControllerDocument doc;
  doc.params = golden_params();
  ASSERT_EQ(device::validate(doc.params), device::ParamError::kOk);
  const std::string text = to_json_text(doc);
  EXPECT_EQ(nlohmann::json::parse(text)["device_params"].dump(),
            R"({"a_d":[[1.0,0.0010000000474974513,0.0,0.0],[-0.05000000074505806,0.9779999852180481,0.0,0.0],[0.0,0.0,)"
            R"(0.0,0.0],[0.0,0.0,0.0,0.0]],"b_d":[0.0,0.0010000000474974513,0.0,0.0],"boundary_layer":0.5,"c":[0.69450)"
            R"(00290870667,0.0,0.0,0.0],"coulomb_negative":0.0,"coulomb_positive":0.0,"d_floor":12.5,"d_max":250.0,"de)"
            R"(riv_pole":0.25,"dmax_policy":"dob-ratio","dob_enabled":true,"dob_ratio":0.15000000596046448,"eso_l_d":0)"
            R"(.0,"estimator":"observer","feedforward":28.799999237060547,"friction_band":0.0,"glr_enabled":false,"glr)"
            R"(_innovation_var":0.0,"glr_min_onset":0,"glr_min_size":0.0,"glr_threshold":0.0,"glr_window":0,"ismc_enab)"
            R"(led":true,"k":[29.950000762939453,12.569999694824219,0.0,0.0],"observer_l":[0.05000000074505806,2.0,0.0)"
            R"(,0.0],"order":2,"q_over_pn":{"n_sections":2,"sections_b0_b1_b2_a1_a2":[[0.10000000149011612,-0.18999999)"
            R"(76158142,0.09030000120401382,-1.9500000476837158,0.9505000114440918],[1.0,0.25,-0.125,0.5,0.0625]]},"q_)"
            R"(u":{"n_sections":1,"sections_b0_b1_b2_a1_a2":[[0.0,0.0005000000237487257,0.0,-1.9500000476837158,0.9505)"
            R"(000114440918],[1.0,0.0,0.0,0.0,0.0]]},"s_weight":[0.0,1.0,0.0,0.0],"sample_rate_hz":1000,"schema_versio)"
            R"(n":4,"switching":"saturation","u_max":1000.0,"y_max":10.0})");
  auto back = parse_controller(text, "golden.json");
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(blob(back->params), blob(doc.params));
}

// A controller.json of device_params version 3 (before the friction compensation) still reads: the friction
// fields are 0 (off), as the set that version ran; in version 4 they are required like every other field.
TEST(ControllerJson, ReadsDeviceParamsVersion3WithoutTheFrictionFields) {
  ControllerDocument doc;
  doc.params = golden_params();
  nlohmann::json j = nlohmann::json::parse(to_json_text(doc));
  auto& p = j["device_params"];
  for (const char* key : {"coulomb_positive", "coulomb_negative", "friction_band"}) p.erase(key);
  auto missing = parse_controller(j.dump(), "g.json");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().message, "g.json: field 'device_params.coulomb_positive': missing (expected a number)");
  p["schema_version"] = 3;
  auto back = parse_controller(j.dump(), "g.json");
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->params.coulomb_positive, 0.0f);
  EXPECT_EQ(back->params.friction_band, 0.0f);
  EXPECT_EQ(blob(back->params), blob(doc.params));
}

// One refusal of each kind names the dotted field and says what was expected.
TEST(ControllerJson, DeviceParamErrorsNameTheFieldAndWhatWasExpected) {
  ControllerDocument doc;
  doc.params = golden_params();
  const nlohmann::json good = nlohmann::json::parse(to_json_text(doc));
  auto refusal = [&](auto mutate) {
    nlohmann::json j = good;
    mutate(j["device_params"]);
    auto r = parse_controller(j.dump(), "g.json");
    EXPECT_FALSE(r);
    return r ? std::string("accepted") : r.error().message;
  };
  EXPECT_EQ(refusal([](nlohmann::json& p) { p["estimator"] = "full-state"; }),
            "g.json: field 'device_params.estimator': expected \"observer\", \"derivative\" or \"kalman-eso\", got "
            "\"full-state\"");
  EXPECT_EQ(refusal([](nlohmann::json& p) { p["switching"] = "bang"; }),
            "g.json: field 'device_params.switching': expected \"sign\", \"saturation\" or \"implicit\", got \"bang\"");
  EXPECT_EQ(refusal([](nlohmann::json& p) { p["dmax_policy"] = 3; }),
            "g.json: field 'device_params.dmax_policy': expected \"fixed\" or \"dob-ratio\", got 3");
  EXPECT_EQ(refusal([](nlohmann::json& p) { p["order"] = 2.5; }),
            "g.json: field 'device_params.order': expected an integer 1..4, got 2.5");
  EXPECT_EQ(refusal([](nlohmann::json& p) {
              p["b_d"] = {1, 2};
            }),
            "g.json: field 'device_params.b_d': expected an array of 4 numbers, got [1, 2]");
  EXPECT_EQ(refusal([](nlohmann::json& p) { p["c"][2] = true; }),
            "g.json: field 'device_params.c[2]': expected a number, got true");
  EXPECT_EQ(refusal([](nlohmann::json& p) { p["dob_enabled"] = 1; }),
            "g.json: field 'device_params.dob_enabled': expected true or false, got 1");
  EXPECT_EQ(refusal([](nlohmann::json& p) { p.erase("y_max"); }),
            "g.json: field 'device_params.y_max': missing (expected a number)");
  EXPECT_EQ(refusal([](nlohmann::json& p) { p["q_u"]["n_sections"] = 3; }),
            "g.json: field 'device_params.q_u.n_sections': expected an integer 0..2, got 3");
  EXPECT_EQ(
      refusal([](nlohmann::json& p) {
        p["q_over_pn"]["sections_b0_b1_b2_a1_a2"][1] = {1, 2};
      }),
      "g.json: field 'device_params.q_over_pn.sections_b0_b1_b2_a1_a2[1]': expected [b0, b1, b2, a1, a2], got [1, 2]");
  EXPECT_EQ(refusal([](nlohmann::json& p) { p["schema_version"] = 5; }),
            "g.json: field 'device_params.schema_version': this tool reads versions 3 to 4, got 5");
  EXPECT_NE(refusal([](nlohmann::json& p) { p["a_d"][1][0] = "x"; }).find("'device_params.a_d[1]"), std::string::npos);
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

// The parameter set goes to the device as it is read: a key it does not know (a typo, another schema) is
// refused by name, not dropped.
TEST(ControllerJson, RefusesAnUnknownDeviceParamsKeyByName) {
  ControllerDocument doc;
  doc.params = golden_params();
  nlohmann::json j = nlohmann::json::parse(to_json_text(doc));
  j["device_params"]["q_u"]["gain"] = 2;
  auto r = parse_controller(j.dump(), "g.json");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message.rfind("g.json: field 'device_params.q_u.gain': unknown key (expected one of: ", 0), 0u)
      << r.error().message;
  j = nlohmann::json::parse(to_json_text(doc));
  j["device_params"]["_doc"] = "notes";  // documentation keys stay allowed
  auto ok = parse_controller(j.dump(), "g.json");
  ASSERT_TRUE(ok) << ok.error().message;
  EXPECT_EQ(blob(ok->params), blob(doc.params));
}

// A 100000-deep value anywhere in controller.json is one error line (the old reader's dump() of the value
// in its message overflowed the stack), or, where nothing reads it, is ignored.
TEST(ControllerJson, RefusesAVeryDeeplyNestedValueAnywhereWithoutCrashing) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  const std::string good = to_json_text(paper_document());
  const auto with_deep = [&](const std::string& pointer) {
    nlohmann::json j = nlohmann::json::parse(good);
    j[nlohmann::json::json_pointer(pointer)] = "@DEEP@";
    std::string text = j.dump();
    text.replace(text.find("\"@DEEP@\""), 8, deep);
    return parse_controller(text, "g.json");
  };
  const std::vector<std::pair<std::string, std::string>> places = {
      {"/format", "format"},
      {"/version", "version"},
      {"/model/num", "model.num[0]"},
      {"/design/poles_rad_s", "design.poles_rad_s[0]"},
      {"/design/q/order", "design.q.order"},
      {"/device_params", "device_params"},
      {"/device_params/k", "device_params.k"},
      {"/device_params/a_d/1", "device_params.a_d[1]"},
      {"/device_params/estimator", "device_params.estimator"},
      {"/device_params/q_u", "device_params.q_u"},
      {"/device_params/q_u/sections_b0_b1_b2_a1_a2", "device_params.q_u.sections_b0_b1_b2_a1_a2"},
      {"/device_params/q_u/sections_b0_b1_b2_a1_a2/0", "device_params.q_u.sections_b0_b1_b2_a1_a2[0]"},
      {"/device_params/q_u/sections_b0_b1_b2_a1_a2/0/2", "device_params.q_u.sections_b0_b1_b2_a1_a2[0][2]"},
      {"/device_params/extra", "device_params.extra"},
      {"/limits/watchdog_ms", "limits.watchdog_ms"},
      {"/predicted/metrics", "predicted.metrics"},
      {"/predicted/scenario/name", "predicted.scenario.name"},
  };
  for (const auto& [pointer, field] : places) {
    auto r = with_deep(pointer);
    ASSERT_FALSE(r) << pointer;
    EXPECT_EQ(r.error().code, ErrorCode::kInvalid) << r.error().message;
    EXPECT_EQ(r.error().message.rfind("g.json: field '" + field + "': ", 0), 0u) << r.error().message;
    EXPECT_EQ(r.error().message.find('\n'), std::string::npos) << pointer;
  }
  EXPECT_EQ(with_deep("/device_params/k").error().message,
            "g.json: field 'device_params.k': expected an array of 4 numbers, got [[[...]]]");
  auto ignored = with_deep("/notes");  // a key of the document nothing reads
  ASSERT_TRUE(ignored) << ignored.error().message;
}

}  // namespace
}  // namespace sea::io
