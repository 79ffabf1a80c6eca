// Upload, verify and run against the in-process virtual SEA (the real device core), with a link that can
// damage chosen frames to show that a corrupted upload and a readback mismatch are refused.
#include "sea/link/controller_upload.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>

#include "sea/device/crc.hpp"
#include "sea/device/frame.hpp"
#include "sea/device/protocol.hpp"
#include "sea/link/session.hpp"
#include "sea/link/sim_transport.hpp"
#include "sea/plant/plant_config.hpp"
#include "sea/sim/virtual_sea.hpp"
#include "support/device_fixtures.hpp"

namespace sea::link {
namespace {

using sea::test::paper_state_feedback;

// Passes bytes between the session and a VirtualSea, re-framing every frame so a test can change it (the
// CRC is recomputed: the damage is one the frame checks cannot see, the worst case for verification).
class TamperingTransport final : public Transport {
 public:
  using Hook = std::function<void(device::Frame&)>;
  TamperingTransport() : inner_(plant::PlantConfig::paper(), sim::default_device_config(), 1) {}

  Hook to_device;    // frames the host sends
  Hook from_device;  // frames the device sends

  Result<std::size_t> write(std::span<const std::uint8_t> data) override {
    std::vector<uint8_t> out;
    for (const uint8_t b : data) {
      if (!host_reader_.push(b)) continue;
      device::Frame f = host_reader_.frame();
      if (to_device) to_device(f);
      append(f, &out);
    }
    if (!out.empty()) {
      auto w = inner_.write(out);
      if (!w) return w;
    }
    return data.size();
  }

  Result<std::size_t> read(std::span<std::uint8_t> buffer, double timeout_s) override {
    while (pending_.empty()) {
      std::array<uint8_t, 512> raw{};
      auto r = inner_.read(raw, timeout_s);
      if (!r) return r;
      if (*r == 0) return std::size_t{0};
      for (size_t i = 0; i < *r; ++i) {
        if (!device_reader_.push(raw[i])) continue;
        device::Frame f = device_reader_.frame();
        if (from_device) from_device(f);
        append(f, &pending_);
      }
    }
    const size_t n = std::min(buffer.size(), pending_.size());
    std::copy_n(pending_.begin(), n, buffer.begin());
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(n));
    return n;
  }

  std::string describe() const override { return "tampering-sim"; }
  double now_s() const override { return inner_.now_s(); }
  sim::VirtualSea& sea() { return inner_.sea(); }

 private:
  static void append(const device::Frame& f, std::vector<uint8_t>* out) {
    std::array<uint8_t, device::kMaxWireFrame> wire{};
    const size_t n = device::encode_frame(f.id, f.seq, f.payload.data(), f.size, wire.data(), wire.size());
    out->insert(out->end(), wire.begin(), wire.begin() + static_cast<std::ptrdiff_t>(n));
  }

  SimTransport inner_;
  device::FrameReader host_reader_;
  device::FrameReader device_reader_;
  std::vector<uint8_t> pending_;
};

struct Rig {
  TamperingTransport* link = nullptr;
  std::unique_ptr<Session> session;
};

Rig make_rig() {
  auto t = std::make_unique<TamperingTransport>();
  Rig rig;
  rig.link = t.get();
  rig.session = std::make_unique<Session>(std::move(t));
  EXPECT_TRUE(rig.session->handshake().has_value());
  return rig;
}

TEST(ControllerUpload, VerifiesAValidSetAndTheDeviceCarriesItsHash) {
  Rig rig = make_rig();
  const auto params = paper_state_feedback();
  auto set = upload_controller(*rig.session, params);
  ASSERT_TRUE(set.has_value()) << set.error().message;
  const auto blob = encode_params(params);
  EXPECT_EQ(set->blob(), blob);
  EXPECT_EQ(set->hash(), device::crc32_ieee(blob.data(), blob.size()));
  EXPECT_EQ(set->attempts(), 1);
  EXPECT_EQ(set->chunks(), (blob.size() + device::kMaxParamChunk - 1) / device::kMaxParamChunk);
  EXPECT_TRUE(rig.link->sea().device().has_verified_params());
  EXPECT_EQ(rig.link->sea().device().param_hash(), set->hash());
}

TEST(ControllerUpload, RunsWithTheVerifiedSetAndTelemetryNamesIt) {
  Rig rig = make_rig();
  auto set = upload_controller(*rig.session, paper_state_feedback());
  ASSERT_TRUE(set.has_value()) << set.error().message;
  std::vector<device::TelemetryRunMsg> frames;
  rig.session->on_run([&](const device::TelemetryRunMsg& m) { frames.push_back(m); });
  RunRequest req;
  req.reference.kind = device::ReferenceKind::kStep;
  req.reference.amplitude = 1.0f;
  req.reference.duration_s = 0.2f;
  ASSERT_TRUE(start_run(*rig.session, *set, req).has_value());
  while (frames.empty() || (frames.back().flags & device::kFlagLast) == 0) {
    ASSERT_TRUE(rig.session->poll(0.05).has_value());
  }
  ASSERT_EQ(frames.size(), 200u);
  for (const auto& f : frames) EXPECT_EQ(f.param_hash, set->hash());
  EXPECT_GT(frames.back().y, 0.1f);  // it moved towards r = 1
}

TEST(ControllerUpload, RefusesAnUploadCorruptedOnTheWay) {
  Rig rig = make_rig();
  int writes = 0;
  rig.link->to_device = [&](device::Frame& f) {
    if (f.id == device::MsgId::kParamWrite && ++writes % 3 == 2) f.payload[3 + 5] ^= 0x10;  // a data byte
  };
  auto set = upload_controller(*rig.session, paper_state_feedback());
  ASSERT_FALSE(set.has_value());
  EXPECT_EQ(set.error().code, ErrorCode::kProtocol);
  EXPECT_NE(set.error().message.find("corrupted"), std::string::npos) << set.error().message;
  EXPECT_FALSE(rig.link->sea().device().has_verified_params());
}

TEST(ControllerUpload, RetriesOnceAfterACorruptedChunk) {
  Rig rig = make_rig();
  int writes = 0;
  rig.link->to_device = [&](device::Frame& f) {
    if (f.id == device::MsgId::kParamWrite && ++writes == 2) f.payload[3] ^= 0x01;
  };
  auto set = upload_controller(*rig.session, paper_state_feedback());
  ASSERT_TRUE(set.has_value()) << set.error().message;
  EXPECT_EQ(set->attempts(), 2);
}

TEST(ControllerUpload, RefusesAReadbackThatDiffersByOneByteAndRetiresTheSet) {
  Rig rig = make_rig();
  int reads = 0;
  rig.link->from_device = [&](device::Frame& f) {
    if (f.id == device::MsgId::kParamData && ++reads == 3) f.payload[3 + 7] ^= 0x80;
  };
  auto set = upload_controller(*rig.session, paper_state_feedback());
  ASSERT_FALSE(set.has_value());
  EXPECT_EQ(set.error().code, ErrorCode::kFault);
  EXPECT_EQ(set.error().message.rfind("readback mismatch", 0), 0u) << set.error().message;
  EXPECT_NE(set.error().message.find("byte " + std::to_string(2 * device::kMaxParamChunk + 7)), std::string::npos)
      << set.error().message;
  // Nothing is left on the device that could be run.
  EXPECT_FALSE(rig.link->sea().device().has_verified_params());
}

TEST(ControllerUpload, ReportsInvalidParametersByName) {
  Rig rig = make_rig();
  auto p = paper_state_feedback();
  p.k = {100.0f, 50.0f, 0.0f, 0.0f};  // u0 = +K x: A + B K has poles in the right half plane
  auto set = upload_controller(*rig.session, p);
  ASSERT_FALSE(set.has_value());
  EXPECT_EQ(set.error().code, ErrorCode::kFault);
  EXPECT_EQ(set.error().message.rfind("invalid parameters", 0), 0u) << set.error().message;
  EXPECT_FALSE(rig.link->sea().device().has_verified_params());
}

TEST(ControllerUpload, TheDeviceRefusesARunWithoutAVerifiedSet) {
  Rig rig = make_rig();
  device::RunStartCmd cmd;
  cmd.param_hash = 0x12345678u;
  auto r = rig.session->command(cmd);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, ErrorCode::kNack);
  EXPECT_NE(r.error().message.find(device::to_string(device::Nack::kNoVerifiedParams)), std::string::npos)
      << r.error().message;
  EXPECT_EQ(rig.link->sea().device().state(), device::State::kIdle);
}

TEST(ControllerUpload, SendsAReferenceTableTheRunFollows) {
  Rig rig = make_rig();
  auto set = upload_controller(*rig.session, paper_state_feedback());
  ASSERT_TRUE(set.has_value());
  device::ReferenceTable table;
  table.count = 3;
  table.points[0] = {0.0f, 0.0f};
  table.points[1] = {0.05f, 0.5f};
  table.points[2] = {0.1f, 0.5f};
  ASSERT_TRUE(upload_reference_table(*rig.session, table).has_value());
  std::vector<device::TelemetryRunMsg> frames;
  rig.session->on_run([&](const device::TelemetryRunMsg& m) { frames.push_back(m); });
  RunRequest req;
  req.reference.kind = device::ReferenceKind::kTable;
  req.reference.duration_s = 0.1f;
  ASSERT_TRUE(start_run(*rig.session, *set, req).has_value());
  while (frames.empty() || (frames.back().flags & device::kFlagLast) == 0) {
    ASSERT_TRUE(rig.session->poll(0.05).has_value());
  }
  ASSERT_EQ(frames.size(), 100u);
  EXPECT_NEAR(frames[25].r, 0.25f, 1e-4f);
  EXPECT_NEAR(frames[75].r, 0.5f, 1e-6f);
}

TEST(ControllerUpload, RunsAChirpReferenceTheDeviceMakesOnItsOwnClock) {
  Rig rig = make_rig();
  auto set = upload_controller(*rig.session, paper_state_feedback());
  ASSERT_TRUE(set.has_value());
  std::vector<device::TelemetryRunMsg> frames;
  rig.session->on_run([&](const device::TelemetryRunMsg& m) { frames.push_back(m); });
  RunRequest req;
  req.reference.kind = device::ReferenceKind::kChirp;
  req.reference.amplitude = 0.5f;
  req.reference.frequency_hz = 2.0f;
  req.reference.frequency_end_hz = 40.0f;
  req.reference.sweep_s = 0.2f;  // 200 samples: the sweep repeats once in the 0.3 s run
  req.reference.duration_s = 0.3f;
  ASSERT_TRUE(start_run(*rig.session, *set, req).has_value());
  while (frames.empty() || (frames.back().flags & device::kFlagLast) == 0) {
    ASSERT_TRUE(rig.session->poll(0.05).has_value());
  }
  ASSERT_EQ(frames.size(), 300u);
  for (const auto& f : frames) {
    const double s = std::fmod(f.seq / 1000.0, static_cast<double>(0.2f));
    const double want = 0.5 * std::sin(2.0 * 3.14159265358979323846 * (2.0 * s + 38.0 * s * s / (2.0 * 0.2)));
    ASSERT_NEAR(f.r, want, 1e-5) << f.seq;
  }
}

TEST(ControllerUpload, TheDeviceRefusesAChirpAboveNyquistAndSaysWhy) {
  Rig rig = make_rig();
  auto set = upload_controller(*rig.session, paper_state_feedback());  // 1 kHz: Nyquist 500 Hz
  ASSERT_TRUE(set.has_value());
  RunRequest req;
  req.reference.kind = device::ReferenceKind::kChirp;
  req.reference.amplitude = 0.5f;
  req.reference.frequency_hz = 0.5f;
  req.reference.frequency_end_hz = 600.0f;
  req.reference.sweep_s = 4.0f;
  auto r = start_run(*rig.session, *set, req);
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find(device::to_string(device::ReferenceError::kBadFrequency)), std::string::npos)
      << r.error().message;
  EXPECT_EQ(r.error().message.find('\n'), std::string::npos) << r.error().message;
  EXPECT_EQ(rig.link->sea().device().state(), device::State::kIdle);
  req.reference.frequency_end_hz = 5.0f;
  req.reference.sweep_s = 0.001f;  // one sample
  r = start_run(*rig.session, *set, req);
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find(device::to_string(device::ReferenceError::kBadSweep)), std::string::npos)
      << r.error().message;
}

}  // namespace
}  // namespace sea::link
