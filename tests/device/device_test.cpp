#include "sea/device/device.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <iterator>
#include <limits>
#include <random>

#include "device_support.hpp"
#include "sea/device/crc.hpp"

namespace sea::device {
namespace {

using testing::FakeHal;
using testing::find_ack;
using testing::find_nack;
using testing::Host;
using testing::messages;

class DeviceTest : public ::testing::Test {
 protected:
  // Ticks n samples, sending a PING before every `ping_every`-th tick (0: never), and returns all
  // frames.
  std::vector<Frame> run(uint32_t n, uint32_t ping_every = 50) {
    std::vector<Frame> all;
    for (uint32_t i = 0; i < n; ++i) {
      if (ping_every != 0 && i % ping_every == 0 && i != 0) {
        const auto r = host.send(dev, PingCmd{});
        all.insert(all.end(), r.begin(), r.end());
      }
      Host::run(dev, hal, 1);
      const auto f = host.take();
      all.insert(all.end(), f.begin(), f.end());
    }
    return all;
  }

  std::vector<Frame> send_raw(MsgId id, uint8_t seq, const std::vector<uint8_t>& payload) {
    std::vector<uint8_t> w(kMaxWireFrame);
    w.resize(encode_frame(id, seq, payload.data(), payload.size(), w.data(), w.size()));
    dev.receive(w.data(), w.size());
    return host.take();
  }

  std::vector<Frame> start_chirp(const ChirpParams& p) {
    ChirpStartCmd c;
    c.chirp = p;
    return host.send(dev, c);
  }

  FakeHal hal;
  Device dev{&hal, testing::test_config()};
  Host host{&hal};
};

TEST_F(DeviceTest, AnswersHelloWithInfoCarryingVersionsLimitsAndState) {
  const auto frames = host.send(dev, HelloCmd{});
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].seq, host.last_seq());
  const auto info = messages<InfoMsg>(frames);
  ASSERT_EQ(info.size(), 1u);
  EXPECT_STREQ(std::string(info[0].name.data(), 8).c_str(), "test-sea");
  EXPECT_EQ(info[0].name[8], '\0');
  EXPECT_EQ(info[0].protocol_version, kProtocolVersion);
  EXPECT_EQ(info[0].schema_hash, kSchemaHash);
  EXPECT_EQ(info[0].fw_major, kFirmwareVersionMajor);
  EXPECT_EQ(info[0].fw_minor, kFirmwareVersionMinor);
  EXPECT_EQ(info[0].max_sample_rate_hz, 5000u);
  EXPECT_EQ(info[0].u_max, 10.0f);
  EXPECT_EQ(info[0].y_max, 5.0f);
  EXPECT_EQ(info[0].watchdog_ms, 100);
  EXPECT_EQ(info[0].state, State::kIdle);
  EXPECT_EQ(info[0].fault, Fault::kNone);
  EXPECT_EQ(info[0].sample_rate_hz, 1000u);
}

TEST_F(DeviceTest, HandlesACommandSplitIntoSingleBytes) {
  const std::vector<uint8_t> b = host.command(HelloCmd{});
  for (const uint8_t byte : b) dev.receive(&byte, 1);
  EXPECT_EQ(messages<InfoMsg>(host.take()).size(), 1u);
}

TEST_F(DeviceTest, HandlesSeveralCommandsInOneReceiveCall) {
  std::vector<uint8_t> b = host.command(PingCmd{});
  const std::vector<uint8_t> second = host.command(HelloCmd{});
  b.insert(b.end(), second.begin(), second.end());
  dev.receive(b.data(), b.size());
  const auto frames = host.take();
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].id, MsgId::kAck);
  EXPECT_EQ(frames[1].id, MsgId::kInfo);
}

TEST_F(DeviceTest, AcksPingWithStateAndFault) {
  const auto ack = find_ack(host.send(dev, PingCmd{}));
  ASSERT_TRUE(ack);
  EXPECT_EQ(ack->msg_id, MsgId::kPing);
  EXPECT_EQ(ack->value, 0u);
}

TEST_F(DeviceTest, HoldsTheActuatorAtZeroWhileIdle) {
  Host::run(dev, hal, 5);
  ASSERT_EQ(hal.actuator.size(), 5u);
  for (const float u : hal.actuator) EXPECT_EQ(u, 0.0f);
  EXPECT_TRUE(host.take().empty()) << "no telemetry while idle";
}

TEST_F(DeviceTest, ChirpProducesOneTelemetrySamplePerTickWithTheFormulasU) {
  const ChirpParams p = testing::short_chirp();
  const auto reply = start_chirp(p);
  const auto ack = find_ack(reply);
  ASSERT_TRUE(ack);
  EXPECT_EQ(ack->value, 100u) << "the ACK carries the number of samples";
  EXPECT_EQ(dev.state(), State::kExciting);
  EXPECT_EQ(hal.rate_hz, 1000u);
  hal.now = 5000;  // the activity clock starts at its first tick, whatever the device clock says
  const auto frames = run(100);
  const auto tel = messages<TelemetryChirpMsg>(frames);
  ASSERT_EQ(tel.size(), 100u);
  for (uint32_t k = 0; k < 100; ++k) {
    EXPECT_EQ(tel[k].seq, k);
    EXPECT_EQ(tel[k].t_us, k * 1000u);
    EXPECT_EQ(tel[k].u, chirp_value(p, static_cast<double>(k) / 1000.0)) << k;
    EXPECT_EQ(tel[k].u, hal.actuator[k]);
    EXPECT_EQ(tel[k].flags, k == 99 ? kFlagLast : 0) << k;
    for (const Frame& f : frames) EXPECT_EQ(f.id == MsgId::kTelemetryChirp ? f.seq : 0, 0);
  }
  EXPECT_EQ(dev.state(), State::kIdle);
  Host::run(dev, hal, 1);
  EXPECT_EQ(hal.actuator.back(), 0.0f) << "after the chirp the actuator returns to zero";
  EXPECT_TRUE(host.take().empty());
}

TEST_F(DeviceTest, DecimatedChirpSendsEveryNthSampleAndTheLast) {
  ChirpParams p = testing::short_chirp();
  p.decimate = 7;
  ASSERT_TRUE(find_ack(start_chirp(p)));
  const auto tel = messages<TelemetryChirpMsg>(run(100));
  ASSERT_EQ(tel.size(), 16u);  // 0, 7, ..., 98 and 99
  for (size_t i = 0; i < 15; ++i) EXPECT_EQ(tel[i].seq, 7 * i);
  EXPECT_EQ(tel.back().seq, 99u);
  EXPECT_EQ(tel.back().flags & kFlagLast, kFlagLast);
  EXPECT_EQ(hal.actuator.size(), 100u) << "every sample is applied, only telemetry is decimated";
}

TEST_F(DeviceTest, RepeatsAndSettleLengthenTheChirp) {
  ChirpParams p = testing::short_chirp();
  p.repeat = 3;
  p.settle_s = 0.05f;
  ASSERT_EQ(find_ack(start_chirp(p))->value, 350u);
  EXPECT_EQ(messages<TelemetryChirpMsg>(run(400)).size(), 350u);
}

TEST_F(DeviceTest, ClampsUToUMaxAndFlagsSaturation) {
  ChirpParams p = testing::short_chirp();
  p.amplitude = 20.0f;
  p.offset = 0.0f;
  ASSERT_TRUE(find_ack(start_chirp(p)));
  const auto tel = messages<TelemetryChirpMsg>(run(100));
  int saturated = 0;
  for (const auto& t : tel) {
    EXPECT_LE(std::fabs(t.u), 10.0f);
    if (t.flags & kFlagSaturated) {
      ++saturated;
      EXPECT_EQ(std::fabs(t.u), 10.0f);
    }
  }
  EXPECT_GT(saturated, 10);
  for (const float u : hal.actuator) EXPECT_LE(std::fabs(u), 10.0f);
  EXPECT_EQ(dev.stats().saturated_samples, static_cast<uint32_t>(saturated));
}

TEST_F(DeviceTest, StopMidChirpZeroesTheActuatorAtOnceAndAcks) {
  ASSERT_TRUE(find_ack(start_chirp(testing::short_chirp())));
  run(30);
  const auto ack = find_ack(host.send(dev, StopCmd{}));
  ASSERT_TRUE(ack);
  EXPECT_EQ(ack->msg_id, MsgId::kStop);
  EXPECT_EQ(dev.state(), State::kIdle);
  EXPECT_EQ(hal.actuator.back(), 0.0f);
  EXPECT_TRUE(messages<TelemetryChirpMsg>(run(20)).empty());
}

TEST_F(DeviceTest, WatchdogFaultsWithinItsPeriodPlusOneSampleAndLatches) {
  ChirpParams p = testing::short_chirp();
  p.duration_s = 1.0f;
  ASSERT_TRUE(find_ack(start_chirp(p)));  // last host frame at t = 0
  const auto frames = run(300, /*ping_every=*/0);
  const auto tel = messages<TelemetryChirpMsg>(frames);
  const auto faults = messages<FaultMsg>(frames);
  ASSERT_EQ(faults.size(), 1u);
  EXPECT_EQ(faults[0].code, Fault::kWatchdog);
  // Samples at 0..100 ms are normal (100 ms of silence is allowed); the one at 101 ms faults.
  ASSERT_EQ(tel.size(), 102u);
  EXPECT_EQ(tel.back().seq, 101u);
  EXPECT_EQ(tel.back().flags, kFlagFault);
  EXPECT_EQ(tel.back().u, 0.0f);
  EXPECT_EQ(faults[0].t_us, 101000u);
  EXPECT_EQ(dev.state(), State::kFault);
  EXPECT_EQ(dev.fault(), Fault::kWatchdog);
  for (size_t i = 102; i < hal.actuator.size(); ++i) ASSERT_EQ(hal.actuator[i], 0.0f);

  // Latched: a new chirp is refused, pings do not clear it, CLEAR_FAULT does.
  const auto nack = find_nack(start_chirp(p));
  ASSERT_TRUE(nack);
  EXPECT_EQ(nack->reason, Nack::kFaultLatched);
  EXPECT_EQ(nack->detail, static_cast<uint8_t>(Fault::kWatchdog));
  EXPECT_EQ(find_ack(host.send(dev, PingCmd{}))->value,
            static_cast<uint32_t>(State::kFault) | (static_cast<uint32_t>(Fault::kWatchdog) << 8));
  run(50);
  EXPECT_EQ(dev.state(), State::kFault);
  EXPECT_TRUE(find_ack(host.send(dev, ClearFaultCmd{})));
  EXPECT_EQ(dev.state(), State::kIdle);
  EXPECT_EQ(dev.fault(), Fault::kNone);
  EXPECT_TRUE(find_ack(start_chirp(testing::short_chirp())));
}

TEST_F(DeviceTest, PingsKeepTheWatchdogQuiet) {
  ChirpParams p = testing::short_chirp();
  p.duration_s = 1.0f;
  ASSERT_TRUE(find_ack(start_chirp(p)));
  const auto frames = run(1000, /*ping_every=*/90);
  EXPECT_TRUE(messages<FaultMsg>(frames).empty());
  EXPECT_EQ(messages<TelemetryChirpMsg>(frames).size(), 1000u);
}

TEST_F(DeviceTest, TheWatchdogSleepsWhileIdle) {
  run(1000, 0);
  EXPECT_EQ(dev.state(), State::kIdle);
}

TEST_F(DeviceTest, OutputBeyondYMaxFaultsAndZeroesTheActuator) {
  ASSERT_TRUE(find_ack(start_chirp(testing::short_chirp())));
  run(10);
  hal.y = -5.5f;
  const auto frames = run(5);
  const auto faults = messages<FaultMsg>(frames);
  ASSERT_EQ(faults.size(), 1u);
  EXPECT_EQ(faults[0].code, Fault::kYLimit);
  EXPECT_EQ(faults[0].t_us, 10000u);
  const auto tel = messages<TelemetryChirpMsg>(frames);
  ASSERT_EQ(tel.size(), 1u);
  EXPECT_EQ(tel[0].seq, 10u);
  EXPECT_EQ(tel[0].y, -5.5f);
  EXPECT_EQ(tel[0].flags, kFlagFault);
  EXPECT_EQ(hal.actuator.back(), 0.0f);
  EXPECT_EQ(dev.fault(), Fault::kYLimit);
}

TEST_F(DeviceTest, ASensorReadingThatIsNotANumberIsASensorFault) {
  hal.y = std::numeric_limits<float>::quiet_NaN();
  const auto faults = messages<FaultMsg>(run(1));
  ASSERT_EQ(faults.size(), 1u);
  EXPECT_EQ(faults[0].code, Fault::kSensor);
}

TEST_F(DeviceTest, ARetryWithTheSameSeqIsAnsweredButNotReapplied) {
  ChirpStartCmd c;
  c.chirp = testing::short_chirp();
  const std::vector<uint8_t> b = host.command(c);
  dev.receive(b.data(), b.size());
  const auto first = host.take();
  ASSERT_TRUE(find_ack(first));
  run(10);
  host.send(dev, PingCmd{});  // a heartbeat between the command and its retry changes nothing
  dev.receive(b.data(), b.size());
  const auto second = host.take();
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(second[0].seq, first[0].seq);
  EXPECT_EQ(find_ack(second)->value, find_ack(first)->value);
  EXPECT_EQ(dev.stats().replays, 1u);
  const auto tel = messages<TelemetryChirpMsg>(run(1));
  ASSERT_EQ(tel.size(), 1u);
  EXPECT_EQ(tel[0].seq, 10u) << "the chirp was not restarted by the retry";
}

TEST_F(DeviceTest, ARefusedCommandIsRefusedAgainOnRetry) {
  ChirpParams p = testing::short_chirp();
  p.f1_hz = 600.0f;
  ChirpStartCmd c;
  c.chirp = p;
  const std::vector<uint8_t> b = host.command(c);
  dev.receive(b.data(), b.size());
  dev.receive(b.data(), b.size());
  const auto nacks = messages<NackMsg>(host.take());
  ASSERT_EQ(nacks.size(), 2u);
  EXPECT_EQ(nacks[1].reason, Nack::kInvalidParam);
}

TEST_F(DeviceTest, TheSameSeqAfterAnotherCommandIsANewCommand) {
  ASSERT_TRUE(find_ack(start_chirp(testing::short_chirp())));
  host.send(dev, StopCmd{});
  // A different command in between: the old (id, seq) pair is no longer cached.
  ChirpStartCmd c;
  c.chirp = testing::short_chirp();
  const std::vector<uint8_t> again = host.bytes(c, 1);
  dev.receive(again.data(), again.size());
  EXPECT_TRUE(find_ack(host.take()));
  EXPECT_EQ(dev.state(), State::kExciting);
  EXPECT_EQ(dev.stats().replays, 0u);
}

TEST_F(DeviceTest, NacksAnUnknownMessageIdEchoingIdAndSeq) {
  const auto frames = send_raw(static_cast<MsgId>(0x7F), 33, {1, 2});
  const auto nack = find_nack(frames);
  ASSERT_TRUE(nack);
  EXPECT_EQ(frames[0].seq, 33);
  EXPECT_EQ(static_cast<uint8_t>(nack->msg_id), 0x7F);
  EXPECT_EQ(nack->reason, Nack::kUnknownMsg);
  EXPECT_EQ(find_nack(send_raw(MsgId::kTelemetryChirp, 34, {}))->reason, Nack::kUnknownMsg)
      << "device-to-host ids are not commands";
}

TEST_F(DeviceTest, NacksAPayloadOfTheWrongLength) {
  EXPECT_EQ(find_nack(send_raw(MsgId::kPing, 1, {0}))->reason, Nack::kBadLength);
  EXPECT_EQ(find_nack(send_raw(MsgId::kChirpStart, 2, std::vector<uint8_t>(35)))->reason, Nack::kBadLength);
  EXPECT_EQ(find_nack(send_raw(MsgId::kParamWrite, 3, {0, 0, 5, 1}))->reason, Nack::kBadLength);
  EXPECT_EQ(dev.state(), State::kIdle);
}

TEST_F(DeviceTest, NacksConfigurationWhileExciting) {
  ASSERT_TRUE(find_ack(start_chirp(testing::short_chirp())));
  EXPECT_EQ(find_nack(start_chirp(testing::short_chirp()))->reason, Nack::kWrongState);
  EXPECT_EQ(find_nack(host.send(dev, SetLimitsCmd{5.0f, 5.0f, 100}))->reason, Nack::kWrongState);
  EXPECT_EQ(find_nack(host.send(dev, ParamWriteCmd{}))->reason, Nack::kWrongState);
  EXPECT_EQ(find_nack(host.send(dev, RefPointCmd{0, 1, 0.0f, 0.0f}))->reason, Nack::kWrongState);
  EXPECT_EQ(dev.state(), State::kExciting);
}

TEST_F(DeviceTest, RefusesAnInvalidChirpWithTheReasonAsDetail) {
  ChirpParams p = testing::short_chirp();
  p.f1_hz = 500.0f;
  auto nack = find_nack(start_chirp(p));
  ASSERT_TRUE(nack);
  EXPECT_EQ(nack->reason, Nack::kInvalidParam);
  EXPECT_EQ(nack->detail, static_cast<uint8_t>(ChirpError::kBadFrequency));
  p = testing::short_chirp();
  p.duration_s = 0.0f;
  EXPECT_EQ(find_nack(start_chirp(p))->detail, static_cast<uint8_t>(ChirpError::kBadDuration));
  p = testing::short_chirp();
  p.decimate = 0;
  EXPECT_EQ(find_nack(start_chirp(p))->detail, static_cast<uint8_t>(ChirpError::kBadDecimate));
  p = testing::short_chirp();
  p.sample_rate_hz = 8000;  // above the device's 5 kHz
  EXPECT_EQ(find_nack(start_chirp(p))->detail, static_cast<uint8_t>(ChirpError::kBadSampleRate));
  hal.accept_rates = false;
  EXPECT_EQ(find_nack(start_chirp(testing::short_chirp()))->detail, static_cast<uint8_t>(ChirpError::kBadSampleRate));
  EXPECT_EQ(dev.state(), State::kIdle);
}

TEST_F(DeviceTest, SetsTheSampleRateThroughTheHal) {
  ChirpParams p = testing::short_chirp();
  p.sample_rate_hz = 2000;
  ASSERT_TRUE(find_ack(start_chirp(p)));
  EXPECT_EQ(hal.rate_hz, 2000u);
  EXPECT_EQ(dev.sample_rate_hz(), 2000u);
  const auto tel = messages<TelemetryChirpMsg>(run(200));
  ASSERT_EQ(tel.size(), 200u);
  EXPECT_EQ(tel[3].t_us, 1500u);
}

TEST_F(DeviceTest, SetLimitsTightensTheLimitsAndRefusesRaisingThem) {
  EXPECT_TRUE(find_ack(host.send(dev, SetLimitsCmd{1.0f, 2.0f, 250})));
  EXPECT_EQ(dev.u_max(), 1.0f);
  EXPECT_EQ(dev.y_max(), 2.0f);
  EXPECT_EQ(dev.watchdog_ms(), 250);
  const auto info = messages<InfoMsg>(host.send(dev, HelloCmd{}));
  EXPECT_EQ(info.at(0).u_max, 1.0f);
  EXPECT_EQ(find_nack(host.send(dev, SetLimitsCmd{11.0f, 2.0f, 100}))->detail,
            static_cast<uint8_t>(LimitsError::kUMax));
  EXPECT_EQ(find_nack(host.send(dev, SetLimitsCmd{1.0f, 0.0f, 100}))->detail, static_cast<uint8_t>(LimitsError::kYMax));
  EXPECT_EQ(find_nack(host.send(dev, SetLimitsCmd{1.0f, 1.0f, 5}))->detail,
            static_cast<uint8_t>(LimitsError::kWatchdog));
  EXPECT_EQ(find_nack(host.send(dev, SetLimitsCmd{NAN, 1.0f, 100}))->detail,
            static_cast<uint8_t>(LimitsError::kNonFinite));
  EXPECT_EQ(dev.u_max(), 1.0f);
}

TEST_F(DeviceTest, DropsACorruptedFrameSilentlyAndAnswersTheNextOne) {
  std::vector<uint8_t> b = host.command(HelloCmd{});
  b[2] ^= 0x80;  // the seq byte (a flip that does not create a zero, which would split the frame)
  ASSERT_NE(b[2], 0);
  dev.receive(b.data(), b.size());
  EXPECT_TRUE(host.take().empty());
  EXPECT_EQ(dev.stats().frames_rejected, 1u);
  EXPECT_EQ(messages<InfoMsg>(host.send(dev, HelloCmd{})).size(), 1u);
}

TEST_F(DeviceTest, CountsFramesTheHalDidNotAcceptWholeAndKeepsRunning) {
  ASSERT_TRUE(find_ack(start_chirp(testing::short_chirp())));
  hal.accept_bytes = 10;  // a full UART buffer
  Host::run(dev, hal, 20);
  EXPECT_EQ(dev.stats().frames_dropped, 20u);
  hal.accept_bytes = std::numeric_limits<size_t>::max();
  hal.tx.clear();
  host = Host(&hal);
  Host::run(dev, hal, 1);
  const auto tel = messages<TelemetryChirpMsg>(host.take());
  ASSERT_EQ(tel.size(), 1u);
  EXPECT_EQ(tel[0].seq, 20u) << "a gap in seq shows the host what was lost";
}

TEST_F(DeviceTest, RefusesToRunWithoutAVerifiedParameterSet) {
  RunStartCmd r;
  r.reference.kind = ReferenceKind::kStep;
  const auto nack = find_nack(host.send(dev, r));
  ASSERT_TRUE(nack);
  EXPECT_EQ(nack->reason, Nack::kNoVerifiedParams);
  EXPECT_EQ(find_nack(host.send(dev, ParamReadCmd{0, 8}))->reason, Nack::kNoVerifiedParams);
  EXPECT_EQ(dev.state(), State::kIdle);
}

TEST_F(DeviceTest, CommitsAnUploadedSetAcksItsCrc32AndReadsItBack) {
  const std::vector<uint8_t> blob = testing::test_controller_blob();
  const auto ack = find_ack(testing::upload(host, dev, blob));
  ASSERT_TRUE(ack);
  EXPECT_EQ(ack->msg_id, MsgId::kParamCommit);
  EXPECT_EQ(ack->value, crc32_ieee(blob.data(), blob.size()));
  EXPECT_TRUE(dev.has_verified_params());
  EXPECT_EQ(dev.param_hash(), ack->value);
  std::vector<uint8_t> back;
  for (size_t off = 0; off < blob.size(); off += kMaxParamChunk) {
    const auto n = static_cast<uint8_t>(std::min(kMaxParamChunk, blob.size() - off));
    const auto data = messages<ParamDataMsg>(host.send(dev, ParamReadCmd{static_cast<uint16_t>(off), n}));
    ASSERT_EQ(data.size(), 1u);
    EXPECT_EQ(data[0].offset, off);
    back.insert(back.end(), data[0].bytes.begin(), data[0].bytes.begin() + data[0].n);
  }
  EXPECT_EQ(back, blob);
  EXPECT_EQ(find_nack(host.send(dev, ParamReadCmd{static_cast<uint16_t>(blob.size() - 4), 8}))->reason,
            Nack::kInvalidParam);
}

TEST_F(DeviceTest, RefusesACommitWhoseHashDiffersAndForgetsTheOldSet) {
  const std::vector<uint8_t> blob = testing::test_controller_blob();
  ASSERT_TRUE(find_ack(testing::upload(host, dev, blob)));
  const auto nack = find_nack(
      host.send(dev, ParamCommitCmd{static_cast<uint16_t>(blob.size()), crc32_ieee(blob.data(), blob.size()) ^ 1u}));
  ASSERT_TRUE(nack);
  EXPECT_EQ(nack->reason, Nack::kHashMismatch);
  EXPECT_FALSE(dev.has_verified_params());
}

TEST_F(DeviceTest, RefusesACorruptBlobWithTheParamErrorAsDetail) {
  std::vector<uint8_t> blob = testing::test_controller_blob();
  blob[0] ^= 0xFF;  // the magic
  const auto nack = find_nack(testing::upload(host, dev, blob));
  ASSERT_TRUE(nack);
  EXPECT_EQ(nack->reason, Nack::kInvalidParam);
  EXPECT_EQ(nack->detail, static_cast<uint8_t>(ParamError::kBadMagic));
  EXPECT_FALSE(dev.has_verified_params());
}

TEST_F(DeviceTest, RefusesAnUnstableParameterSet) {
  ControllerParams p = testing::test_controller();
  p.k[0] = 15.0f;  // 0.9 + 0.1 * 15 = 2.4: unstable loop
  std::vector<uint8_t> blob(kMaxParamBytes);
  blob.resize(encode(p, blob.data(), blob.size()));
  const auto nack = find_nack(testing::upload(host, dev, blob));
  ASSERT_TRUE(nack);
  EXPECT_EQ(nack->detail, static_cast<uint8_t>(ParamError::kUnstableLoop));
}

TEST_F(DeviceTest, RefusesARunWhoseHashIsNotTheCommittedOne) {
  const std::vector<uint8_t> blob = testing::test_controller_blob();
  const uint32_t hash = find_ack(testing::upload(host, dev, blob))->value;
  RunStartCmd r;
  r.param_hash = hash + 1;
  r.reference.kind = ReferenceKind::kStep;
  EXPECT_EQ(find_nack(host.send(dev, r))->reason, Nack::kHashMismatch);
}

TEST_F(DeviceTest, RunsTheControllerEveryTickAndReportsTheActiveHash) {
  const std::vector<uint8_t> blob = testing::test_controller_blob();
  const uint32_t hash = find_ack(testing::upload(host, dev, blob))->value;
  RunStartCmd r;
  r.param_hash = hash;
  r.reference = ReferenceParams{ReferenceKind::kStep, 1.0f, 0.0f, 0.01f, 0.0f, 0.2f};
  r.decimate = 1;
  const auto ack = find_ack(host.send(dev, r));
  ASSERT_TRUE(ack);
  EXPECT_EQ(ack->value, hash);
  EXPECT_EQ(dev.state(), State::kRunning);

  // The same controller, fed the same y, next to the device: the device must call exactly these.
  const ControllerParams params = testing::test_controller();
  ControllerState mirror;
  float y = 0.0f;
  std::vector<TelemetryRunMsg> tel;
  for (uint32_t k = 0; k < 200; ++k) {
    if (k % 50 == 49) host.send(dev, PingCmd{});
    hal.y = y;
    Host::run(dev, hal, 1);
    const auto t = messages<TelemetryRunMsg>(host.take());
    ASSERT_EQ(t.size(), 1u) << k;
    if (k == 0) controller_reset(params, &mirror, y, 0.0f);
    const float rk = k >= 10 ? 1.0f : 0.0f;
    const ControllerOutput out = controller_step(params, &mirror, rk, y);
    EXPECT_EQ(t[0].seq, k);
    EXPECT_EQ(t[0].r, rk) << k;
    EXPECT_EQ(t[0].u, out.u) << k;
    EXPECT_EQ(t[0].u0, out.u0) << k;
    EXPECT_EQ(t[0].param_hash, hash);
    EXPECT_EQ(hal.actuator.back(), out.u);
    tel.push_back(t[0]);
    y = 0.9f * y + 0.1f * out.u;  // the plant the controller was designed for
  }
  EXPECT_EQ(tel.back().flags & kFlagLast, kFlagLast);
  EXPECT_EQ(dev.state(), State::kIdle);
  EXPECT_NEAR(y, 1.0f, 0.05f) << "the loop tracks the step";
}

TEST_F(DeviceTest, RunUntilStopThenStopZeroesTheActuator) {
  const uint32_t hash = find_ack(testing::upload(host, dev, testing::test_controller_blob()))->value;
  RunStartCmd r;
  r.param_hash = hash;
  r.reference = ReferenceParams{ReferenceKind::kStep, 1.0f, 0.0f, 0.0f, 0.0f, 0.0f};
  r.decimate = 10;
  ASSERT_TRUE(find_ack(host.send(dev, r)));
  const auto tel = messages<TelemetryRunMsg>(run(500));
  EXPECT_EQ(tel.size(), 50u);
  EXPECT_EQ(dev.state(), State::kRunning);
  EXPECT_TRUE(find_ack(host.send(dev, StopCmd{})));
  EXPECT_EQ(dev.state(), State::kIdle);
  EXPECT_EQ(hal.actuator.back(), 0.0f);
}

TEST_F(DeviceTest, RunFaultsOnTheWatchdogToo) {
  const uint32_t hash = find_ack(testing::upload(host, dev, testing::test_controller_blob()))->value;
  RunStartCmd r;
  r.param_hash = hash;
  r.reference.kind = ReferenceKind::kZero;
  ASSERT_TRUE(find_ack(host.send(dev, r)));
  const auto faults = messages<FaultMsg>(run(200, 0));
  ASSERT_EQ(faults.size(), 1u);
  EXPECT_EQ(faults[0].code, Fault::kWatchdog);
  EXPECT_EQ(hal.actuator.back(), 0.0f);
}

TEST_F(DeviceTest, TableRunNeedsEveryPoint) {
  const uint32_t hash = find_ack(testing::upload(host, dev, testing::test_controller_blob()))->value;
  EXPECT_TRUE(find_ack(host.send(dev, RefPointCmd{0, 3, 0.0f, 0.0f})));
  EXPECT_TRUE(find_ack(host.send(dev, RefPointCmd{1, 3, 0.1f, 1.0f})));
  RunStartCmd r;
  r.param_hash = hash;
  r.reference.kind = ReferenceKind::kTable;
  auto nack = find_nack(host.send(dev, r));
  ASSERT_TRUE(nack);
  EXPECT_EQ(nack->detail, static_cast<uint8_t>(ReferenceError::kBadTable));
  EXPECT_EQ(find_nack(host.send(dev, RefPointCmd{3, 3, 0.0f, 0.0f}))->reason, Nack::kInvalidParam);
  EXPECT_TRUE(find_ack(host.send(dev, RefPointCmd{2, 3, 0.2f, 1.0f})));
  ASSERT_TRUE(find_ack(host.send(dev, r)));
  const auto tel = messages<TelemetryRunMsg>(run(200));
  ASSERT_EQ(tel.size(), 200u);
  EXPECT_FLOAT_EQ(tel[50].r, 0.5f);
  EXPECT_FLOAT_EQ(tel[150].r, 1.0f);
}

TEST_F(DeviceTest, UploadIsAllowedWhileAFaultIsLatched) {
  hal.y = 100.0f;
  run(1);
  ASSERT_EQ(dev.state(), State::kFault);
  hal.y = 0.0f;
  EXPECT_TRUE(find_ack(testing::upload(host, dev, testing::test_controller_blob())));
  RunStartCmd r;
  r.param_hash = dev.param_hash();
  EXPECT_EQ(find_nack(host.send(dev, r))->reason, Nack::kFaultLatched);
}

}  // namespace
}  // namespace sea::device

namespace sea::device {
namespace {

using testing::FakeHal;
using testing::find_ack;
using testing::find_nack;
using testing::Host;
using testing::messages;

TEST(DeviceRobustness, RandomBytesNeverCrashItAndTheNextGoodFrameIsAnswered) {
  FakeHal hal;
  Device dev(&hal, testing::test_config());
  Host host(&hal);
  std::mt19937 rng(99);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<uint8_t> junk(std::uniform_int_distribution<size_t>(0, 400)(rng));
    for (auto& b : junk) b = static_cast<uint8_t>(std::uniform_int_distribution<unsigned>(0, 255)(rng));
    dev.receive(junk.data(), junk.size());
    dev.tick();
    const uint8_t flush = 0;
    dev.receive(&flush, 1);
    host.take();  // whatever junk happened to form a valid frame was answered; ignore it
    const auto info = messages<InfoMsg>(host.send(dev, HelloCmd{}));
    ASSERT_EQ(info.size(), 1u) << "trial " << trial;
  }
}

TEST(DeviceRobustness, FramesWithAValidCrcButRandomContentAreAnsweredOrRefusedNeverMisapplied) {
  FakeHal hal;
  Device dev(&hal, testing::test_config());
  Host host(&hal);
  std::mt19937 rng(5);
  const MsgId ids[] = {
      MsgId::kHello,       MsgId::kPing,      MsgId::kSetLimits, MsgId::kChirpStart, MsgId::kParamWrite,
      MsgId::kParamCommit, MsgId::kParamRead, MsgId::kRefPoint,  MsgId::kRunStart,   static_cast<MsgId>(0x55)};
  for (int trial = 0; trial < 3000; ++trial) {
    const MsgId id = ids[std::uniform_int_distribution<size_t>(0, std::size(ids) - 1)(rng)];
    std::vector<uint8_t> payload(std::uniform_int_distribution<size_t>(0, kMaxPayload)(rng));
    for (auto& b : payload) b = static_cast<uint8_t>(std::uniform_int_distribution<unsigned>(0, 255)(rng));
    std::vector<uint8_t> w(kMaxWireFrame);
    w.resize(encode_frame(id, static_cast<uint8_t>(trial), payload.data(), payload.size(), w.data(), w.size()));
    dev.receive(w.data(), w.size());
    const auto frames = host.take();
    ASSERT_EQ(frames.size(), 1u) << "every command gets exactly one reply";
    Host::run(dev, hal, 1);
    host.take();
    for (const float u : hal.actuator) ASSERT_LE(std::fabs(u), 10.0f);
    if (dev.state() == State::kExciting) host.send(dev, StopCmd{});
    if (dev.state() == State::kFault) host.send(dev, ClearFaultCmd{});
  }
}

TEST(DeviceClock, TheWatchdogAndTimestampsWorkAcrossTheClockWrap) {
  FakeHal hal;
  hal.now = 0xFFFFFFFFu - 50000u;  // 50 ms before the 32-bit microsecond clock wraps
  Device dev(&hal, testing::test_config());
  Host host(&hal);
  ChirpStartCmd c;
  c.chirp = testing::short_chirp();
  c.chirp.duration_s = 1.0f;
  ASSERT_TRUE(find_ack(host.send(dev, c)));
  std::vector<TelemetryChirpMsg> tel;
  for (int i = 0; i < 200; ++i) {
    if (i % 50 == 49) host.send(dev, PingCmd{});
    Host::run(dev, hal, 1);
    const auto t = messages<TelemetryChirpMsg>(host.take());
    tel.insert(tel.end(), t.begin(), t.end());
  }
  EXPECT_EQ(dev.state(), State::kExciting) << "the wrap must not look like a long silence";
  ASSERT_EQ(tel.size(), 200u);
  for (uint32_t k = 0; k < 200; ++k) EXPECT_EQ(tel[k].t_us, 1000u * k);
  const auto faults = [&] {
    Host::run(dev, hal, 150);
    return messages<FaultMsg>(host.take());
  }();
  ASSERT_EQ(faults.size(), 1u);
  EXPECT_EQ(faults[0].code, Fault::kWatchdog);
}

TEST(DeviceCommands, StopInTheFaultStateKeepsTheFault) {
  FakeHal hal;
  Device dev(&hal, testing::test_config());
  Host host(&hal);
  hal.y = 9.0f;
  Host::run(dev, hal, 1);
  ASSERT_EQ(dev.state(), State::kFault);
  EXPECT_TRUE(find_ack(host.send(dev, StopCmd{})));
  EXPECT_EQ(dev.state(), State::kFault);
  EXPECT_EQ(dev.fault(), Fault::kYLimit);
  EXPECT_EQ(hal.actuator.back(), 0.0f);
}

TEST(DeviceCommands, ParamWriteOutsideTheBufferIsRefused) {
  FakeHal hal;
  Device dev(&hal, testing::test_config());
  Host host(&hal);
  ParamWriteCmd w;
  w.offset = static_cast<uint16_t>(kMaxParamBytes - 4);
  w.n = 8;
  const auto nack = find_nack(host.send(dev, w));
  ASSERT_TRUE(nack);
  EXPECT_EQ(nack->reason, Nack::kInvalidParam);
  EXPECT_EQ(nack->detail, static_cast<uint8_t>(ParamError::kBadLength));
  w.n = 4;
  EXPECT_TRUE(find_ack(host.send(dev, w)));
  EXPECT_EQ(find_nack(host.send(dev, ParamCommitCmd{0, 0}))->reason, Nack::kInvalidParam);
  EXPECT_EQ(find_nack(host.send(dev, ParamCommitCmd{static_cast<uint16_t>(kMaxParamBytes + 1), 0}))->reason,
            Nack::kInvalidParam);
}

TEST(DeviceCommands, HelloStartsANewSessionSoAnOldSeqIsANewCommand) {
  FakeHal hal;
  Device dev(&hal, testing::test_config());
  Host host(&hal);
  const std::vector<uint8_t> stop = host.bytes(StopCmd{}, 1);
  dev.receive(stop.data(), stop.size());
  EXPECT_EQ(messages<AckMsg>(host.take()).size(), 1u);
  host.send(dev, HelloCmd{});
  dev.receive(stop.data(), stop.size());
  EXPECT_EQ(messages<AckMsg>(host.take()).size(), 1u);
  EXPECT_EQ(dev.stats().replays, 0u);
}

}  // namespace
}  // namespace sea::device

namespace sea::device {
namespace {

using testing::FakeHal;
using testing::find_ack;
using testing::find_nack;
using testing::Host;
using testing::messages;

std::optional<StatsMsg> read_stats(Host& host, Device& dev) {
  const auto st = messages<StatsMsg>(host.send(dev, StatsReadCmd{}));
  if (st.size() != 1) return std::nullopt;
  return st[0];
}

TEST(DeviceStats, StatsReadReportsEachCounterUnderItsOwnName) {
  FakeHal hal;
  Device dev(&hal, testing::test_config());
  Host host(&hal);
  // Two corrupt frames, one replay, then a full transmit buffer for one reply and two telemetry frames.
  auto bad = host.command(PingCmd{});
  bad[1] ^= 0x20;
  dev.receive(bad.data(), bad.size());
  const uint8_t junk[] = {0x05, 0x01, 0x00};
  dev.receive(junk, sizeof junk);
  const auto chirp = host.command(ChirpStartCmd{.chirp = testing::short_chirp()});
  dev.receive(chirp.data(), chirp.size());
  dev.receive(chirp.data(), chirp.size());  // a retry: answered from the cache
  (void)host.take();
  hal.accept_bytes = 0;
  const auto ping = host.command(PingCmd{});
  dev.receive(ping.data(), ping.size());  // its ACK is refused
  Host::run(dev, hal, 2);                 // two telemetry frames refused
  dev.note_overrun();
  dev.note_tick_us(40);
  dev.note_tick_us(7);
  hal.accept_bytes = std::numeric_limits<size_t>::max();
  (void)host.take();
  const auto st = read_stats(host, dev);
  ASSERT_TRUE(st);
  EXPECT_EQ(st->frames_rejected, 2u);
  EXPECT_EQ(st->replays, 1u);
  EXPECT_EQ(st->replies_dropped, 1u);
  EXPECT_EQ(st->telemetry_dropped, 2u);
  EXPECT_EQ(st->overruns, 1u);
  EXPECT_EQ(st->worst_tick_us, 40u);
  EXPECT_EQ(st->ticks, 2u);
  EXPECT_EQ(st->frames_received, 4u);  // CHIRP_START twice, PING, STATS_READ
  EXPECT_EQ(st->frames_sent, 2u);      // the CHIRP_START ACK and its replay
  EXPECT_EQ(dev.stats().frames_dropped, 3u);
}

TEST(DeviceStats, StatsReadIsNotCachedSoARetryOfTheLastCommandStillReplays) {
  FakeHal hal;
  Device dev(&hal, testing::test_config());
  Host host(&hal);
  const auto stop = host.command(StopCmd{});
  dev.receive(stop.data(), stop.size());
  ASSERT_TRUE(read_stats(host, dev));
  dev.receive(stop.data(), stop.size());
  (void)host.take();
  EXPECT_EQ(read_stats(host, dev)->replays, 1u);
  EXPECT_FALSE(find_nack(host.send(dev, StatsReadCmd{}))) << "STATS_READ is answered by STATS";
}

TEST(DeviceStats, StatsReadWorksInEveryState) {
  FakeHal hal;
  Device dev(&hal, testing::test_config());
  Host host(&hal);
  ASSERT_TRUE(find_ack(host.send(dev, ChirpStartCmd{.chirp = testing::short_chirp()})));
  Host::run(dev, hal, 3);
  (void)host.take();
  EXPECT_TRUE(read_stats(host, dev));  // exciting
  hal.y = 100.0f;
  Host::run(dev, hal, 1);
  ASSERT_EQ(dev.state(), State::kFault);
  (void)host.take();
  EXPECT_TRUE(read_stats(host, dev));  // fault
}

TEST(DeviceStop, StopEndsTheActivityWithItsAckAndNoFinalSample) {
  FakeHal hal;
  Device dev(&hal, testing::test_config());
  Host host(&hal);
  ASSERT_TRUE(find_ack(host.send(dev, ChirpStartCmd{.chirp = testing::short_chirp()})));
  Host::run(dev, hal, 10);
  auto frames = host.take();
  const auto stop = host.send(dev, StopCmd{});
  frames.insert(frames.end(), stop.begin(), stop.end());
  Host::run(dev, hal, 10);
  const auto after = host.take();
  frames.insert(frames.end(), after.begin(), after.end());
  // Telemetry, then the ACK of STOP, then nothing of the activity; no frame has the 'last' flag.
  ASSERT_FALSE(frames.empty());
  EXPECT_EQ(frames.back().id, MsgId::kAck);
  for (const auto& m : messages<TelemetryChirpMsg>(frames)) EXPECT_EQ(m.flags & kFlagLast, 0) << m.seq;
  EXPECT_EQ(messages<TelemetryChirpMsg>(frames).size(), 10u);
}

}  // namespace
}  // namespace sea::device
