// Golden bytes of the wire: the exact encoding of a controller parameter blob and of every protocol message
// (fixed, non-trivial field values, every field different from its default and its neighbours), and the
// schema hash the device reports in INFO. These were taken from the hand-written encoders before the field
// visitors replaced them, so a change to a field list, an order or a type that is not a deliberate format
// change (new kProtocolVersion / kParamSchemaVersion) fails here. Each golden also decodes back to the same
// bytes, so the decoders read what the encoders write.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "device_support.hpp"
#include "sea/device/controller.hpp"
#include "sea/device/protocol.hpp"
#include "support/device_fixtures.hpp"
#include "support/paper.hpp"

namespace sea::device {
namespace {

std::string hex(const uint8_t* p, size_t n) {
  std::string s;
  char b[3];
  for (size_t i = 0; i < n; ++i) {
    std::snprintf(b, sizeof b, "%02x", p[i]);
    s += b;
  }
  return s;
}

std::vector<uint8_t> unhex(const std::string& s) {
  std::vector<uint8_t> out;
  for (size_t i = 0; i + 1 < s.size(); i += 2)
    out.push_back(static_cast<uint8_t>(std::stoul(s.substr(i, 2), nullptr, 16)));
  return out;
}

// Encodes m, compares with the golden hex, then decodes the golden bytes and encodes the result again.
template <class M>
void expect_golden(const M& m, const std::string& golden) {
  uint8_t buf[kMaxPayload];
  const size_t n = encode(m, buf, sizeof buf);
  EXPECT_EQ(hex(buf, n), golden) << to_string(MessageTraits<M>::kId);
  const std::vector<uint8_t> g = unhex(golden);
  M back{};
  ASSERT_TRUE(decode(g.data(), g.size(), &back)) << to_string(MessageTraits<M>::kId);
  uint8_t again[kMaxPayload];
  const size_t n2 = encode(back, again, sizeof again);
  EXPECT_EQ(hex(again, n2), golden) << to_string(MessageTraits<M>::kId) << " does not decode to what it encodes";
}

// The paper's controller (support/device_fixtures.hpp) with every field but its feedforward, ISMC and DOB
// switches, d_max, dob_ratio, first filter sections and limits changed. The golden pins the fixture's fields
// too: a change to the fixture must set the old value here, the bytes stay.
ControllerParams golden_params() {
  ControllerParams p = sea::test::paper_controller();
  p.order = 3;
  p.sample_rate_hz = 2500;
  for (size_t i = 0; i < 4; ++i) {
    for (size_t j = 0; j < 4; ++j) p.a_d[i][j] = static_cast<float>(i * 4 + j + 1) * 0.125f - 1.0f;
  }
  p.b_d = {0.5f, -0.25f, 0.75f, 1.5f};
  p.c = {sea::test::paper::kB0f, 2.0f, -3.0f, 4.0f};
  p.k = {sea::test::paper::kK1f, sea::test::paper::kK2f, -1.0f, 0.5f};
  p.estimator = Estimator::kFilteredDerivative;
  p.observer_l = {0.05f, 2.0f, 3.0f, -4.0f};
  p.deriv_pole = 0.3f;
  p.eso_l_d = 0.0125f;
  p.glr_enabled = true;
  p.glr_window = 48;
  p.glr_min_onset = 9;
  p.glr_threshold = 34.5f;
  p.glr_innovation_var = 7.5e-6f;
  p.glr_min_size = 60.0f;
  p.switching = Switching::kImplicit;
  p.s_weight = {0.0f, 1.0f, 0.5f, -0.5f};
  p.boundary_layer = 0.06f;
  p.dmax_policy = DmaxPolicy::kDobRatio;
  p.d_floor = 12.5f;
  p.q_u.n_sections = 2;
  p.q_u.sections[1] = {1.0f, 0.25f, -0.125f, 0.5f, 0.0625f};
  p.q_over_pn.sections[1] = {2.0f, -2.0f, 4.0f, -0.5f, 0.25f};
  p.coulomb_positive = 15.5f;
  p.coulomb_negative = 14.25f;
  p.friction_band = 0.125f;
  return p;
}

TEST(WireGolden, ControllerParameterBlob) {
  const std::string golden =
      "5343040003c4090000000060bf000040bf000020bf000000bf0000c0be000080be000000be000000000000003e000080"
      "3e0000c03e0000003f0000203f0000403f0000603f0000803f0000003f000080be0000403f0000c03fc1ca313f000000"
      "40000040c0000080409a99ef41b81e4941000080bf0000003fcdcc4c3d0000004000004040000080c000000000000080"
      "3f0000003f000000bf6666e641019a99993ecdcc4c3c01300900000a4282a8fb360000704201028fc2753d0100007a43"
      "9a99193e000048410102000000006f12033a000000009a99f9bff853733f0000803f0000803e000000be0000003f0000"
      "803d01cdcccc3d5c8f42be35efb83d9a99f9bff853733f00000040000000c000008040000000bf0000803e00007a4400"
      "0020410000784100006441"
      "0000003e";
  uint8_t buf[kMaxParamBytes];
  const size_t n = encode(golden_params(), buf, sizeof buf);
  ASSERT_EQ(n, 303u);
  EXPECT_EQ(kParamBytes, 303u);
  EXPECT_EQ(hex(buf, n), golden);
  const std::vector<uint8_t> g = unhex(golden);
  ControllerParams back;
  ASSERT_EQ(decode(g.data(), g.size(), &back), ParamError::kOk);
  uint8_t again[kMaxParamBytes];
  EXPECT_EQ(hex(again, encode(back, again, sizeof again)), golden);
}

TEST(WireGolden, SchemaHashAndSizes) {
  EXPECT_EQ(kSchemaHash, 0x6BDF11ADu);  // the value src/sea/device/README.md quotes
  EXPECT_EQ(kSchema.size(), 1151u);
  EXPECT_EQ(MessageTraits<SetLimitsCmd>::kSize, 10u);
  EXPECT_EQ(MessageTraits<ChirpStartCmd>::kSize, 36u);
  EXPECT_EQ(MessageTraits<ParamWriteCmd>::kMinSize, 3u);
  EXPECT_EQ(MessageTraits<ParamWriteCmd>::kMaxSize, 51u);
  EXPECT_EQ(MessageTraits<ParamCommitCmd>::kSize, 6u);
  EXPECT_EQ(MessageTraits<ParamReadCmd>::kSize, 3u);
  EXPECT_EQ(MessageTraits<RefPointCmd>::kSize, 10u);
  EXPECT_EQ(MessageTraits<RunStartCmd>::kSize, 35u);
  EXPECT_EQ(MessageTraits<InfoMsg>::kSize, 45u);
  EXPECT_EQ(MessageTraits<AckMsg>::kSize, 5u);
  EXPECT_EQ(MessageTraits<NackMsg>::kSize, 3u);
  EXPECT_EQ(MessageTraits<FaultMsg>::kSize, 5u);
  EXPECT_EQ(MessageTraits<StatsMsg>::kSize, 36u);
  EXPECT_EQ(MessageTraits<ParamDataMsg>::kMinSize, 3u);
  EXPECT_EQ(MessageTraits<ParamDataMsg>::kMaxSize, 51u);
  EXPECT_EQ(MessageTraits<TelemetryChirpMsg>::kSize, 17u);
  EXPECT_EQ(MessageTraits<TelemetryRunMsg>::kSize, 41u);
}

TEST(WireGolden, EmptyCommands) {
  expect_golden(HelloCmd{}, "");
  expect_golden(PingCmd{}, "");
  expect_golden(StopCmd{}, "");
  expect_golden(ClearFaultCmd{}, "");
  expect_golden(StatsReadCmd{}, "");
}

TEST(WireGolden, Commands) {
  expect_golden(SetLimitsCmd{3.5f, -0.25f, 0x1234}, "00006040000080be3412");
  expect_golden(ChirpStartCmd{ChirpParams{0.25f, 40.0f, 60.0f, 1.5f, -0.5f, 0.75f, 2.0f, 0x01020304, 0x0506, 0x0708}},
                "0000803e00002042000070420000c03f000000bf0000403f000000400403020106050807");
  ParamWriteCmd w;
  w.offset = 0xA1B2;
  w.n = 5;
  for (uint8_t i = 0; i < 5; ++i) w.bytes[i] = static_cast<uint8_t>(0xF0 + i);
  w.bytes[5] = 0xEE;  // beyond n: not sent
  expect_golden(w, "b2a105f0f1f2f3f4");
  expect_golden(ParamCommitCmd{0x0110, 0xDEADBEEF}, "1001efbeadde");
  expect_golden(ParamReadCmd{0x0203, 48}, "030230");
  expect_golden(RefPointCmd{3, 10, 1.25f, -2.5f}, "030a0000a03f000020c0");
  expect_golden(RunStartCmd{0xCBF43926u, ReferenceParams{ReferenceKind::kSquare, 1.5f, 0.5f, 0.25f, -1.0f, 12.0f}, 7},
                "2639f4cb030000c03f0000003f0000803e000080bf0000404100000000000000000700");
  expect_golden(
      RunStartCmd{0xCBF43926u, ReferenceParams{ReferenceKind::kChirp, 0.5f, 0.5f, 1.0f, 0.0f, 6.0f, 5.0f, 4.0f}, 1},
      "2639f4cb050000003f0000003f0000803f000000000000c0400000a040000080400100");
}

TEST(WireGolden, DeviceMessages) {
  expect_golden(testing::distinct_info(),
                "7669727475616c2d736561000000000001020305040d0c0b0a1027000000007f43000040410201020244332211");
  expect_golden(AckMsg{MsgId::kParamCommit, 0x01020304}, "2104030201");
  expect_golden(NackMsg{MsgId::kRunStart, Nack::kNoVerifiedParams, 9}, "300609");
  expect_golden(FaultMsg{Fault::kWatchdog, 123456789u}, "0115cd5b07");
  expect_golden(StatsMsg{1, 2, 3, 4, 5, 6, 7, 0x08090A0B, 0x10000000},
                "010000000200000003000000040000000500000006000000070000000b0a090800000010");
  ParamDataMsg d;
  d.offset = 48;
  d.n = 3;
  d.bytes = {0x00, 0x7F, 0xFF, 0x55};
  expect_golden(d, "300003007fff");
  expect_golden(TelemetryChirpMsg{4000000000u, 5u, -1.5f, 0.125f, kFlagLast}, "00286bee050000000000c0bf0000003e02");
  expect_golden(TelemetryRunMsg{7, 7000, 1.0f, 0.9f, 50.0f, 40.0f, -5.0f, 195.0f, 0.01f, kFlagSaturated, 42},
                "07000000581b00000000803f6666663f00004842000020420000a0c0000043430ad7233c012a000000");
}

}  // namespace
}  // namespace sea::device
