#include "sea/device/crc.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace sea::device {
namespace {

const uint8_t* check_bytes() { return reinterpret_cast<const uint8_t*>("123456789"); }

TEST(Crc16CcittFalse, MatchesThePublishedCheckValue) {
  EXPECT_EQ(crc16_ccitt_false(check_bytes(), 9), 0x29B1);
  EXPECT_EQ(kCrc16Check, 0x29B1);
}

TEST(Crc16CcittFalse, OfNothingIsTheInitialValue) { EXPECT_EQ(crc16_ccitt_false(nullptr, 0), 0xFFFF); }

TEST(Crc16CcittFalse, CanBeComputedInPieces) {
  const uint16_t first = crc16_ccitt_false(check_bytes(), 4);
  EXPECT_EQ(crc16_ccitt_false(check_bytes() + 4, 5, first), 0x29B1);
}

TEST(Crc16CcittFalse, DetectsEverySingleBitFlip) {
  uint8_t data[9];
  std::memcpy(data, check_bytes(), 9);
  for (int byte = 0; byte < 9; ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      data[byte] = static_cast<uint8_t>(data[byte] ^ (1u << bit));
      EXPECT_NE(crc16_ccitt_false(data, 9), 0x29B1);
      data[byte] = static_cast<uint8_t>(data[byte] ^ (1u << bit));
    }
  }
}

TEST(Crc32Ieee, MatchesThePublishedCheckValue) {
  EXPECT_EQ(crc32_ieee(check_bytes(), 9), 0xCBF43926u);
  EXPECT_EQ(kCrc32Check, 0xCBF43926u);
}

TEST(Crc32Ieee, OfNothingIsZero) { EXPECT_EQ(crc32_ieee(nullptr, 0), 0u); }

TEST(Crc32Ieee, CanBeComputedInPieces) {
  const uint32_t first = crc32_ieee(check_bytes(), 3);
  EXPECT_EQ(crc32_ieee(check_bytes() + 3, 6, first), 0xCBF43926u);
}

}  // namespace
}  // namespace sea::device
