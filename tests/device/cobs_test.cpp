#include "sea/device/cobs.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace sea::device {
namespace {

std::vector<uint8_t> encode(const std::vector<uint8_t>& in) {
  std::vector<uint8_t> out(cobs_max_encoded_size(in.size()));
  const size_t n = cobs_encode(in.data(), in.size(), out.data(), out.size());
  EXPECT_GT(n, 0u);
  out.resize(n);
  return out;
}

std::vector<uint8_t> decode(const std::vector<uint8_t>& in) {
  std::vector<uint8_t> out(in.size() + 1);
  size_t n = 0;
  EXPECT_EQ(cobs_decode(in.data(), in.size(), out.data(), out.size(), &n), CobsError::kOk);
  out.resize(n);
  return out;
}

TEST(Cobs, EncodesTheTextbookExamples) {
  EXPECT_EQ(encode({}), (std::vector<uint8_t>{0x01}));
  EXPECT_EQ(encode({0x00}), (std::vector<uint8_t>{0x01, 0x01}));
  EXPECT_EQ(encode({0x00, 0x00}), (std::vector<uint8_t>{0x01, 0x01, 0x01}));
  EXPECT_EQ(encode({0x11, 0x22, 0x00, 0x33}), (std::vector<uint8_t>{0x03, 0x11, 0x22, 0x02, 0x33}));
  EXPECT_EQ(encode({0x11, 0x00}), (std::vector<uint8_t>{0x02, 0x11, 0x01}));
}

TEST(Cobs, EncodesA254ByteRunWithOneOverheadByteAndAFinalCode) {
  std::vector<uint8_t> run(254);
  for (size_t i = 0; i < run.size(); ++i) run[i] = static_cast<uint8_t>(i % 255 + 1);
  const std::vector<uint8_t> e = encode(run);
  ASSERT_EQ(e.size(), 256u);
  EXPECT_EQ(e.front(), 0xFF);
  EXPECT_EQ(e.back(), 0x01);
  EXPECT_EQ(decode(e), run);
}

TEST(Cobs, RoundTripsRandomPayloadsWithZerosAndLongRuns) {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 2000; ++trial) {
    const size_t n = std::uniform_int_distribution<size_t>(0, 600)(rng);
    const int style = trial % 3;  // 0: random bytes, 1: mostly zeros, 2: long non-zero runs
    std::vector<uint8_t> in(n);
    for (auto& b : in) {
      const unsigned r = std::uniform_int_distribution<unsigned>(0, 255)(rng);
      b = style == 0   ? static_cast<uint8_t>(r)
          : style == 1 ? static_cast<uint8_t>(r < 200 ? 0 : r)
                       : static_cast<uint8_t>(r == 0 ? 1 : r);
    }
    const std::vector<uint8_t> e = encode(in);
    EXPECT_LE(e.size(), cobs_max_encoded_size(n));
    for (const uint8_t b : e) ASSERT_NE(b, 0) << "encoded data must not contain the delimiter";
    ASSERT_EQ(decode(e), in) << "trial " << trial;
  }
}

TEST(Cobs, EncodeRefusesATooSmallOutputBuffer) {
  const std::vector<uint8_t> in(10, 0x55);
  std::vector<uint8_t> out(10);
  EXPECT_EQ(cobs_encode(in.data(), in.size(), out.data(), out.size()), 0u);
  EXPECT_EQ(cobs_encode(in.data(), in.size(), out.data(), 0), 0u);
}

TEST(Cobs, DecodeRejectsZerosTruncationAndOverflow) {
  std::vector<uint8_t> out(16);
  size_t n = 0;
  const uint8_t with_zero[] = {0x03, 0x11, 0x00};
  EXPECT_EQ(cobs_decode(with_zero, 3, out.data(), out.size(), &n), CobsError::kZeroInInput);
  const uint8_t truncated[] = {0x05, 0x11, 0x22};
  EXPECT_EQ(cobs_decode(truncated, 3, out.data(), out.size(), &n), CobsError::kTruncated);
  const uint8_t long_run[] = {0x04, 0x11, 0x22, 0x33};
  EXPECT_EQ(cobs_decode(long_run, 4, out.data(), 2, &n), CobsError::kOutputTooSmall);
  EXPECT_EQ(cobs_decode(long_run, 0, out.data(), out.size(), &n), CobsError::kEmpty);
}

TEST(Cobs, DecodesInPlace) {
  std::vector<uint8_t> buf = encode({0x11, 0x00, 0x00, 0x22, 0x33, 0x00});
  size_t n = 0;
  ASSERT_EQ(cobs_decode(buf.data(), buf.size(), buf.data(), buf.size(), &n), CobsError::kOk);
  buf.resize(n);
  EXPECT_EQ(buf, (std::vector<uint8_t>{0x11, 0x00, 0x00, 0x22, 0x33, 0x00}));
}

// Feeds bytes to a decoder and collects the decoded blocks.
std::vector<std::vector<uint8_t>> feed(FrameDecoder& d, const std::vector<uint8_t>& stream) {
  std::vector<std::vector<uint8_t>> blocks;
  for (const uint8_t b : stream) {
    if (d.push(b)) blocks.emplace_back(d.data(), d.data() + d.size());
  }
  return blocks;
}

std::vector<uint8_t> framed(const std::vector<uint8_t>& payload) {
  std::vector<uint8_t> e = encode(payload);
  e.push_back(0);
  return e;
}

TEST(FrameDecoder, YieldsEachBlockAtItsDelimiter) {
  FrameDecoder d;
  std::vector<uint8_t> stream = framed({1, 0, 2});
  const std::vector<uint8_t> second = framed({0, 0, 0});
  stream.insert(stream.end(), second.begin(), second.end());
  const auto blocks = feed(d, stream);
  ASSERT_EQ(blocks.size(), 2u);
  EXPECT_EQ(blocks[0], (std::vector<uint8_t>{1, 0, 2}));
  EXPECT_EQ(blocks[1], (std::vector<uint8_t>{0, 0, 0}));
  EXPECT_EQ(d.dropped(), 0u);
}

TEST(FrameDecoder, IgnoresRepeatedDelimiters) {
  FrameDecoder d;
  std::vector<uint8_t> stream = {0, 0, 0};
  const std::vector<uint8_t> f = framed({7, 8});
  stream.insert(stream.end(), f.begin(), f.end());
  stream.push_back(0);
  EXPECT_EQ(feed(d, stream).size(), 1u);
  EXPECT_EQ(d.dropped(), 0u);
}

TEST(FrameDecoder, DropsAnOversizeBlockAndResyncsAtTheNextDelimiter) {
  FrameDecoder d;
  std::vector<uint8_t> stream(200, 0x07);  // garbage longer than the buffer, then its delimiter
  stream.push_back(0);
  const std::vector<uint8_t> good = framed({1, 2, 3});
  stream.insert(stream.end(), good.begin(), good.end());
  const auto blocks = feed(d, stream);
  ASSERT_EQ(blocks.size(), 1u);
  EXPECT_EQ(blocks[0], (std::vector<uint8_t>{1, 2, 3}));
  EXPECT_EQ(d.dropped(), 1u);
}

TEST(FrameDecoder, DropsATruncatedFrameAndKeepsTheNextOne) {
  FrameDecoder d;
  std::vector<uint8_t> cut = framed({1, 2, 3, 4, 5, 6});
  cut.resize(cut.size() - 4);  // the sender lost the tail: the code byte now points past the end
  cut.push_back(0);
  const std::vector<uint8_t> good = framed({9});
  cut.insert(cut.end(), good.begin(), good.end());
  const auto blocks = feed(d, cut);
  ASSERT_EQ(blocks.size(), 1u);
  EXPECT_EQ(blocks[0], (std::vector<uint8_t>{9}));
  EXPECT_EQ(d.dropped(), 1u);
}

TEST(FrameDecoder, SurvivesRandomGarbageAndThenDecodesAGoodFrame) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    FrameDecoder d;
    std::vector<uint8_t> stream(std::uniform_int_distribution<size_t>(0, 500)(rng));
    for (auto& b : stream) b = static_cast<uint8_t>(std::uniform_int_distribution<unsigned>(0, 255)(rng));
    for (const uint8_t b : stream) d.push(b);
    const std::vector<uint8_t> payload = {0xDE, 0x00, 0xAD};
    std::vector<uint8_t> tail = {0};  // a delimiter ends whatever garbage was pending
    const std::vector<uint8_t> good = framed(payload);
    tail.insert(tail.end(), good.begin(), good.end());
    const auto blocks = feed(d, tail);
    ASSERT_FALSE(blocks.empty());
    EXPECT_EQ(blocks.back(), payload);
  }
}

}  // namespace
}  // namespace sea::device
