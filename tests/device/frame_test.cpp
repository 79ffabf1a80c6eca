#include "sea/device/frame.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "sea/device/crc.hpp"
#include "sea/device/protocol.hpp"

namespace sea::device {
namespace {

std::vector<uint8_t> wire(MsgId id, uint8_t seq, const std::vector<uint8_t>& payload) {
  std::vector<uint8_t> out(kMaxWireFrame);
  out.resize(encode_frame(id, seq, payload.data(), payload.size(), out.data(), out.size()));
  return out;
}

std::vector<Frame> read_all(FrameReader& r, const std::vector<uint8_t>& stream) {
  std::vector<Frame> frames;
  for (const uint8_t b : stream) {
    if (r.push(b)) frames.push_back(r.frame());
  }
  return frames;
}

TEST(Frame, TheLargestFrameFitsA64BytePacket) {
  const std::vector<uint8_t> payload(kMaxPayload, 0xAB);
  const std::vector<uint8_t> w = wire(MsgId::kAck, 200, payload);
  ASSERT_FALSE(w.empty());
  EXPECT_LE(w.size(), 64u);
  EXPECT_EQ(w.back(), 0);
}

TEST(Frame, RefusesAPayloadLongerThan56Bytes) {
  const std::vector<uint8_t> payload(kMaxPayload + 1, 1);
  uint8_t out[128];
  EXPECT_EQ(encode_frame(MsgId::kAck, 0, payload.data(), payload.size(), out, sizeof out), 0u);
}

TEST(Frame, CarriesIdSeqAndPayloadThroughTheReader) {
  FrameReader r;
  const std::vector<uint8_t> payload = {0, 1, 0, 0, 255, 0};
  const auto frames = read_all(r, wire(MsgId::kTelemetryChirp, 9, payload));
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].id, MsgId::kTelemetryChirp);
  EXPECT_EQ(frames[0].seq, 9);
  ASSERT_EQ(frames[0].size, payload.size());
  EXPECT_TRUE(std::equal(payload.begin(), payload.end(), frames[0].payload.begin()));
}

TEST(Frame, PutsTheCrcLittleEndianOverIdSeqAndPayload) {
  const std::vector<uint8_t> w = wire(MsgId::kPing, 3, {});
  std::vector<uint8_t> raw(8);
  size_t n = 0;
  ASSERT_EQ(cobs_decode(w.data(), w.size() - 1, raw.data(), raw.size(), &n), CobsError::kOk);
  ASSERT_EQ(n, 4u);
  const uint16_t crc = crc16_ccitt_false(raw.data(), 2);
  EXPECT_EQ(raw[0], 0x02);
  EXPECT_EQ(raw[1], 3);
  EXPECT_EQ(raw[2], crc & 0xFF);
  EXPECT_EQ(raw[3], crc >> 8);
}

TEST(Frame, ReaderDropsACorruptedFrameAndKeepsTheNextGoodOne) {
  FrameReader r;
  std::vector<uint8_t> bad = wire(MsgId::kAck, 1, {1, 2, 3, 4, 5});
  bad[3] ^= 0x40;  // flip a bit inside the frame (never the delimiter)
  const std::vector<uint8_t> good = wire(MsgId::kAck, 2, {9, 9, 9, 9, 9});
  bad.insert(bad.end(), good.begin(), good.end());
  const auto frames = read_all(r, bad);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].seq, 2);
  EXPECT_EQ(r.bad_frames(), 1u);
  EXPECT_EQ(r.good_frames(), 1u);
}

TEST(Frame, ReaderRejectsFramesShorterThanIdSeqAndCrc) {
  Frame f;
  const uint8_t raw[] = {0x02, 0x00, 0x12};
  EXPECT_EQ(parse_frame(raw, sizeof raw, &f), FrameError::kTooShort);
}

TEST(Frame, ReaderResyncsAfterRandomGarbageEveryTime) {
  std::mt19937 rng(1234);
  FrameReader r;
  uint32_t delivered = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<uint8_t> stream(std::uniform_int_distribution<size_t>(1, 300)(rng));
    for (auto& b : stream) b = static_cast<uint8_t>(std::uniform_int_distribution<unsigned>(0, 255)(rng));
    stream.push_back(0);
    const auto seq = static_cast<uint8_t>(trial);
    const std::vector<uint8_t> good = wire(MsgId::kAck, seq, {seq, 0, seq});
    stream.insert(stream.end(), good.begin(), good.end());
    const auto frames = read_all(r, stream);
    ASSERT_FALSE(frames.empty());
    EXPECT_EQ(frames.back().seq, seq);
    EXPECT_EQ(frames.back().id, MsgId::kAck);
    ++delivered;
  }
  EXPECT_EQ(delivered, 300u);
}

}  // namespace
}  // namespace sea::device
